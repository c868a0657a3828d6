//! The `kane` command (see the kane-cli crate's documentation, or `kane --help`).

fn main() -> std::process::ExitCode {
    kane_cli::run(std::env::args_os())
}
