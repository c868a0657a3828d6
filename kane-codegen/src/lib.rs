//! # kane-codegen
//!
//! Turns kane's equation IR ([`Equations`] over a hash-consed [`Graph`]) into a standalone Rust
//! module: plain functions with named, documented inputs that write into caller-provided arrays,
//! with common subexpressions bound once (factor pairs that several products share
//! included), exact literals rounded correctly, and nothing but
//! `core` and `libm` underneath, so the result builds in `#![no_std]` firmware.
//!
//! This crate knows nothing of Symbolica: `kane-sym` lowers its symbolic results into the IR.
//! That keeps these tests fast and parallel, and the output a pure function of the IR.
#![warn(missing_docs)]

mod comment;
mod derivative;
mod emit;
mod equations;
mod ir;
mod names;
mod print;
mod products;
mod rational;
mod substitute;

pub use comment::{comment_text, is_unsafe as is_unsafe_in_comment};
pub use emit::{Config, EmitError, Emitted, MathBackend, OpCounts, emit, emit_reporting, emit_with_counts};
pub use equations::{Accelerations, ContactForces, Corrected, Equations, OutArray, Output, Pattern, Reads};
pub use ir::{Func, Graph, Node, NodeId, Var, VarKind};
pub use names::{NAME_RULE, is_keyword, is_valid_name};
pub use print::ClosedForms;
pub use rational::{Precision, Rational, RationalError};
