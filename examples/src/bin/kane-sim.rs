//! `kane-sim`: an alias of `kane sim` (kane-cli), kept so that older command lines keep working.

fn main() -> std::process::ExitCode {
    kane_cli::alias("sim")
}
