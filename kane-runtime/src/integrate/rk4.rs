//! The classical fixed-step fourth-order Runge–Kutta method.

use super::{Integrator, MAX_STEPS, Rhs, StepError, advances_time};

/// RK4 with step `dt` (the last step of an interval is shortened to land on its end).
#[derive(Clone, Debug)]
pub struct Rk4 {
    /// Step size.
    pub dt: f64,
}

impl Rk4 {
    /// Whether `dt` can cover `[t0, t1]`: it must advance time everywhere on it (checked at the
    /// end of largest magnitude, where `f64` is coarsest) and need at most [`MAX_STEPS`] steps.
    /// [`Integrator::advance`] checks this first, so a step below the resolution of `t` is an
    /// error rather than a run that silently never moves.
    pub fn check<E>(&self, t0: f64, t1: f64) -> Result<(), StepError<E>> {
        let far = if t0.abs() >= t1.abs() { t0 } else { t1 };
        if !advances_time(far, self.dt) {
            return Err(StepError::StepBelowResolution { t: far, dt: self.dt });
        }
        let steps = ((t1 - t0) / self.dt).ceil();
        if steps > MAX_STEPS as f64 {
            return Err(StepError::TooManySteps { t: t0, steps });
        }
        Ok(())
    }
}

impl Integrator for Rk4 {
    fn advance<R: Rhs>(
        &mut self,
        f: &mut R,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        calls: &mut usize,
    ) -> Result<(), StepError<R::Error>> {
        self.check(t0, t1)?;
        let n = x.len();
        let (mut k1, mut k2, mut k3, mut k4, mut tmp) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut t = t0;
        while t < t1 {
            let h = self.dt.min(t1 - t);
            if !advances_time(t, h) {
                break; // what is left of the interval is rounding (`check` refused a tiny `dt`)
            }
            f.begin_step(t, x);
            f.eval(t, x, &mut k1).map_err(StepError::Rhs)?;
            for i in 0..n {
                tmp[i] = x[i] + 0.5 * h * k1[i];
            }
            f.eval(t + 0.5 * h, &tmp, &mut k2).map_err(StepError::Rhs)?;
            for i in 0..n {
                tmp[i] = x[i] + 0.5 * h * k2[i];
            }
            f.eval(t + 0.5 * h, &tmp, &mut k3).map_err(StepError::Rhs)?;
            for i in 0..n {
                tmp[i] = x[i] + h * k3[i];
            }
            f.eval(t + h, &tmp, &mut k4).map_err(StepError::Rhs)?;
            for i in 0..n {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            *calls += 4;
            t = if t1 - (t + h) <= f64::EPSILON * t1.abs().max(1.0) { t1 } else { t + h };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x' = 1`, counting nothing itself: the integrator counts calls.
    fn clock(_t: f64, _x: &[f64], dx: &mut [f64]) -> Result<(), ()> {
        dx[0] = 1.0;
        Ok(())
    }

    #[test]
    fn a_step_below_the_resolution_of_t_is_refused_before_any_call() {
        // At t = 1 the spacing of f64 is 2.2e-16: 1e-17 cannot move t (the case), and
        // near t = 1e9 (spacing 1.2e-7) neither can 1e-8, although 1e8 such steps are allowed.
        for (t0, t1, dt) in [(0.0, 1.0, 1e-17), (1e9, 1e9 + 1.0, 1e-8), (0.0, 1.0, 0.0), (0.0, 1.0, f64::NAN)] {
            let (mut x, mut calls) = ([0.0], 0);
            let err = Rk4 { dt }.advance(&mut clock, t0, t1, &mut x, &mut calls).unwrap_err();
            assert!(matches!(err, StepError::StepBelowResolution { .. }), "dt {dt} from {t0}: {err:?}");
            assert_eq!((calls, x[0]), (0, 0.0), "nothing is integrated");
        }
    }

    #[test]
    fn more_steps_than_the_bound_are_refused_before_any_call() {
        let (mut x, mut calls) = ([0.0], 0);
        let err = Rk4 { dt: 1e-9 }.advance(&mut clock, 0.0, 1.0, &mut x, &mut calls).unwrap_err();
        // 1 / 1e-9 = 1e9 steps, ten times MAX_STEPS; ceil of the f64 quotient is exact to 1 step.
        assert!(matches!(err, StepError::TooManySteps { steps, .. } if (steps - 1e9).abs() <= 1.0), "{err:?}");
        assert_eq!(calls, 0);
        assert!(Rk4 { dt: 2e-8 }.check::<()>(0.0, 1.0).is_ok(), "5e7 steps are within the bound");
    }

    #[test]
    fn a_small_representable_step_still_integrates() {
        // dt = 1e-6 over [0, 1e-3]: 1000 steps of x' = 1, so x is the sum of the steps: 1000
        // roundings of at most half an ulp of 1e-3 (1.1e-19) each, plus at most 2.2e-16 left
        // out where the last step snaps to t1; 1e-15 bounds both.
        let (mut x, mut calls) = ([0.0], 0);
        Rk4 { dt: 1e-6 }.advance(&mut clock, 0.0, 1e-3, &mut x, &mut calls).unwrap();
        assert!((x[0] - 1e-3).abs() < 1e-15, "{}", x[0]);
        assert!((4000..=4004).contains(&calls), "1000 steps of 4 calls, one more for rounding: {calls}");
    }
}
