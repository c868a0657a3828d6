//! # kane-sym
//!
//! Symbolic equations of motion by Kane's method, in the acceleration form of
//! *"New Form of Kane's Equations of Motion for Constrained Systems"*: full order, separated in
//! the accelerations, no Lagrange multipliers, with explicit generalized constraint forces.
//!
//! The pipeline, one module per stage:
//! 1. describe a [`System`]: coordinates, speeds, frames ([`Frames`]), points, bodies, loads,
//!    constraints;
//! 2. [`kane::derive`] forms `q' = C u + D`, velocities, partial velocities, `F`, `Q`, `L`,
//!    `A`, `B`, `A'`, `B'` ([`KaneEquations`]);
//! 3. [`KaneEquations::solve`] inverts `T` symbolically (small systems) or keeps `T u' = rhs`;
//! 4. [`lower()`] hands the result to `kane-codegen` as a Symbolica-free graph;
//!    [`generate::Generator`] runs all of it for a `build.rs`.
//!
//! `use kane_sym::prelude::*;` brings what writing a model and a build script takes, so a
//! user crate depends on kane-sym alone (not on Symbolica or kane-codegen). The guide is
//! `docs/modelling.md`.
//!
//! Symbolica runs restricted without a license: one Symbolica thread per user, machine-wide.
//! Keep every call into this crate on one thread; concurrent kane *processes* wait for each
//! other (see [`allowance`]).
#![warn(missing_docs)]

pub mod allowance;
mod arith;
mod coefficients;
mod constraints;
mod derivatives;
mod energy;
mod error;
mod forces;
mod frame;
pub mod generate;
mod joint_space;
pub mod kane;
mod linsolve;
mod lower;
pub mod mjcf;
mod model_file;
pub mod models;
mod motion;
mod number;
pub mod prelude;
pub mod progress;
mod regularity;
mod scene;
mod simplify;
mod solve;
mod substitute;
mod symbols;
mod system;
pub mod tree;
pub mod urdf;
mod vector;
pub mod write;

pub use error::{KaneError, Result};
pub use frame::{Axis, Frame, Frames};
pub use joint_space::JointSpace;
pub use kane::{Inversion, KaneEquations, Outputs, Solution};
/// What a build script sets for the generated code, re-exported so kane-sym is its only
/// build-dependency.
pub use kane_codegen::{Config, MathBackend, Precision};
pub use lower::lower;
pub use number::{IntoNumber, Number, number};
pub use scene::Scene;
pub use simplify::{Simplification, is_zero, simplify};
pub use substitute::substitute;
/// Symbolica's expression type, re-exported so users need not depend on Symbolica directly.
pub use symbolica::atom::Atom;
/// The trait that gives [`Atom`] its methods (`sin`, `cos`, `sqrt`, `pow`, ...).
pub use symbolica::atom::AtomCore;
pub use symbols::{Role, Symbols};
pub use system::{Inertia, Point, System};
pub use vector::Vector;
