//! The model zoo: canonical systems shared by tests, examples, benchmarks and `kane-derive`.

mod paper;

pub use paper::{paper_ex1, paper_ex2, paper_ex3};

use crate::error::Result;
use crate::system::System;

/// Names of the zoo's models.
pub const NAMES: &[&str] = &["paper_ex1", "paper_ex2", "paper_ex3"];

/// Build the zoo model called `name`, if there is one.
pub fn by_name(name: &str) -> Option<Result<System>> {
    Some(match name {
        "paper_ex1" => paper_ex1(),
        "paper_ex2" => paper_ex2(),
        "paper_ex3" => paper_ex3(),
        _ => return None,
    })
}
