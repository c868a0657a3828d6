//! Regenerate kane-runtime's committed models (and the benchmark-only variants) without
//! building kane-runtime.
fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../kane-runtime/src/models");
    let bench = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(kane_sym::generate::BENCH_MODELS_DIR);
    match kane_sym::generate::refresh_runtime_models(&dir).and_then(|mut c| {
        c.extend(kane_sym::generate::refresh_bench_models(&bench)?);
        Ok(c)
    }) {
        Ok(changed) => changed.iter().for_each(|p| eprintln!("refreshed {}", p.display())),
        Err(e) => {
            eprintln!("refresh failed: {e}");
            std::process::exit(1);
        }
    }
}
