//! Generate two models at build time: Example 3 as standalone functions, Example 1 also
//! implementing `kane_runtime::Model`. Several build scripts may run at once; kane-sym makes
//! each wait for Symbolica's one-thread allowance instead of aborting.

use kane_sym::generate::Generator;

fn main() {
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let mut standalone = kane_codegen::Config::new();
    standalone.command("examples/build-script/build.rs");
    Generator::new().model("paper_ex3").codegen(standalone).out_dir(&out).generate().expect("paper_ex3 generates");

    let mut with_model = kane_codegen::Config::new();
    with_model.model_impl("::kane_runtime").command("examples/build-script/build.rs");
    Generator::new().model("paper_ex1").codegen(with_model).out_dir(&out).generate().expect("paper_ex1 generates");
    println!("cargo::rerun-if-changed=build.rs");
}
