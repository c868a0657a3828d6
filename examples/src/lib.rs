//! Shared pieces of kane's commands.

/// Where the committed runtime models live, relative to the workspace root.
pub const COMMITTED_DIR: &str = "kane-runtime/src/models";

/// The workspace root (the parent of this package's directory).
pub fn workspace_root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("examples/ has a parent").to_path_buf()
}

pub mod bicycle;
pub mod eval;
pub mod exit;
pub mod input;
pub mod plot;
pub mod scenarios;

/// Run a command's `run`: its output on stdout and exit 0, or `<name>: <error>` on stderr, a
/// non-zero exit and nothing on stdout (the contract of kane-eval and kane-sim). A failed
/// write to stdout is reported too, with the exit codes of [`exit`] (never a panic).
pub fn exit_with(name: &str, result: Result<String, String>) -> std::process::ExitCode {
    exit::print(name, result.map_err(exit::Failure::Input))
}
