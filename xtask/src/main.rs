//! `cargo xtask refresh`: regenerate the committed models and benchmark variants.
//!
//! Nothing goes to stdout (Symbolica prints its licence notice there): the changed files are
//! listed on stderr.

use std::process::ExitCode;

fn main() -> ExitCode {
    match std::env::args().nth(1).as_deref() {
        Some("refresh") => match xtask::refresh() {
            Ok(changed) => {
                changed.iter().for_each(|p| eprintln!("refreshed {}", p.display()));
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("refresh failed: {e}");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprintln!("usage: cargo xtask refresh");
            ExitCode::from(2)
        }
    }
}
