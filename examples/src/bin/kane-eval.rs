//! `kane-eval`: an alias of `kane eval` (kane-cli), kept so that older command lines keep working.

fn main() -> std::process::ExitCode {
    kane_cli::alias("eval")
}
