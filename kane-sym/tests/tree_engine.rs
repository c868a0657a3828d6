//! The tree engine on its own: these tests build in both of kane-sym's configurations, and CI
//! runs them without the CAS too (`cargo test -p kane-sym --no-default-features --test
//! tree_engine`), where the exact constants come from `exact.rs` and no Symbolica is linked.
//!
//! Reference: the robots committed in `robots/src/`, which `cargo xtask refresh` writes
//! through the same public calls and which `tests/robots.rs` checks against Pinocchio (1e-10
//! and tighter). A module emitted here must be the same text, byte for byte: the same
//! functions of the same exact constants, so the Pinocchio checks hold for it unchanged.

use kane_sym::generate::Options;
use kane_sym::tree::Contact;
use kane_sym::{Inversion, JointSpace};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("kane-sym lives in the workspace").to_path_buf()
}

/// `xtask`'s robot import: mimic joints independent.
fn import() -> kane_sym::urdf::Import {
    let mut import = kane_sym::urdf::Import::new();
    import.mimic(kane_sym::urdf::Mimic::Independent);
    import
}

/// `xtask::robot_options`: the joint-space functions and the derivatives, the numeric solve.
fn robot_options() -> Options {
    let joint_space = JointSpace { mass_matrix_inverse: true, inverse_dynamics_derivatives: true, ..JointSpace::all() };
    let joint_space = JointSpace { u_dot_derivatives: true, ..joint_space };
    let mut o = Options { inversion: Inversion::Numeric, joint_space, ..Options::default() };
    o.codegen.model_impl("kane_runtime").command("cargo xtask refresh");
    o
}

/// `xtask::contact_set_options`.
fn contact_options() -> Options {
    let mut o = Options { inversion: Inversion::Numeric, energy: true, ..Options::default() };
    o.codegen.model_impl("kane_runtime").command("cargo xtask refresh");
    o
}

fn committed(name: &str) -> String {
    let path = root().join("robots/src").join(format!("{name}.rs"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn urdf(name: &str) -> PathBuf {
    root().join("robots/urdf").join(format!("{name}.urdf"))
}

/// The first line where `got` and `want` differ, for a readable failure.
fn first_difference(got: &str, want: &str) -> String {
    let (g, w) = (got.lines().collect::<Vec<_>>(), want.lines().collect::<Vec<_>>());
    match (0..g.len().max(w.len())).find(|&k| g.get(k) != w.get(k)) {
        Some(k) => format!("line {}: emitted {:?}, committed {:?}", k + 1, g.get(k), w.get(k)),
        None => "no line differs".into(),
    }
}

fn assert_same(name: &str, source: &str) {
    let want = committed(name);
    assert!(source == want, "`{name}` differs from robots/src/{name}.rs: {}", first_difference(source, &want));
}

#[test]
fn the_panda_is_emitted_as_committed() {
    let derived = import().name("panda").derive_file(urdf("panda"), &robot_options()).unwrap();
    assert_same("panda", &derived.emit(&robot_options().codegen).unwrap().source);
}

#[test]
fn solo12_on_its_four_feet_is_emitted_as_committed() {
    let tree = import().floating_base(true).name("solo12_floating").tree_file(urdf("solo12")).unwrap();
    let contacts: Vec<Contact> =
        ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"].into_iter().map(Contact::parse).collect::<Result<_, _>>().unwrap();
    let set = tree.contact_set("four_feet", &contacts).unwrap();
    let derived = tree.derive_contacts(&set, &contact_options()).unwrap();
    assert_same("solo12_floating_four_feet", &derived.emit(&contact_options().codegen).unwrap().source);
}

/// A scene, `Inversion::Symbolic` or the dense form are the CAS's work: without it they are
/// refused by name, before anything is derived.
#[cfg(not(feature = "cas"))]
#[test]
fn the_dense_form_is_refused_by_name_without_the_cas() {
    let tree = import().name("panda").tree_file(urdf("panda")).unwrap();
    let options = Options { inversion: Inversion::Symbolic, ..Options::default() };
    for form in [kane_sym::tree::Form::Dense, kane_sym::tree::Form::Auto] {
        let why = tree.derive(form, &options).unwrap_err().to_string();
        assert!(why.contains("`cas` feature") && why.contains("panda"), "{form:?}: {why}");
    }
}
