//! Models compiled into the runtime: the paper's examples and the zoo's classics.
//!
//! Every file but this one is generated (see its first line for the command) and committed;
//! `cargo test` fails when one is stale. Do not edit them by hand.

use crate::Model;

/// Paper Example 1: particle on `r phi = c` in spherical coordinates (holonomic).
#[rustfmt::skip] // generated: kept byte for byte as the generator writes it
pub mod paper_ex1;
/// Paper Example 2: particle with the nonholonomic constraint `y' = z x' + alpha(t)`.
#[rustfmt::skip]
pub mod paper_ex2;
/// Paper Example 3: particle on an elliptic wire pulled by a spring (holonomic).
#[rustfmt::skip]
pub mod paper_ex3;
/// Planar four-bar linkage with point masses at the moving joints (two loop closures).
#[rustfmt::skip]
pub mod four_bar;
/// The four-bar with `u2` independent (for passing toggle positions of the crank).
#[rustfmt::skip]
pub mod four_bar_dep_u1_u3;
/// The four-bar with `u3` independent.
#[rustfmt::skip]
pub mod four_bar_dep_u1_u2;
/// Chaplygin sleigh: a knife edge on the plane (nonholonomic).
#[rustfmt::skip]
pub mod chaplygin_sleigh;
/// The sleigh with `u1` dependent (regular at `theta = ±90°`).
#[rustfmt::skip]
pub mod chaplygin_sleigh_dep_u1;
/// Uniform thin disc rolling without slip (nonholonomic, 3D rigid body).
#[rustfmt::skip]
pub mod rolling_disc;
/// Cart with a 1-link pendulum (the cart-pole).
#[rustfmt::skip]
pub mod pendulum_cart_1;
/// Cart with a 2-link pendulum.
#[rustfmt::skip]
pub mod pendulum_cart_2;
/// Cart with a 3-link pendulum.
#[rustfmt::skip]
pub mod pendulum_cart_3;
/// Cart with a 5-link pendulum.
#[rustfmt::skip]
pub mod pendulum_cart_5;
/// Cart with a 10-link pendulum.
#[rustfmt::skip]
pub mod pendulum_cart_10;
/// Cart with a 20-link pendulum.
#[rustfmt::skip]
pub mod pendulum_cart_20;
/// The Whipple bicycle of the Meijaard et al. (2007) benchmark (rolling wheels, 3D).
#[rustfmt::skip]
pub mod whipple_bicycle;

/// Every compiled-in model.
pub const ALL: &[&dyn Model] = &[
    &paper_ex1::Model,
    &paper_ex2::Model,
    &paper_ex3::Model,
    &four_bar::Model,
    &four_bar_dep_u1_u3::Model,
    &four_bar_dep_u1_u2::Model,
    &chaplygin_sleigh::Model,
    &chaplygin_sleigh_dep_u1::Model,
    &rolling_disc::Model,
    &pendulum_cart_1::Model,
    &pendulum_cart_2::Model,
    &pendulum_cart_3::Model,
    &pendulum_cart_5::Model,
    &pendulum_cart_10::Model,
    &pendulum_cart_20::Model,
    &whipple_bicycle::Model,
];

/// The partitions of the four-bar, for [`crate::Partitioned`].
pub const FOUR_BAR_PARTITIONS: &[&dyn Model] =
    &[&four_bar::Model, &four_bar_dep_u1_u3::Model, &four_bar_dep_u1_u2::Model];

/// The partitions of the Chaplygin sleigh, for [`crate::Partitioned`].
pub const CHAPLYGIN_SLEIGH_PARTITIONS: &[&dyn Model] = &[&chaplygin_sleigh::Model, &chaplygin_sleigh_dep_u1::Model];

/// The compiled-in model called `name`.
pub fn by_name(name: &str) -> Option<&'static dyn Model> {
    ALL.iter().copied().find(|m| m.name() == name)
}
