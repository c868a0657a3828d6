//! kane's worked examples (the cart-pole LQR, the panda's iLQR and tracking, the benchmark
//! bicycle) and their shared pieces. The commands live in kane-cli (the `kane` binary); the
//! binaries `kane-derive`, `kane-eval`, `kane-sim`, `work-precision`, `drift` and `paper` here
//! are aliases of its subcommands, kept so that older command lines keep working.

pub use kane_cli::{COMMITTED_DIR, bicycle, eval, exit, input, plot, scenarios, workspace_root};

/// Run a command's `run`: its output on stdout and exit 0, or `<name>: <error>` on stderr, a
/// non-zero exit and nothing on stdout (the contract of the commands). A failed write to
/// stdout is reported too, with the exit codes of [`exit`] (never a panic).
pub fn exit_with(name: &str, result: Result<String, String>) -> std::process::ExitCode {
    exit::print(name, result.map_err(exit::Failure::Input))
}
