//! The model zoo: canonical systems shared by tests, examples, benchmarks and `kane derive`.

mod bicycle;
mod linkages;
mod paper;
mod pendulum_cart;

pub use crate::bicycle_benchmark::BENCHMARK_PARAMETERS;
pub use bicycle::whipple_bicycle;
pub use linkages::{chaplygin_sleigh, four_bar, rolling_disc};
pub use paper::{paper_ex1, paper_ex2, paper_ex3};
pub use pendulum_cart::{pendulum_cart, pendulum_cart_tree};

use crate::error::Result;
use crate::system::System;

/// Names of the zoo's fixed models; sized families are named `pendulum_cart_<n>` (any n >= 1).
pub const NAMES: &[&str] = &[
    "paper_ex1",
    "paper_ex2",
    "paper_ex3",
    "four_bar",
    "chaplygin_sleigh",
    "rolling_disc",
    "whipple_bicycle",
    "pendulum_cart_<n>",
];

/// The alternative choices of dependent speeds of a zoo model, for switching at toggle
/// positions: `(module name, dependent speeds)`. The first alternative is the model itself.
pub fn partitions(name: &str) -> Vec<(String, Vec<&'static str>)> {
    match name {
        "chaplygin_sleigh" => {
            vec![("chaplygin_sleigh".into(), vec!["u2"]), ("chaplygin_sleigh_dep_u1".into(), vec!["u1"])]
        }
        "four_bar" => vec![
            ("four_bar".into(), vec!["u2", "u3"]),
            ("four_bar_dep_u1_u3".into(), vec!["u1", "u3"]),
            ("four_bar_dep_u1_u2".into(), vec!["u1", "u2"]),
        ],
        _ => vec![],
    }
}

/// A zoo model by module name, including alternative partitions (`chaplygin_sleigh_dep_u1`).
pub fn by_module_name(module: &str) -> Option<Result<System>> {
    for base in ["chaplygin_sleigh", "four_bar"] {
        if let Some((_, dep)) = partitions(base).into_iter().skip(1).find(|(m, _)| m == module) {
            return Some(by_name(base)?.and_then(|mut s| {
                s.set_dependent_speeds(&dep)?;
                s.rename(module)?;
                Ok(s)
            }));
        }
    }
    by_name(module)
}

/// Build the zoo model called `name`, if there is one.
pub fn by_name(name: &str) -> Option<Result<System>> {
    if let Some(digits) = name.strip_prefix("pendulum_cart_") {
        // The canonical spelling only: `pendulum_cart_05` would build `pendulum_cart_5`.
        return match digits.parse::<usize>() {
            Ok(n) if n >= 1 && n.to_string() == digits => Some(pendulum_cart(n)),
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
        "whipple_bicycle" => whipple_bicycle(),
        _ => return None,
    })
}
