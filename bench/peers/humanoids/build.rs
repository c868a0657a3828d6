//! Build script of the throwaway crate `bench/peers/humanoids.sh` assembles under
//! `target/peers/humanoids/`: reads each robot of `HUMANOIDS` (`name=urdf[:floating]`, separated
//! by spaces) with `kane_sym::urdf::Import` (mimic joints independent, as Pinocchio's
//! `buildModel` has them), derives it with `Generator::tree_with(tree, Form::Auto, options)`
//! (u', inverse dynamics and the mass matrix), one Generator per module, and writes
//! `$OUT_DIR/humanoids.rs`: one module per robot and a table naming the form Auto chose (the
//! module's title ends "recursive)" or "articulated-body)").

use kane_sym::generate::{Generator, Options};
use kane_sym::tree::Form;
use std::fmt::Write as _;
use std::path::PathBuf;

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=HUMANOIDS");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    let spec = std::env::var("HUMANOIDS").expect("HUMANOIDS: name=urdf[:floating] ...");
    let mut modules = String::new();
    let mut table = String::from("pub const ENTRIES: &[Entry] = &[\n");
    for item in spec.split_whitespace() {
        let (name, rest) = item.split_once('=').expect("name=urdf[:floating]");
        let (urdf, floating) = match rest.strip_suffix(":floating") {
            Some(u) => (u, true),
            None => (rest, false),
        };
        println!("cargo::rerun-if-changed={urdf}");
        let mut import = kane_sym::urdf::Import::new();
        import.floating_base(floating).mimic(kane_sym::urdf::Mimic::Independent).name(name);
        let tree = import.tree_file(urdf).unwrap_or_else(|e| panic!("{urdf}: {e}"));
        let options = Options {
            joint_space: kane_sym::JointSpace { mass_matrix: true, inverse_dynamics: true, ..Default::default() },
            ..Default::default()
        };
        let dir = out.join(name);
        std::fs::create_dir_all(&dir).expect("create the module's directory");
        let mut generator = Generator::new();
        generator.out_dir(&dir);
        generator.tree_with(tree, Form::Auto, options);
        let generated = generator.generate().unwrap_or_else(|e| panic!("{name}: {e}"));
        let g = &generated[0];
        // The title, the generated file's second line: "// Model `g1`: <robot> (from URDF, recursive)".
        let title = g.source.lines().find(|l| l.starts_with("// Model `")).unwrap_or("");
        let form = if title.ends_with("articulated-body)") {
            "articulated-body"
        } else if title.ends_with("recursive)") {
            "recursive"
        } else {
            "?"
        };
        let ops = |f: &str| g.counts.iter().find(|(n, _)| n == f || n.starts_with(&format!("{f} ("))).map_or(0, |(_, c)| c.total());
        let path = g.path.to_str().expect("a UTF-8 OUT_DIR");
        writeln!(modules, "#[allow(clippy::all, unused)] pub mod {} {{ include!({path:?}); }}", g.name).unwrap();
        writeln!(
            table,
            "    Entry {{ name: {name:?}, form: {form:?}, title: {title:?}, ops: [{}, {}, {}], derive_seconds: {:?}, emit_seconds: {:?}, bytes: {}, run: run!({}) }},",
            ops("u_dot"),
            ops("inverse_dynamics"),
            ops("mass_matrix"),
            g.derive_seconds,
            g.emit_seconds,
            g.source.len(),
            g.name
        )
        .unwrap();
    }
    table.push_str("];\n");
    kane_sym::generate::write_atomic(&out.join("humanoids.rs"), &format!("{modules}{table}")).expect("humanoids.rs");
}
