//! How kane's subcommands end: their result on stdout through one locked, buffered handle, any
//! failure as one line `<command>: <message>` on stderr, and an exit code that says which kind
//! of failure it was. Writing never panics: a closed pipe or a full disk is an exit code.
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success |
//! | 1 | the input was understood but refused, or the model failed on it |
//! | 2 | usage: the command line could not be understood |
//! | 3 | writing the output failed (a full disk, an unwritable destination) |
//! | 141 | stdout was closed before the output was written (a pipe whose reader exited) |

use std::io::{self, Write};
use std::process::ExitCode;

/// Success.
pub const SUCCESS: u8 = 0;
/// The input was understood but refused, or the model failed on it.
pub const INPUT: u8 = 1;
/// The command line could not be understood.
pub const USAGE: u8 = 2;
/// Writing the output failed, other than by a closed pipe: one line on stderr.
pub const OUTPUT: u8 = 3;
/// stdout was closed before the output was written (its reader exited, as `head` does): the
/// command stops quietly. 141 is 128 + SIGPIPE (13), the code a shell reports for a tool that
/// signal ended, so a pipeline under `set -o pipefail` sees what it sees for `cat`. (Rust
/// ignores SIGPIPE, so the write returns `EPIPE` and this code is chosen, not signalled.)
pub const BROKEN_PIPE: u8 = 141;

/// Why a command failed, which decides its exit code.
#[derive(Debug)]
pub enum Failure {
    /// The command line could not be understood ([`USAGE`]).
    Usage(String),
    /// The input was refused or the model failed on it ([`INPUT`]).
    Input(String),
    /// Writing the output failed ([`OUTPUT`], or [`BROKEN_PIPE`] for a closed pipe).
    Output(io::Error),
}

impl From<String> for Failure {
    fn from(s: String) -> Self {
        Failure::Input(s)
    }
}

impl From<&str> for Failure {
    fn from(s: &str) -> Self {
        Failure::Input(s.to_string())
    }
}

impl From<Box<dyn std::error::Error>> for Failure {
    fn from(e: Box<dyn std::error::Error>) -> Self {
        Failure::Input(e.to_string())
    }
}

impl From<kane_runtime::SimError> for Failure {
    fn from(e: kane_runtime::SimError) -> Self {
        Failure::Input(e.to_string())
    }
}

impl Failure {
    /// Writing to `path` failed with `e`: an output failure whose message names the file.
    pub fn output_to(path: &std::path::Path, e: &io::Error) -> Self {
        Failure::Output(io::Error::new(e.kind(), format!("{}: {}", path.display(), describe(e))))
    }

    /// A usage failure with `message`.
    pub fn usage(message: impl Into<String>) -> Self {
        Failure::Usage(message.into())
    }

    /// The exit code of this failure.
    pub fn code(&self) -> u8 {
        match self {
            Failure::Usage(_) => USAGE,
            Failure::Input(_) => INPUT,
            Failure::Output(e) if e.kind() == io::ErrorKind::BrokenPipe => BROKEN_PIPE,
            Failure::Output(_) => OUTPUT,
        }
    }

    /// The one line reported on stderr, or `None` for a closed pipe (nobody is reading).
    pub fn message(&self) -> Option<String> {
        match self {
            Failure::Usage(s) | Failure::Input(s) => Some(s.clone()),
            Failure::Output(e) if e.kind() == io::ErrorKind::BrokenPipe => None,
            Failure::Output(e) => Some(format!("writing the output: {}", describe(e))),
        }
    }
}

/// An I/O error as a phrase: the system's message without Rust's ` (os error N)` suffix.
pub fn describe(e: &io::Error) -> String {
    let s = e.to_string();
    match e.raw_os_error() {
        Some(code) => s.strip_suffix(&format!(" (os error {code})")).unwrap_or(&s).to_string(),
        None => s,
    }
}

/// Run `write` on a locked, buffered stdout and flush it, so every write error (including
/// those only a flush reveals) comes back as [`Failure::Output`].
pub fn to_stdout(write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), Failure> {
    let mut out = io::BufWriter::new(io::stdout().lock());
    write(&mut out).and_then(|()| out.flush()).map_err(Failure::Output)
}

/// Write one formatted line to `out` (a command's table on stdout), as an output failure.
pub fn line(out: &mut impl Write, args: std::fmt::Arguments<'_>) -> Result<(), Failure> {
    out.write_fmt(args).and_then(|()| out.write_all(b"\n")).map_err(Failure::Output)
}

/// End a command named `name`: exit 0, or report the failure on stderr (never panicking,
/// even if stderr is closed too) and exit with its code.
pub fn finish(name: &str, result: Result<(), Failure>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::from(SUCCESS),
        Err(f) => {
            if let Some(m) = f.message() {
                let _ = writeln!(io::stderr().lock(), "{name}: {m}");
            }
            ExitCode::from(f.code())
        }
    }
}

/// End a command whose result is a string for stdout: write it, or report the failure.
pub fn print(name: &str, result: Result<String, Failure>) -> ExitCode {
    finish(name, result.and_then(|s| to_stdout(|w| w.write_all(s.as_bytes()))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_failure_has_its_code_and_one_line() {
        let full = Failure::Output(io::Error::from_raw_os_error(28)); // ENOSPC on Linux
        assert_eq!(full.code(), OUTPUT);
        assert_eq!(full.message().unwrap(), "writing the output: No space left on device");
        let pipe = Failure::Output(io::Error::from(io::ErrorKind::BrokenPipe));
        assert_eq!((pipe.code(), pipe.message()), (BROKEN_PIPE, None));
        assert_eq!(Failure::usage("usage: x").code(), USAGE);
        assert_eq!(Failure::from("bad input").code(), INPUT);
    }
}
