//! Nothing to build: the script exists so that its build-dependency, `workspace-hack`, asks for
//! the same host-side features as the examples' build scripts (see workspace-hack/Cargo.toml).
fn main() {}
