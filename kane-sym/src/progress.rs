//! Progress of a derivation, for whoever shows it: the stages of [`crate::generate::derive`],
//! [`crate::tree::Tree::derive`] and [`crate::tree::Tree::derive_contacts`] in the order they
//! run, and counts where a stage has them: the candidate forms of [`crate::tree::Form::Auto`],
//! the bodies and loads of a dense derivation's [`Stage::Forces`] (Kane's sums, the part that
//! takes the CAS's time), the directions of [`Stage::Derivatives`] where a derivative takes
//! one pass over the graph per direction (a `System`'s, a small tree's forward mode, a
//! contact set's along its manifold) and the functions of [`Stage::Emitting`]. A tree's own
//! passes go uncounted: each is one walk over the bodies on the code generator's graph,
//! milliseconds for a humanoid, the analytic recursions of its derivatives included (one
//! forward and one backward pass for every column at once).
//!
//! An [`Observer`] is carried by [`crate::generate::Options::progress`]; the default carries
//! none, and then reporting costs one thread-local read per stage (a handful per derivation).
//! The derivation reports on the thread that called it, and kane-sym draws nothing itself: a
//! command line shows the stages with a progress bar, a build script may log them.
//!
//! ```
//! use kane_sym::progress::{Observer, Progress, Stage};
//! use std::sync::{Arc, Mutex};
//!
//! #[derive(Default)]
//! struct Log(Mutex<Vec<Stage>>);
//! impl Observer for Log {
//!     fn stage(&self, stage: Stage) {
//!         self.0.lock().unwrap().push(stage);
//!     }
//! }
//!
//! let log = Arc::new(Log::default());
//! let mut options = kane_sym::generate::Options::default();
//! options.progress = Progress::to(log.clone());
//! let system = kane_sym::models::by_name("paper_ex1").unwrap().unwrap();
//! kane_sym::generate::derive(&system, &options).unwrap().emit(&options.codegen).unwrap();
//! let stages = log.0.lock().unwrap().clone();
//! assert_eq!(stages.first(), Some(&Stage::Checking));
//! assert_eq!(stages.last(), Some(&Stage::Emitting));
//! ```

use std::cell::RefCell;
use std::fmt;
use std::sync::Arc;

/// A stage of a derivation. The dense (`System`) path runs [`Stage::Kinematics`] to
/// [`Stage::Lowering`] in order (skipping what the options do not ask for); a tree's recursive
/// forms run [`Stage::Kinematics`], [`Stage::Forces`], [`Stage::MassMatrix`],
/// [`Stage::Solving`]; every module ends with [`Stage::Emitting`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Stage {
    /// Checking the model and the options before deriving.
    Checking,
    /// One candidate form of [`crate::tree::Form::Auto`] (its name), counted among the candidates.
    Candidate(&'static str),
    /// The kinematic equations `q' = C u + D` (a tree: the joints' local transforms).
    Kinematics,
    /// Velocities, angular velocities and the partial velocities.
    PartialVelocities,
    /// The generalized forces `F`, `Q`, `L` (a tree: the recursive Newton-Euler bias); a
    /// dense derivation counts its loads and bodies.
    Forces,
    /// The constraint matrices `A`, `B` and their rates.
    Constraints,
    /// Kinetic and potential energy.
    Energy,
    /// A tree's mass matrix (composite rigid bodies).
    MassMatrix,
    /// Solving for `u'` (a symbolic inverse, a numeric solve, a tree's factorization).
    Solving,
    /// The joint-space functions (mass matrix, bias, gravity, inverse dynamics, frames).
    JointSpace,
    /// Derivatives of `u'`, of the inverse dynamics or along a contact set's constraints,
    /// counted by direction (a coordinate, a speed, an input) where each takes a pass of its
    /// own (a `System`'s, a small tree's forward mode, a contact set's).
    Derivatives,
    /// Lowering the expressions to the code generator's graph.
    Lowering,
    /// Emitting the Rust module, counted by function (the last item prints the module).
    Emitting,
}

impl Stage {
    /// The stage as a short phrase, e.g. `partial velocities`.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Checking => "checking",
            Stage::Candidate(form) => form,
            Stage::Kinematics => "kinematics",
            Stage::PartialVelocities => "partial velocities",
            Stage::Forces => "generalized forces",
            Stage::Constraints => "constraints",
            Stage::Energy => "energy",
            Stage::MassMatrix => "mass matrix",
            Stage::Solving => "solving for u'",
            Stage::JointSpace => "joint-space functions",
            Stage::Derivatives => "derivatives",
            Stage::Lowering => "lowering",
            Stage::Emitting => "emitting",
        }
    }
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Receives a derivation's progress. Called on the deriving thread, between stages (never
/// while Symbolica is in the middle of one), so an observer may take its time.
pub trait Observer: Send + Sync {
    /// `stage` begins.
    fn stage(&self, stage: Stage);

    /// `done` of `total` items of the current stage are done (only stages that count call it).
    fn items(&self, done: usize, total: usize) {
        let _ = (done, total);
    }
}

/// The observer a derivation reports to, if any: [`Progress::none`] by default. Cloning
/// shares the observer.
#[derive(Clone, Default)]
pub struct Progress(Option<Arc<dyn Observer>>);

impl Progress {
    /// Report to nobody.
    pub fn none() -> Self {
        Progress(None)
    }

    /// Report to `observer`.
    pub fn to(observer: Arc<dyn Observer>) -> Self {
        Progress(Some(observer))
    }

    /// Run `f` with this observer receiving the stages reported inside it (the previous one
    /// is restored after, also if `f` panics).
    pub(crate) fn scope<R>(&self, f: impl FnOnce() -> R) -> R {
        struct Restore(Option<Arc<dyn Observer>>);
        impl Drop for Restore {
            fn drop(&mut self) {
                CURRENT.with(|c| *c.borrow_mut() = self.0.take());
            }
        }
        if self.0.is_none() {
            return f();
        }
        let _restore = Restore(CURRENT.with(|c| c.replace(self.0.clone())));
        f()
    }
}

// A derivation that panics (`catch_unwind` around one, as the tests do) leaves at most an
// observer that heard part of it: reporting carries no state the derivation relies on, so
// options carrying one stay unwind-safe, as they were before they could.
impl std::panic::UnwindSafe for Progress {}
impl std::panic::RefUnwindSafe for Progress {}

impl fmt::Debug for Progress {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.0.is_some() { "Progress(observed)" } else { "Progress(none)" })
    }
}

thread_local! {
    /// The observer of the derivation running on this thread.
    static CURRENT: RefCell<Option<Arc<dyn Observer>>> = const { RefCell::new(None) };
}

/// The observer in scope, cloned out of the cell (an observer may itself derive).
fn current() -> Option<Arc<dyn Observer>> {
    CURRENT.with(|c| c.borrow().clone())
}

/// Report that `stage` begins to the observer in scope, if any.
pub(crate) fn stage(stage: Stage) {
    if let Some(o) = current() {
        o.stage(stage)
    }
}

/// Report `done` of `total` items of the current stage to the observer in scope, if any.
pub(crate) fn items(done: usize, total: usize) {
    if let Some(o) = current() {
        o.items(done, total)
    }
}

/// The items of a stage that counts them (the bodies of a dense derivation, the directions
/// of a derivative, the functions of an emission), told to the observer in scope as each
/// begins: [`Count::next`] reports `done` of `total`, then counts one more done.
pub(crate) struct Count {
    done: usize,
    total: usize,
}

impl Count {
    /// A stage of `total` items, none done.
    pub(crate) fn of(total: usize) -> Count {
        Count { done: 0, total }
    }

    /// The next item begins.
    pub(crate) fn next(&mut self) {
        items(self.done, self.total);
        self.done = (self.done + 1).min(self.total);
    }
}
