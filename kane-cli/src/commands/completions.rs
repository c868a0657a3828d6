//! `kane completions <shell>`: a completion script for `kane` on stdout (clap_complete).

use crate::exit::Failure;
use clap_complete::Shell;

/// `kane completions`' command line.
#[derive(clap::Args, Debug)]
#[command(after_help = super::after_help(&[
    "kane completions bash > ~/.local/share/bash-completion/completions/kane",
    "kane completions zsh > ~/.zfunc/_kane",
    "kane completions fish > ~/.config/fish/completions/kane.fish",
]))]
pub struct Args {
    /// The shell the script is for.
    #[arg(value_enum, value_name = "SHELL")]
    shell: Shell,
}

/// Write the script for `a.shell` to stdout.
pub fn run(a: Args) -> Result<(), Failure> {
    let mut script = Vec::new();
    clap_complete::generate(a.shell, &mut crate::command(), "kane", &mut script);
    crate::exit::to_stdout(|w| w.write_all(&script))
}
