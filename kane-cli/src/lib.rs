//! # kane-cli: the `kane` command
//!
//! One command for what kane does from a shell, installed with `cargo install --path kane-cli`
//! (or run in the workspace as `cargo run -p kane-cli -- <subcommand>`):
//!
//! | subcommand | what it does |
//! |---|---|
//! | `kane derive <model> --out <dir>` | derive a zoo model (or `--urdf <file>`, a robot) and write its generated module, a JSON report, its equations as Markdown |
//! | `kane eval <model> < cases.json` | evaluate a compiled model on JSON cases (`--list`, `--describe`, `--time`) |
//! | `kane sim <model> --method dopri5 < start.json` | simulate a compiled model, JSON out |
//! | `kane work-precision [scenario ...]` | every integrator against a reference, tables and plots |
//! | `kane drift [t_end]` | constraint drift and its remedies side by side |
//! | `kane paper` | the paper end to end: Examples 1–3 derived, Example 3 simulated and plotted |
//! | `kane completions <shell>` | a completion script for bash, zsh, fish, elvish or PowerShell |
//!
//! The same flag means the same thing in every subcommand: `<model>` is the first argument
//! (`kane eval --list` lists the compiled ones), `--out <dir>` the directory written to,
//! `-q`/`--quiet` hides the progress shown on stderr. `kane <subcommand> --help` has examples.
//!
//! The `cas` feature (on by default) brings in the computer-algebra system (Symbolica) that
//! `kane derive <zoo model>` and `kane paper` need. Built without it (`cargo install --path
//! kane-cli --no-default-features`), `kane` derives robots (`--urdf`, `--mjcf`, contact sets)
//! with the tree engine alone and says what needs the CAS when asked for it.
//!
//! ## Output and progress
//!
//! Results go to stdout (JSON, or Markdown tables), or to files (`derive`, whose Symbolica
//! prints its licence notice on stdout). Work that takes more than a moment (a derivation and
//! its stages, an emission, a sweep, a simulation) shows its progress on stderr with
//! [indicatif], only when stderr is a terminal and `--quiet` is not given; it never writes to
//! stdout. A derivation's stages come from [`kane_sym::progress`].
//!
//! ## Exit codes
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success |
//! | 1 | the input was understood but refused, or the model failed on it |
//! | 2 | usage: the command line could not be understood |
//! | 3 | writing the output failed (a full disk, an unwritable destination) |
//! | 141 | stdout was closed before the output was written (a pipe whose reader exited) |
//!
//! A failure is one line on stderr, `kane <subcommand>: <message>`, and nothing on stdout
//! ([`exit`]).
//!
//! The library side holds each subcommand ([`commands`]) and the pieces they share (the JSON
//! contract of `eval`, the scenarios of `work-precision` and `drift`, plots); kane-examples'
//! binaries of the old names (`kane-derive`, `paper`, ...) are aliases of [`alias`].
//!
//! [indicatif]: https://docs.rs/indicatif

use clap::{CommandFactory, Parser};
use std::ffi::OsString;
use std::process::ExitCode;

pub mod bicycle;
pub mod commands;
pub mod eval;
pub mod exit;
pub mod input;
pub mod plot;
pub mod progress;
pub mod scenarios;

/// Where the committed runtime models live, relative to the workspace root.
pub const COMMITTED_DIR: &str = "zoo/src/models";

/// The workspace root (the parent of this package's directory): the Python references of
/// `work-precision` live there, and the default `out/` directories.
pub fn workspace_root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("kane-cli/ has a parent").to_path_buf()
}

/// Run `kane` with the command line `args` (the program's name first): parse it, run the
/// subcommand, and end as [`exit`] says. `--help` goes to stdout (exit 0); a command line
/// that cannot be understood is one line on stderr and exit 2.
pub fn run(args: impl IntoIterator<Item = OsString>) -> ExitCode {
    let args: Vec<OsString> = args.into_iter().collect();
    match commands::Cli::try_parse_from(&args) {
        Ok(cli) => {
            let name = format!("kane {}", cli.command.name());
            exit::finish(&name, cli.command.run(cli.quiet))
        }
        Err(e) => parse_failure(e, &named(&args)),
    }
}

/// `kane <subcommand>` as the command line names it (the first word that is a subcommand's
/// name), or `kane`: how a usage error is signed.
fn named(args: &[OsString]) -> String {
    let command = commands::Cli::command();
    let sub = args.iter().skip(1).filter_map(|a| a.to_str()).find(|a| command.find_subcommand(a).is_some());
    sub.map_or("kane".to_string(), |s| format!("kane {s}"))
}

/// Run the subcommand `subcommand` with this process's arguments after the program's name:
/// the binaries of the old names (`kane-derive` is `kane derive`).
pub fn alias(subcommand: &str) -> ExitCode {
    let mut args = std::env::args_os();
    let program = args.next().unwrap_or_else(|| "kane".into());
    run([program, subcommand.into()].into_iter().chain(args))
}

/// A command line clap refused, or `--help` / `--version`: help on stdout (a closed pipe is
/// exit 141, as for any output); `kane` alone, the help on stderr and exit 2; a usage error,
/// one line on stderr signed `name` with exit 2.
fn parse_failure(e: clap::Error, name: &str) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let text = e.render().to_string();
            let text = if text.ends_with('\n') { text } else { text + "\n" };
            exit::print(name, Ok(text))
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = std::io::Write::write_all(&mut std::io::stderr().lock(), e.render().to_string().as_bytes());
            ExitCode::from(exit::USAGE)
        }
        _ => exit::finish(name, Err(exit::Failure::usage(one_line(&e, name)))),
    }
}

/// clap's message as one line: its lines up to the usage it appends, without the `error: `,
/// and where the usage is.
fn one_line(e: &clap::Error, name: &str) -> String {
    let text = e.render().to_string();
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    let message = lines.join(" ");
    let message = message.strip_prefix("error: ").unwrap_or(&message);
    format!("{message} ({name} --help lists the usage)")
}

/// The `kane` command as clap sees it (for completions and documentation).
pub fn command() -> clap::Command {
    commands::Cli::command()
}
