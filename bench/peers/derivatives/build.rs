//! Build script of the throwaway crate `bench/peers/derivatives.sh` assembles under
//! `target/peers/derivatives/`. Each robot's module (`kane-derive --urdf .. --outputs
//! u_dot,u_dot_derivatives,..`) is split into one module per timed function (split.py), and
//! each of those is a crate of its own, `modules/<robot>-<function>/` (`#![no_std]`, the module
//! included as `pub mod m`), so that each function's release compile is timed alone; the ones
//! that compiled are dependencies of this crate. `DERIVATIVE_MODULES` lists
//! `robot=module.rs:function,function,..` (separated by spaces: the whole module, for its
//! title, and the functions that compiled); this writes `$OUT_DIR/derivatives.rs`: one module
//! per robot re-exporting its functions (a function that did not compile is `missing!`, a stub
//! main.rs does not time), and a table of them for main.rs.

use std::fmt::Write as _;
use std::path::PathBuf;

const FUNCTIONS: [&str; 4] = ["u_dot", "u_dot_derivatives", "inverse_dynamics_derivatives", "mass_matrix_inverse"];

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=DERIVATIVE_MODULES");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    let spec = std::env::var("DERIVATIVE_MODULES").expect("DERIVATIVE_MODULES: robot=module.rs:function,.. ...");
    let mut modules = String::new();
    let mut table = String::from("pub const ENTRIES: &[Entry] = &[\n");
    for item in spec.split_whitespace() {
        let (name, rest) = item.split_once('=').expect("robot=module.rs:functions");
        let (file, compiled) = rest.rsplit_once(':').expect("module.rs:functions");
        let compiled: Vec<&str> = compiled.split(',').filter(|f| !f.is_empty()).collect();
        assert!(compiled.iter().all(|f| FUNCTIONS.contains(f)), "{item}: functions are {FUNCTIONS:?}");
        let first = compiled.first().unwrap_or_else(|| panic!("{name}: no function compiled"));
        let source = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{file}: {e}"));
        // The title, the generated file's second line: "// Model `..`: <robot> (from URDF, ...)".
        let title = source.lines().find(|l| l.starts_with("// Model `")).unwrap_or("").trim();
        let krate = |f: &str| format!("module_{name}_{f}");
        writeln!(modules, "pub mod {name} {{").unwrap();
        writeln!(modules, "    pub use ::{}::m::{{COORDINATES, INPUTS, NP, NQ, NU, NW, SPEEDS}};", krate(first)).unwrap();
        writeln!(modules, "    pub const COMPILED: &[&str] = &{compiled:?};").unwrap();
        for f in FUNCTIONS {
            match compiled.contains(&f) {
                true => writeln!(modules, "    pub use ::{}::m::{f};", krate(f)).unwrap(),
                false => writeln!(modules, "    missing!({f});").unwrap(),
            }
        }
        writeln!(modules, "}}").unwrap();
        writeln!(table, "    Entry {{ name: {name:?}, title: {title:?}, run: run!({name}) }},").unwrap();
    }
    table.push_str("];\n");
    std::fs::write(out.join("derivatives.rs"), format!("{modules}{table}")).expect("derivatives.rs");
}
