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
/// `paper_ex3: partial velocities`, and in a stage that counts its items (bodies, derivative
/// directions, functions, `--form auto`'s candidates) how far it is, with an ETA from the
/// items done so far: `talos: derivatives (12 of 39, ETA 3s)`. A count is shown at most every
/// [`REDRAW`] (a quick stage shows its name alone), so the terminal's redraws go to the
/// stages that take time.
pub struct Stages {
    bar: ProgressBar,
    label: String,
    current: std::sync::Mutex<Current>,
}

/// The stage being shown: its message, when its counted items began, when the bar last
/// changed.
struct Current {
    message: String,
    counting: Option<std::time::Instant>,
    shown: std::time::Instant,
}

/// The least time between two counts shown.
pub const REDRAW: Duration = Duration::from_millis(100);

impl Stages {
    /// Show the stages of deriving `label` on `bar`.
    pub fn new(bar: ProgressBar, label: impl Into<String>) -> Self {
        let current = Current { message: String::new(), counting: None, shown: std::time::Instant::now() };
        Stages { bar, label: label.into(), current: std::sync::Mutex::new(current) }
    }

    /// The observer to carry in the derivation's options.
    pub fn progress(bar: &ProgressBar, label: impl Into<String>) -> kane_sym::progress::Progress {
        kane_sym::progress::Progress::to(std::sync::Arc::new(Stages::new(bar.clone(), label)))
    }
}

impl kane_sym::progress::Observer for Stages {
    fn stage(&self, stage: kane_sym::progress::Stage) {
        let message = format!("{}: {stage}", self.label);
        self.bar.set_message(message.clone());
        let now = std::time::Instant::now();
        *self.current.lock().unwrap_or_else(|e| e.into_inner()) = Current { message, counting: None, shown: now };
    }

    fn items(&self, done: usize, total: usize) {
        let mut current = self.current.lock().unwrap_or_else(|e| e.into_inner());
        let started = *current.counting.get_or_insert_with(std::time::Instant::now);
        if current.shown.elapsed() < REDRAW {
            return;
        }
        current.shown = std::time::Instant::now();
        self.bar.set_message(counted(&current.message, done, total, started.elapsed()));
    }
}

/// `message` with item `done + 1` of `total` and, once one is done, the ETA at the pace of the
/// `done` that took `elapsed`: `talos: derivatives (12 of 39, ETA 3 seconds)`.
fn counted(message: &str, done: usize, total: usize, elapsed: Duration) -> String {
    let eta = remaining(elapsed, done, total).map(|d| format!(", ETA {}", indicatif::HumanDuration(d)));
    format!("{message} ({} of {total}{})", done + 1, eta.unwrap_or_default())
}

/// The time `total - done` more items take at the pace of the `done` that took `elapsed`
/// (none before the first is done).
fn remaining(elapsed: Duration, done: usize, total: usize) -> Option<Duration> {
    (done > 0).then(|| elapsed.mul_f64(total.saturating_sub(done) as f64 / done as f64))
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

    #[test]
    fn the_eta_is_the_pace_so_far_times_what_is_left() {
        assert_eq!(remaining(Duration::from_secs(3), 0, 10), None);
        // 2 items in 4 s: 8 left take 16 s; none left take none.
        assert_eq!(remaining(Duration::from_secs(4), 2, 10), Some(Duration::from_secs(16)));
        assert_eq!(remaining(Duration::from_secs(4), 10, 10), Some(Duration::ZERO));
    }

    #[test]
    fn a_count_follows_the_stage_with_its_eta() {
        assert_eq!(counted("talos: derivatives", 0, 39, Duration::ZERO), "talos: derivatives (1 of 39)");
        let later = counted("talos: derivatives", 3, 39, Duration::from_secs(1));
        assert_eq!(later, "talos: derivatives (4 of 39, ETA 12 seconds)");
    }

    #[test]
    fn a_quick_stage_shows_its_name_and_a_slow_one_its_count() {
        use kane_sym::progress::{Observer, Stage};
        let bar = ProgressBar::hidden();
        let stages = Stages::new(bar.clone(), "talos");
        stages.stage(Stage::Derivatives);
        stages.items(0, 39);
        assert_eq!(bar.message(), "talos: derivatives");
        std::thread::sleep(REDRAW);
        stages.items(1, 39);
        assert!(bar.message().starts_with("talos: derivatives (2 of 39, ETA "), "{}", bar.message());
        stages.stage(Stage::Emitting);
        assert_eq!(bar.message(), "talos: emitting");
    }
}
