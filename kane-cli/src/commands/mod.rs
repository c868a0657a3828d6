//! The subcommands, one module each: its arguments (clap's derive API) and its `run`.

use crate::exit::Failure;
use clap::{Parser, Subcommand};

pub mod completions;
pub mod derive;
pub mod drift;
pub mod eval;
pub mod paper;
pub mod sim;
pub mod work_precision;

/// The exit codes, as every `--help` ends.
pub const EXIT_CODES: &str = "\
Exit codes:
  0    success
  1    the input was understood but refused, or the model failed on it
  2    usage: the command line could not be understood
  3    writing the output failed (a full disk, an unwritable destination)
  141  stdout was closed before the output was written (a broken pipe)";

/// A `--help`'s end: `examples`, one command line each, then the exit codes.
pub fn after_help(examples: &[&str]) -> String {
    let examples: String = examples.iter().map(|e| format!("  {e}\n")).collect();
    format!("Examples:\n{examples}\n{EXIT_CODES}")
}

/// kane: closed-form equations of motion by Kane's method, emitted as standalone Rust.
#[derive(Parser, Debug)]
#[command(
    name = "kane",
    bin_name = "kane",
    version,
    about = "Closed-form equations of motion by Kane's method, emitted as standalone Rust",
    long_about = "Closed-form equations of motion by Kane's method, emitted as standalone Rust.\n\n\
                  Derive a model (a zoo model or a URDF robot) into a Rust module, evaluate and \
                  simulate the models compiled into kane-zoo, compare integrators, and run \
                  the paper's walkthrough. Results go to stdout or to files; progress goes to \
                  stderr, only on a terminal.",
    after_help = after_help(&[
        "kane derive paper_ex1 --out src/generated",
        "kane derive --urdf robots/urdf/ur5.urdf --out src/generated --form recursive",
        "kane eval --list",
        "kane sim chaplygin_sleigh --method dopri5 < start.json",
        "kane paper --out out/paper",
        "kane completions bash > ~/.local/share/bash-completion/completions/kane",
    ])
)]
pub struct Cli {
    /// Show no progress on stderr (it is shown only when stderr is a terminal anyway).
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Derive a model and write its generated Rust module, report and equations.
    Derive(Box<derive::Args>),
    /// Evaluate a compiled model on JSON cases from stdin.
    Eval(eval::Args),
    /// Simulate a compiled model from a JSON start state on stdin.
    Sim(sim::Args),
    /// Every integrator against a reference: error against wall time, tables and plots.
    WorkPrecision(work_precision::Args),
    /// Constraint drift and its remedies, side by side.
    Drift(drift::Args),
    /// The paper end to end: Examples 1-3 derived, Example 3 simulated and plotted.
    Paper(paper::Args),
    /// Print a shell completion script for `kane` on stdout.
    Completions(completions::Args),
}

impl Command {
    /// The subcommand's name, as typed (`work-precision`).
    pub fn name(&self) -> &'static str {
        match self {
            Command::Derive(_) => "derive",
            Command::Eval(_) => "eval",
            Command::Sim(_) => "sim",
            Command::WorkPrecision(_) => "work-precision",
            Command::Drift(_) => "drift",
            Command::Paper(_) => "paper",
            Command::Completions(_) => "completions",
        }
    }

    /// Run the subcommand; `quiet` hides its progress.
    pub fn run(self, quiet: bool) -> Result<(), Failure> {
        match self {
            Command::Derive(a) => derive::run(*a, quiet),
            Command::Eval(a) => eval::run(a, quiet),
            Command::Sim(a) => sim::run(a, quiet),
            Command::WorkPrecision(a) => work_precision::run(a, quiet),
            Command::Drift(a) => drift::run(a, quiet),
            Command::Paper(a) => paper::run(a, quiet),
            Command::Completions(a) => completions::run(a),
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_command_line_is_consistent() {
        // clap's own checks: no two flags with one name, every default valid, ...
        crate::command().debug_assert();
    }

    #[test]
    fn every_help_lists_the_exit_codes() {
        let mut cli = crate::command();
        let root = cli.render_long_help().to_string();
        assert!(root.contains(super::EXIT_CODES), "{root}");
        for sub in cli.get_subcommands_mut().filter(|s| s.get_name() != "help") {
            let help = sub.render_long_help().to_string();
            assert!(help.contains(super::EXIT_CODES), "{}: {help}", sub.get_name());
        }
    }

    #[test]
    fn every_example_in_the_help_parses() {
        let mut cli = crate::command();
        let mut helps = vec![cli.render_long_help().to_string()];
        helps.extend(cli.get_subcommands_mut().map(|s| s.render_long_help().to_string()));
        let mut parsed = 0;
        for line in helps.iter().flat_map(|h| h.lines()).map(str::trim) {
            // A command line of its own (not `echo ... | kane ...`), up to a redirection.
            let Some(words) = line.strip_prefix("kane ") else { continue };
            let words = words.split(['<', '>', '|']).next().unwrap_or_default();
            let args = std::iter::once("kane").chain(words.split_whitespace());
            if let Err(e) = <super::Cli as clap::Parser>::try_parse_from(args) {
                panic!("`{line}`: {e}");
            }
            parsed += 1;
        }
        assert!(parsed >= 20, "{parsed} examples");
    }
}
