//! Progress on stderr (indicatif): a derivation's stages, a sweep's runs, a simulation's time.
//! Shown only when stderr is a terminal and `--quiet` was not given; stdout is never touched.
//! Every bar is cleared when its work ends, so a finished command leaves only its output.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// A progress bar that clears itself when dropped (at the end of the work, or on an error),
/// so a failure's one line is not drawn beside a stale bar.
pub struct Bar(ProgressBar);

impl std::ops::Deref for Bar {
    type Target = ProgressBar;
    fn deref(&self) -> &ProgressBar {
        &self.0
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

/// Whether progress is shown: stderr is a terminal and `quiet` is off.
pub fn shown(quiet: bool) -> bool {
    !quiet && std::io::stderr().is_terminal()
}

/// A bar of `len` steps labelled `prefix` (e.g. `kane drift`), with a count and an ETA;
/// hidden unless [`shown`].
pub fn bar(quiet: bool, prefix: &str, len: u64) -> Bar {
    styled(quiet, prefix, len, "{prefix}: [{bar:30}] {pos}/{len} ({elapsed}, ETA {eta}) {wide_msg}")
}

/// A bar of a whole split in [`PARTS`] (a simulation's time span), with a percentage and an
/// ETA; hidden unless [`shown`].
pub fn share(quiet: bool, prefix: &str) -> Bar {
    styled(quiet, prefix, PARTS, "{prefix}: [{bar:30}] {percent:>3}% ({elapsed}, ETA {eta}) {wide_msg}")
}

/// The steps of a [`share`] bar.
pub const PARTS: u64 = 1000;

fn styled(quiet: bool, prefix: &str, len: u64, template: &str) -> Bar {
    let style = ProgressStyle::with_template(template).expect("a valid template").progress_chars("=> ");
    make(quiet, prefix, ProgressBar::new(len).with_style(style))
}

/// A spinner labelled `prefix` whose message is the current stage; hidden unless [`shown`].
pub fn spinner(quiet: bool, prefix: &str) -> Bar {
    let style = ProgressStyle::with_template("{prefix}: {spinner} ({elapsed}) {wide_msg}").expect("a valid template");
    let bar = make(quiet, prefix, ProgressBar::new_spinner().with_style(style));
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

fn make(quiet: bool, prefix: &str, bar: ProgressBar) -> Bar {
    if !shown(quiet) {
        return Bar(ProgressBar::hidden());
    }
    bar.set_draw_target(ProgressDrawTarget::stderr_with_hz(10));
    Bar(bar.with_prefix(prefix.to_string()))
}

/// A derivation's stages ([`kane_sym::progress`]) as a spinner's message, e.g.
/// `paper_ex3: partial velocities`, with the candidate count of `--form auto`.
pub struct Stages {
    bar: ProgressBar,
    label: String,
}

impl Stages {
    /// Show the stages of deriving `label` on `bar`.
    pub fn new(bar: ProgressBar, label: impl Into<String>) -> Self {
        Stages { bar, label: label.into() }
    }

    /// The observer to carry in the derivation's options.
    pub fn progress(bar: &ProgressBar, label: impl Into<String>) -> kane_sym::progress::Progress {
        kane_sym::progress::Progress::to(std::sync::Arc::new(Stages::new(bar.clone(), label)))
    }
}

impl kane_sym::progress::Observer for Stages {
    fn stage(&self, stage: kane_sym::progress::Stage) {
        self.bar.set_message(format!("{}: {stage}", self.label));
    }

    fn items(&self, done: usize, total: usize) {
        let message = self.bar.message();
        let stage = message.split(" (").next().unwrap_or_default().to_string();
        self.bar.set_message(format!("{stage} ({} of {total})", done + 1));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quiet_hides_every_bar() {
        assert!(!shown(true));
        assert!(bar(true, "kane test", 10).is_hidden());
        assert!(spinner(true, "kane test").is_hidden());
    }
}
