//! `drift`: an alias of `kane drift` (kane-cli), kept so that older command lines keep working.

fn main() -> std::process::ExitCode {
    kane_cli::alias("drift")
}
