//! `kane-derive`: an alias of `kane derive` (kane-cli), kept so that older command lines keep working.

fn main() -> std::process::ExitCode {
    kane_cli::alias("derive")
}
