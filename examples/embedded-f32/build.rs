//! Generate Example 2 (the crate's dynamics) and, for the f32 accuracy table, Example 3 and
//! two chains, in f32 for a microcontroller-style crate; and the Franka Panda's derivatives
//! for a controller on such a target (`u_dot`, `u_dot_derivatives`,
//! `inverse_dynamics_derivatives`, `mass_matrix_inverse`), from `robots/urdf/panda.urdf`,
//! implementing kane-runtime's typed traits.

fn main() {
    let mut cfg = kane_codegen::Config::new();
    cfg.precision(kane_codegen::Precision::F32).command("examples/embedded-f32/build.rs");
    let mut g = kane_sym::generate::Generator::new();
    for m in ["paper_ex2", "paper_ex3", "pendulum_cart_2", "pendulum_cart_5"] {
        g.model(m);
    }
    g.codegen(cfg.clone());
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/urdf/panda.urdf");
    let joint_space = kane_sym::JointSpace::derivatives();
    // The panda implements kane-runtime's typed traits too (in f32: no `Model`, no std).
    let mut typed = cfg.clone();
    typed.model_impl("::kane_runtime");
    let options = kane_sym::generate::Options { joint_space, codegen: typed, ..Default::default() };
    let mut import = kane_sym::urdf::Import::new();
    import.mimic(kane_sym::urdf::Mimic::Independent).name("panda");
    g.tree_with(import.tree_file(urdf).expect("the panda reads"), kane_sym::tree::Form::Recursive, options);
    g.generate().expect("the models generate");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed={urdf}");
}
