//! Regenerate kane-runtime's committed models without building kane-runtime.
fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../kane-runtime/src/models");
    match kane_sym::generate::refresh_runtime_models(&dir) {
        Ok(changed) => changed.iter().for_each(|p| eprintln!("refreshed {}", p.display())),
        Err(e) => {
            eprintln!("refresh failed: {e}");
            std::process::exit(1);
        }
    }
}
