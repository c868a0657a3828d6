//! Generate Example 2 (the crate's dynamics) and, for the f32 accuracy table, Example 3 and
//! two chains, in f32 for a microcontroller-style crate.

fn main() {
    let mut cfg = kane_codegen::Config::new();
    cfg.precision(kane_codegen::Precision::F32).command("examples/embedded-f32/build.rs");
    let mut g = kane_sym::generate::Generator::new();
    for m in ["paper_ex2", "paper_ex3", "pendulum_cart_2", "pendulum_cart_5"] {
        g.model(m);
    }
    g.codegen(cfg).generate().expect("the models generate");
    println!("cargo::rerun-if-changed=build.rs");
}
