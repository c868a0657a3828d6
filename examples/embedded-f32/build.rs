//! Generate Example 2 in f32 for a microcontroller-style crate.

fn main() {
    let mut cfg = kane_codegen::Config::new();
    cfg.precision(kane_codegen::Precision::F32).command("examples/embedded-f32/build.rs");
    kane_sym::generate::Generator::new().model("paper_ex2").codegen(cfg).generate().expect("paper_ex2 generates");
    println!("cargo::rerun-if-changed=build.rs");
}
