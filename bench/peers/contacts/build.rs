//! Build script of the throwaway crate `bench/peers/contacts.sh` assembles under
//! `target/peers/contacts/`: includes each module of `CONTACT_MODULES` (`name=file.rs`, separated
//! by spaces; the contact-set modules `kane-derive --urdf .. --contacts ..` wrote) and writes
//! `$OUT_DIR/contacts.rs`: one module per entry and a table of them for main.rs.

use std::fmt::Write as _;
use std::path::PathBuf;

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=CONTACT_MODULES");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    let spec = std::env::var("CONTACT_MODULES").expect("CONTACT_MODULES: name=file.rs ...");
    let mut modules = String::new();
    let mut table = String::from("pub const ENTRIES: &[Entry] = &[\n");
    for item in spec.split_whitespace() {
        let (name, file) = item.split_once('=').expect("name=file.rs");
        println!("cargo::rerun-if-changed={file}");
        let source = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{file}: {e}"));
        // The title, the generated file's second line: "// Model `..`: <robot> (from URDF, ...)".
        let title = source.lines().find(|l| l.starts_with("// Model `")).unwrap_or("").trim();
        writeln!(modules, "#[allow(clippy::all, unused)] pub mod {name} {{ include!({file:?}); }}").unwrap();
        // Modules with `manifold_derivatives` have them timed too.
        let derivatives = if source.contains("pub fn manifold_derivatives(") { ", derivatives" } else { "" };
        writeln!(table, "    Entry {{ name: {name:?}, title: {title:?}, run: run!({name}{derivatives}) }},").unwrap();
    }
    table.push_str("];\n");
    std::fs::write(out.join("contacts.rs"), format!("{modules}{table}")).expect("contacts.rs");
}
