//! `work-precision`: an alias of `kane work-precision` (kane-cli), kept so that older command lines keep working.

fn main() -> std::process::ExitCode {
    kane_cli::alias("work-precision")
}
