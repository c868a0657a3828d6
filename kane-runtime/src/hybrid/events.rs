//! Events: which contacts cross, where the crossing is (bisection on the step), and what a
//! switch of sets records.
//!
//! Every contact of the family has one event function at a state: in swing its height above
//! the ground, in stance its normal force. An event is a sign change from positive to
//! non-positive over a step. Bisection brackets the first one: at each trial time the state
//! is the integrator's own solution from the step's start, so the bracket `[lo, hi]` (the
//! functions all positive at `lo`, one non-positive at `hi`, `hi - lo <= tol`) holds the
//! event of the integrated motion; the located time `hi` is within `tol` of it, plus the
//! integrator's error in the event function divided by its rate. Bisection rather than the
//! step's interpolant because the integrators here keep no dense output, and because a
//! re-integrated state is as accurate as the step itself, where RK4's cubic interpolant
//! would not be (it is one order lower).

use std::vec::Vec;

/// A switch of contact sets during a hybrid run.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// The located time: the end of the final bracket, where the event has happened.
    pub t: f64,
    /// The final bracket's width (at most the run's `event_tol`; 0 for a switch at a set's
    /// start, where a stance foot already pulls).
    pub bracket: f64,
    /// The contacts that landed.
    pub touchdown: Vec<&'static str>,
    /// The contacts that lifted off.
    pub liftoff: Vec<&'static str>,
    /// The set before.
    pub from: &'static str,
    /// The set after.
    pub to: &'static str,
    /// The coordinates at the event.
    pub q: Vec<f64>,
    /// The speeds just before (the family's speed order).
    pub u_before: Vec<f64>,
    /// The speeds just after: the new set's plastic impact at a touchdown, else `u_before`.
    pub u_after: Vec<f64>,
    /// `u^T M u / 2` just before.
    pub kinetic_before: f64,
    /// `u^T M u / 2` just after.
    pub kinetic_after: f64,
}

impl Event {
    /// The kinetic energy the impact took (zero at a lift-off).
    pub fn energy_lost(&self) -> f64 {
        self.kinetic_before - self.kinetic_after
    }
}

/// Whether some contact's event function went from positive (`before`) to non-positive
/// (`after`).
pub(super) fn crossed(before: &[f64], after: &[f64]) -> bool {
    before.iter().zip(after).any(|(a, b)| *a > 0.0 && *b <= 0.0)
}

/// The contacts that switch at a located event: those positive at the step's start that are
/// non-positive at `hi`, or that their line through `(lo, g_lo)` and `(hi, g_hi)` takes to
/// zero within `tol` after `hi` (they cross within the located tolerance: a landing on
/// several feet at once is one event).
pub(super) fn switching(start: &[f64], (lo, g_lo): (f64, &[f64]), (hi, g_hi): (f64, &[f64]), tol: f64) -> Vec<usize> {
    let width = hi - lo;
    (0..start.len())
        .filter(|&c| {
            let rate = if width > 0.0 { (g_hi[c] - g_lo[c]) / width } else { 0.0 };
            start[c] > 0.0 && (g_hi[c] <= 0.0 || g_hi[c] + rate * tol <= 0.0)
        })
        .collect()
}

/// Bisect `[lo, hi]` on `crossed(tau)` (false at `lo`, true at `hi`) until `hi - lo <= tol`
/// or no floating-point time lies strictly between them; returns the final `(lo, hi)`. At
/// most 2100 halvings (from `f64::MAX` to the smallest step), so it always ends.
///
/// ```
/// use kane_runtime::hybrid::locate_bracket;
/// // The root of t^2 - 2 on [1, 2], to 1e-12.
/// let (lo, hi) = locate_bracket(1.0, 2.0, 1e-12, |t| Ok::<_, ()>(t * t - 2.0 >= 0.0)).unwrap();
/// assert!(hi - lo <= 1e-12 && lo <= 2f64.sqrt() && 2f64.sqrt() <= hi);
/// ```
pub fn locate_bracket<E>(
    mut lo: f64,
    mut hi: f64,
    tol: f64,
    mut crossed: impl FnMut(f64) -> Result<bool, E>,
) -> Result<(f64, f64), E> {
    for _ in 0..2100 {
        let mid = lo + 0.5 * (hi - lo);
        if hi - lo <= tol || mid <= lo || mid >= hi {
            break;
        }
        if crossed(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bisection_brackets_the_root_to_the_tolerance_and_stops_at_resolution() {
        let root = 0.3f64.sqrt();
        let (lo, hi) = locate_bracket(0.0, 1.0, 1e-9, |t| Ok::<_, ()>(t * t >= 0.3)).unwrap();
        assert!(hi - lo <= 1e-9 && lo < root && root <= hi, "{lo} {hi}");
        // A tolerance below what f64 resolves ends at adjacent floats, not in a loop.
        let (lo, hi) = locate_bracket(0.0, 1.0, 0.0, |t| Ok::<_, ()>(t * t >= 0.3)).unwrap();
        assert_eq!(hi, f64::from_bits(lo.to_bits() + 1));
        // The closure's error stops it.
        assert_eq!(locate_bracket(0.0, 1.0, 1e-9, |_| Err::<bool, _>("no")), Err("no"));
    }

    #[test]
    fn contacts_crossing_within_the_tolerance_switch_together() {
        // Two feet falling at 1 m/s: one at zero at hi, one 1e-13 m above it (crossing 1e-13 s
        // later, within the 1e-12 tolerance), one 1e-9 m above (later), and one that started
        // at the ground (not positive at the start: not an event).
        let start = [0.1, 0.1, 0.1, 0.0];
        let (lo, hi) = (1.0 - 1e-12, 1.0);
        let g_lo = [1e-12, 1e-12 + 1e-13, 1e-9 + 1e-12, -1e-3];
        let g_hi = [0.0, 1e-13, 1e-9, -1e-3];
        assert_eq!(switching(&start, (lo, &g_lo), (hi, &g_hi), 1e-12), vec![0, 1]);
        assert!(crossed(&start, &g_hi) && !crossed(&start, &g_lo));
    }
}
