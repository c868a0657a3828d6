//! Models compiled into the runtime: the paper's three examples.
//!
//! The `paper_*.rs` files are generated (see their first line for the command) and committed;
//! `cargo test` fails when they are stale. Do not edit them by hand.

use crate::Model;

/// Paper Example 1: particle on `r phi = c` in spherical coordinates (holonomic).
pub mod paper_ex1;
/// Paper Example 2: particle with the nonholonomic constraint `y' = z x' + alpha(t)`.
pub mod paper_ex2;
/// Paper Example 3: particle on an elliptic wire pulled by a spring (holonomic).
pub mod paper_ex3;

/// Every compiled-in model.
pub const ALL: &[&dyn Model] = &[&paper_ex1::Model, &paper_ex2::Model, &paper_ex3::Model];

/// The compiled-in model called `name`.
pub fn by_name(name: &str) -> Option<&'static dyn Model> {
    ALL.iter().copied().find(|m| m.name() == name)
}
