//! The model zoo: canonical systems shared by tests, examples, benchmarks and `kane-derive`.

mod linkages;
mod paper;
mod pendulum_cart;

pub use linkages::{chaplygin_sleigh, four_bar, rolling_disc};
pub use paper::{paper_ex1, paper_ex2, paper_ex3};
pub use pendulum_cart::pendulum_cart;

use crate::error::Result;
use crate::system::System;

/// Names of the zoo's fixed models; sized families are named `pendulum_cart_<n>` (any n >= 1).
pub const NAMES: &[&str] = &["paper_ex1", "paper_ex2", "paper_ex3", "four_bar", "chaplygin_sleigh", "rolling_disc", "pendulum_cart_<n>"];

/// Build the zoo model called `name`, if there is one.
pub fn by_name(name: &str) -> Option<Result<System>> {
    if let Some(n) = name.strip_prefix("pendulum_cart_") {
        return match n.parse::<usize>() {
            Ok(n) if n >= 1 && n.to_string() == *n.to_string() => Some(pendulum_cart(n)),
            _ => None,
        };
    }
    Some(match name {
        "paper_ex1" => paper_ex1(),
        "paper_ex2" => paper_ex2(),
        "paper_ex3" => paper_ex3(),
        "four_bar" => four_bar(),
        "chaplygin_sleigh" => chaplygin_sleigh(),
        "rolling_disc" => rolling_disc(),
        _ => return None,
    })
}
