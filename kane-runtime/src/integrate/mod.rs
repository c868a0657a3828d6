//! Integrators for `x' = f(t, x)`.
//!
//! Written here rather than taken from a crate such as `differential-equations` because the
//! right-hand side is fallible (a singular `T`, a non-finite `u'` must stop the run with the
//! model's error, not turn into NaN steps), because later stages hook into each accepted step
//! (constraint projection, re-partitioning at toggle positions), and because these two methods
//! are short and fully tested against analytic solutions here.

mod dopri5;
mod rk4;

pub use dopri5::Dopri5;
pub use rk4::Rk4;

/// A fallible right-hand side `f(t, x, dx)`.
pub trait Rhs {
    /// The error a call can return.
    type Error;
    /// Write `x'` into `dx`.
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Self::Error>;
    /// Called before each step (attempt) from `(t, x)`, so a right-hand side that is piecewise
    /// defined (a partitioned model) can fix its piece for the whole step and stay smooth
    /// within it, and so a stabilized simulation can project `x` back onto its constraints
    /// after each accepted step. Returns whether the piece or `x` changed (cached evaluations
    /// at `(t, x)` are then stale). The default does nothing.
    fn begin_step(&mut self, _t: f64, _x: &mut [f64]) -> bool {
        false
    }
}

impl<E, F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>> Rhs for F {
    type Error = E;
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), E> {
        self(t, x, dx)
    }
}

/// The most steps (attempts, for the adaptive method) one integration may take: 10^8, minutes
/// to hours of work even for a small model. A fixed step that would need more is refused before
/// the first step, and an adaptive run that reaches it stops with [`StepError::TooManySteps`],
/// so neither a tiny step nor a collapsing adaptive one can run without end.
pub const MAX_STEPS: u64 = 100_000_000;

/// Whether a step `dt` can advance time from `t`: it must exceed `f64::EPSILON * max(|t|, 1)`,
/// the tolerance below which [`Rk4`] treats the rest of an interval as rounding and stops.
/// (Below about half of that, `t + dt == t` in `f64`.)
pub fn advances_time(t: f64, dt: f64) -> bool {
    dt > f64::EPSILON * t.abs().max(1.0)
}

/// Why an integration stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum StepError<E> {
    /// The right-hand side failed.
    Rhs(E),
    /// The adaptive step size fell below what `t` can resolve.
    StepTooSmall {
        /// Where.
        t: f64,
    },
    /// The fixed step cannot advance time at `t` (see [`advances_time`]).
    StepBelowResolution {
        /// Where.
        t: f64,
        /// The step.
        dt: f64,
    },
    /// More than [`MAX_STEPS`] steps: needed (a fixed step, refused before the first step) or
    /// taken (an adaptive one, stopped at `t`).
    TooManySteps {
        /// Where the integration stopped (its start, for a fixed step).
        t: f64,
        /// The steps needed or taken.
        steps: f64,
    },
}

/// An integrator that advances `x` from `t0` to `t1` exactly.
pub trait Integrator {
    /// Advance, counting right-hand-side calls into `calls`.
    fn advance<R: Rhs>(
        &mut self,
        f: &mut R,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        calls: &mut usize,
    ) -> Result<(), StepError<R::Error>>;
}
