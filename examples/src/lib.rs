//! Shared pieces of kane's commands.

/// Where the committed runtime models live, relative to the workspace root.
pub const COMMITTED_DIR: &str = "kane-runtime/src/models";

/// The workspace root (the parent of this package's directory).
pub fn workspace_root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("examples/ has a parent").to_path_buf()
}

pub mod eval;
