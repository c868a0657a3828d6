//! No code: a dependency that asks for the features the workspace's commands would otherwise
//! resolve differently (the cargo-hakari pattern), so that `cargo run -p kane-examples`,
//! `cargo test --workspace` and the examples' build scripts compile one Symbolica between
//! them instead of two or three. Its `Cargo.toml` lists the crates and why.
#![no_std]
