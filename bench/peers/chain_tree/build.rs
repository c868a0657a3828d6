//! Build script of the throwaway crate `bench/peers/chain_tree.sh` assembles under
//! `target/peers/chain_tree/`: derives `kane_sym::models::pendulum_cart_tree(n, p)` (Pinocchio's
//! chain of `pinocchio_chain.cpp`, relative angles) in every form asked for, through the
//! public API only (`kane_sym::generate::Generator::tree_with`), with the bench parameters
//! `p_k = 1 + 0.1 k` (`m0..mn, l1..ln, g`, as `pinocchio_chain.cpp`), and writes
//! `$OUT_DIR/chains.rs`: one module per form and n, and a table of what each cost.
//!
//! Environment (set by `chain_tree.sh`):
//! - `CHAIN_NS`: the chain lengths, separated by spaces or commas.
//! - `CHAIN_FORMS`: the forms, in column order (default `recursive,articulated,dense`); each name is
//!   mapped to its `Form` in `form()` below, the one place a new form is listed.
//! - `CHAIN_DENSE_MAX`: the largest n the dense form is derived for (default 10).

use kane_sym::generate::{Generator, Options};
use kane_sym::tree::Form;
use std::fmt::Write as _;
use std::path::PathBuf;

/// A form's name on the command line → the `Form` it derives, the largest `n` it is derived
/// for, and its options. A new form is one more line here, and its name in `FORMS=`.
fn form(name: &str, dense_max: usize) -> Option<(Form, usize, Options)> {
    Some(match name {
        "recursive" => (Form::Recursive, usize::MAX, Options::default()),
        "articulated" => (Form::Articulated, usize::MAX, Options::default()),
        // The form whose u' has the fewest operations (`Form::Auto`, the default of `derive`).
        "auto" => (Form::Auto, usize::MAX, Options::default()),
        // Inversion::Auto: the closed form up to 3 degrees of freedom, the generated LDLᵀ solve
        // of `T u' = rhs` beyond (the zoo's pendulum_cart_<n> modules are derived so).
        "dense" => (Form::Dense, dense_max, Options::default()),
        _ => return None,
    })
}

fn env(name: &str) -> Option<String> {
    println!("cargo::rerun-if-env-changed={name}");
    std::env::var(name).ok().filter(|s| !s.trim().is_empty())
}

fn list(s: &str) -> impl Iterator<Item = &str> {
    s.split([' ', ',', '\t', '\n']).filter(|x| !x.is_empty())
}

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    let ns: Vec<usize> = list(&env("CHAIN_NS").unwrap_or_else(|| "1 2 3 4 5 6 8 10 12 15 20 25 30 35 40".into()))
        .map(|n| n.parse().unwrap_or_else(|_| panic!("CHAIN_NS: `{n}` is not a chain length")))
        .collect();
    let forms = env("CHAIN_FORMS").unwrap_or_else(|| "recursive,articulated,dense".into());
    let dense_max: usize = env("CHAIN_DENSE_MAX").map_or(10, |s| s.trim().parse().expect("CHAIN_DENSE_MAX: a number"));
    let forms: Vec<&str> = list(&forms).collect();

    let mut modules = String::new();
    let mut table = String::from("pub const ENTRIES: &[Entry] = &[\n");
    for name in &forms {
        let (form, max_n, options) = form(name, dense_max)
            .unwrap_or_else(|| panic!("CHAIN_FORMS: unknown form `{name}` (see form() in build.rs)"));
        let chosen: Vec<usize> = ns.iter().copied().filter(|&n| n <= max_n).collect();
        let dir = out.join(name);
        std::fs::create_dir_all(&dir).expect("create the form's directory");
        // One Generator per form: the file stem is the tree's name, the same in every form.
        let mut generator = Generator::new();
        generator.out_dir(&dir);
        for &n in &chosen {
            let p: Vec<f64> = (0..2 * n + 2).map(|k| 1.0 + 0.1 * k as f64).collect();
            let tree = kane_sym::models::pendulum_cart_tree(n, &p).expect("pendulum_cart_tree");
            generator.tree_with(tree, form, options.clone());
        }
        let generated = generator.generate().unwrap_or_else(|e| panic!("form `{name}`: {e}"));
        writeln!(modules, "pub mod {name} {{").unwrap();
        for (&n, g) in chosen.iter().zip(&generated) {
            assert_eq!(g.name, format!("pendulum_cart_tree_{n}"));
            // A numeric solve's entry is named "u_dot (incl. LDL^T solve)": its count includes the solve.
            let is_u_dot = |f: &str| f == "u_dot" || f.starts_with("u_dot (");
            let ops = g.counts.iter().find(|(f, _)| is_u_dot(f)).map(|(_, c)| c.total()).expect("u_dot's counts");
            let path = g.path.to_str().expect("a UTF-8 OUT_DIR");
            writeln!(modules, "    #[allow(clippy::all, unused)] pub mod {} {{ include!({path:?}); }}", g.name)
                .unwrap();
            writeln!(
                table,
                "    Entry {{ form: {name:?}, n: {n}, ops: {ops}, derive_seconds: {:?}, emit_seconds: {:?}, bytes: {}, closed_form: {}, run: run!({name}::{}) }},",
                g.derive_seconds,
                g.emit_seconds,
                g.source.len(),
                g.closed_form,
                g.name
            )
            .unwrap();
        }
        modules.push_str("}\n");
    }
    table.push_str("];\n");
    let forms_const = format!("pub const FORMS: &[&str] = &{forms:?};\n");
    kane_sym::generate::write_atomic(&out.join("chains.rs"), &format!("{modules}{table}{forms_const}"))
        .expect("chains.rs");
}
