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
//! other (see `allowance`).
//!
//! ## Robots without the CAS
//!
//! Symbolica is behind the `cas` feature (on by default). The tree engine ([`tree`], [`urdf`],
//! [`mjcf`], [`generate`]) needs none of it: a robot's `build.rs` can depend on
//! `kane-sym = { version = "0.1", default-features = false }`, which builds in seconds, links
//! no Symbolica and has no one-process rule. What needs the CAS (a `System`, the zoo, a tree's
//! dense form, a scene, `Inversion::Symbolic`) is then absent or refused by name.
//!
//! ```
//! let urdf = r#"<robot name="arm"><link name="base"/><link name="l1">
//!   <inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
//!   <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="1 1 0"/></joint></robot>"#;
//! let tree = kane_sym::urdf::Import::new().tree_text("arm.urdf", urdf)?;
//! let options = kane_sym::generate::Options::default();
//! let module = tree.derive(kane_sym::tree::Form::Recursive, &options)?.emit(&options.codegen)?;
//! assert!(module.source.contains("pub fn u_dot("));
//! # Ok::<(), kane_sym::KaneError>(())
//! ```
#![warn(missing_docs)]

#[cfg(feature = "cas")]
pub mod allowance;
#[cfg(feature = "cas")]
mod arith;
pub mod bicycle_benchmark;
#[cfg(feature = "cas")]
mod coefficients;
#[cfg(feature = "cas")]
mod constraints;
mod derivatives;
#[cfg(feature = "cas")]
mod energy;
mod error;
mod exact;
#[cfg(feature = "cas")]
mod forces;
#[cfg(feature = "cas")]
mod frame;
pub mod generate;
mod inversion;
mod joint_space;
#[cfg(feature = "cas")]
pub mod kane;
#[cfg(feature = "cas")]
mod linsolve;
#[cfg(feature = "cas")]
mod lower;
pub mod mjcf;
mod model_file;
#[cfg(feature = "cas")]
pub mod models;
#[cfg(feature = "cas")]
mod motion;
mod names;
mod number;
#[cfg(feature = "cas")]
pub mod prelude;
pub mod progress;
mod regularity;
mod scene;
#[cfg(feature = "cas")]
mod simplify;
#[cfg(feature = "cas")]
mod solve;
#[cfg(feature = "cas")]
mod substitute;
#[cfg(feature = "cas")]
mod symbols;
#[cfg(feature = "cas")]
mod system;
pub mod tree;
pub mod urdf;
#[cfg(feature = "cas")]
mod vector;
pub mod write;

pub use error::{KaneError, Result};
#[cfg(feature = "cas")]
pub use frame::{Axis, Frame, Frames};
pub use inversion::Inversion;
pub use joint_space::JointSpace;
#[cfg(feature = "cas")]
pub use kane::{KaneEquations, Outputs, Solution};
/// What a build script sets for the generated code, re-exported so kane-sym is its only
/// build-dependency.
pub use kane_codegen::{Config, MathBackend, Precision};
#[cfg(feature = "cas")]
pub use lower::lower;
#[cfg(feature = "cas")]
pub use number::number;
pub use number::{IntoNumber, Number};
pub use scene::Scene;
#[cfg(feature = "cas")]
pub use simplify::{Simplification, is_zero, simplify};
#[cfg(feature = "cas")]
pub use substitute::substitute;
/// Symbolica's expression type, re-exported so users need not depend on Symbolica directly.
#[cfg(feature = "cas")]
pub use symbolica::atom::Atom;
/// The trait that gives [`Atom`] its methods (`sin`, `cos`, `sqrt`, `pow`, ...).
#[cfg(feature = "cas")]
pub use symbolica::atom::AtomCore;
#[cfg(feature = "cas")]
pub use symbols::{Role, Symbols};
#[cfg(feature = "cas")]
pub use system::{Inertia, Point, System};
#[cfg(feature = "cas")]
pub use vector::Vector;
