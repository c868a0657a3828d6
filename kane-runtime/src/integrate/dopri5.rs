//! Dormand–Prince 5(4): an adaptive embedded Runge–Kutta pair (first same as last), with the
//! standard error-per-step control on `atol + rtol |x|`.

use super::{Integrator, MAX_STEPS, Rhs, StepError};

/// Adaptive Dormand–Prince 5(4).
#[derive(Clone, Debug)]
pub struct Dopri5 {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// The step size to try next (kept between calls).
    pub h: f64,
    /// Step attempts so far, accepted or rejected (kept between calls).
    pub steps: u64,
    /// The most attempts allowed over all calls ([`MAX_STEPS`] from [`Dopri5::new`]); the
    /// next one fails with [`StepError::TooManySteps`].
    pub max_steps: u64,
}

impl Dopri5 {
    /// Tolerances `rtol`, `atol`; the first step is chosen automatically.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Dopri5 { rtol, atol, h: 0.0, steps: 0, max_steps: MAX_STEPS }
    }

    /// The first step from the scale of `x` and `x' = dx` (Hairer, Nørsett & Wanner, II.4).
    fn initial_step(&self, x: &[f64], dx: &[f64]) -> f64 {
        let (mut d0, mut d1) = (0.0f64, 0.0f64);
        for i in 0..x.len() {
            let sc = self.atol + self.rtol * x[i].abs();
            d0 += (x[i] / sc).powi(2);
            d1 += (dx[i] / sc).powi(2);
        }
        let n = x.len() as f64;
        let (d0, d1) = ((d0 / n).sqrt(), (d1 / n).sqrt());
        if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }
    }

    /// The six new stages of a step `h` from `(t, x)` (`k[0]` is `x'` there), the fifth-order
    /// solution into `x5`, and the RMS of the embedded error estimate over `atol + rtol |x|`.
    #[allow(clippy::too_many_arguments)]
    fn try_step<R: Rhs>(
        &self,
        f: &mut R,
        t: f64,
        h: f64,
        x: &[f64],
        k: &mut [Vec<f64>],
        tmp: &mut [f64],
        x5: &mut [f64],
    ) -> Result<f64, StepError<R::Error>> {
        let n = x.len();
        for s in 1..7 {
            for i in 0..n {
                let mut acc = x[i];
                for j in 0..s {
                    acc += h * A[s][j] * k[j][i];
                }
                tmp[i] = acc;
            }
            f.eval(t + C[s] * h, tmp, &mut k[s]).map_err(StepError::Rhs)?;
        }
        let mut err = 0.0f64;
        for i in 0..n {
            let (mut y5, mut e) = (x[i], 0.0);
            for s in 0..7 {
                y5 += h * B5[s] * k[s][i];
                e += h * (B5[s] - B4[s]) * k[s][i];
            }
            x5[i] = y5;
            let sc = self.atol + self.rtol * x[i].abs().max(y5.abs());
            err += (e / sc).powi(2);
        }
        Ok((err / n as f64).sqrt())
    }

    /// Count one more step attempt at `t`, refusing it beyond `max_steps`.
    fn count_step<E>(&mut self, t: f64) -> Result<(), StepError<E>> {
        if self.steps >= self.max_steps {
            return Err(StepError::TooManySteps { t, steps: self.steps as f64 });
        }
        self.steps += 1;
        Ok(())
    }
}

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// Fifth-order weights (same as the last row of `A`).
const B5: [f64; 7] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];
/// Fourth-order embedded weights.
const B4: [f64; 7] =
    [5179.0 / 57600.0, 0.0, 7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0];

impl Integrator for Dopri5 {
    fn advance<R: Rhs>(
        &mut self,
        f: &mut R,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        calls: &mut usize,
    ) -> Result<(), StepError<R::Error>> {
        let n = x.len();
        let mut k: Vec<Vec<f64>> = vec![vec![0.0; n]; 7];
        let mut tmp = vec![0.0; n];
        let mut x5 = vec![0.0; n];
        let mut t = t0;
        if t1 <= t0 {
            return Ok(());
        }
        f.begin_step(t, x);
        f.eval(t, x, &mut k[0]).map_err(StepError::Rhs)?;
        *calls += 1;
        if self.h <= 0.0 {
            self.h = self.initial_step(x, &k[0]);
        }
        while t < t1 {
            let mut h = self.h.min(t1 - t);
            let last = h >= t1 - t;
            if h <= 1e-14 * t.abs().max(1.0) {
                return Err(StepError::StepTooSmall { t });
            }
            self.count_step(t)?;
            if f.begin_step(t, x) {
                // The right-hand side changed piece: the first-same-as-last stage is stale.
                f.eval(t, x, &mut k[0]).map_err(StepError::Rhs)?;
                *calls += 1;
            }
            let err = self.try_step(f, t, h, x, &mut k, &mut tmp, &mut x5)?;
            *calls += 6;
            if err.is_nan() {
                // A non-finite stage: shrink hard and retry.
                self.h = h * 0.1;
                continue;
            }
            let factor = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
            if err <= 1.0 {
                t = if last { t1 } else { t + h };
                x.copy_from_slice(&x5);
                let (first, rest) = k.split_at_mut(6);
                first[0].copy_from_slice(&rest[0]); // first same as last
                if !last {
                    self.h = h * factor;
                } else {
                    self.h = self.h.max(h * factor.min(1.0));
                }
            } else {
                h *= factor.min(1.0);
                self.h = h;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator x'' = -x from (1, 0): the exact solution is (cos t, -sin t).
    fn oscillator(_t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ()> {
        dx[0] = x[1];
        dx[1] = -x[0];
        Ok(())
    }

    #[test]
    fn dopri5_meets_its_tolerance_on_the_oscillator() {
        for &tol in &[1e-6, 1e-9, 1e-12] {
            let mut x = [1.0, 0.0];
            let mut calls = 0;
            let mut m = Dopri5::new(tol, tol);
            m.advance(&mut oscillator, 0.0, 10.0, &mut x, &mut calls).unwrap();
            let err = ((x[0] - 10f64.cos()).powi(2) + (x[1] + 10f64.sin()).powi(2)).sqrt();
            // Global error of a local-error controller grows roughly with the number of
            // oscillation periods (~1.6 here): allow 100x the tolerance, far below 1.
            assert!(err < 100.0 * tol, "tol {tol}: error {err}");
        }
    }

    #[test]
    fn rk4_converges_at_fourth_order() {
        let err = |dt: f64| {
            let mut x = [1.0, 0.0];
            let mut calls = 0;
            crate::integrate::Rk4 { dt }.advance(&mut oscillator, 0.0, 5.0, &mut x, &mut calls).unwrap();
            ((x[0] - 5f64.cos()).powi(2) + (x[1] + 5f64.sin()).powi(2)).sqrt()
        };
        let ratio = err(0.02) / err(0.01);
        // Halving the step divides a fourth-order error by 2^4 = 16.
        assert!((ratio - 16.0).abs() < 1.0, "ratio {ratio}");
    }

    #[test]
    fn dopri5_stops_at_its_step_bound() {
        let (mut x, mut calls) = ([1.0, 0.0], 0);
        let mut m = Dopri5::new(1e-12, 1e-12);
        m.max_steps = 50;
        // 100 s of oscillation at 1e-12 takes thousands of steps: the 51st attempt is refused.
        let err = m.advance(&mut oscillator, 0.0, 100.0, &mut x, &mut calls).unwrap_err();
        assert!(
            matches!(err, StepError::TooManySteps { steps, t } if steps == 50.0 && t > 0.0 && t < 100.0),
            "{err:?}"
        );
        assert_eq!(m.steps, 50);
        assert_eq!(MAX_STEPS, Dopri5::new(1e-6, 1e-6).max_steps, "the default bound");
    }

    #[test]
    fn dopri5_underflow_is_an_error_not_an_endless_loop() {
        // x' = x^2 from x(0) = 1 is 1 / (1 - t): it blows up at t = 1, so steps toward t = 2
        // shrink until they fall below what t resolves (or the stages overflow to non-finite
        // errors, which shrink the step tenfold): either way StepTooSmall near t = 1.
        let mut blow_up = |_t: f64, x: &[f64], dx: &mut [f64]| -> Result<(), ()> {
            dx[0] = x[0] * x[0];
            Ok(())
        };
        let (mut x, mut calls) = ([1.0], 0);
        let mut m = Dopri5::new(1e-8, 1e-8);
        let err = m.advance(&mut blow_up, 0.0, 2.0, &mut x, &mut calls).unwrap_err();
        // The step collapses at the pole: steps scale with the distance 1 - t, so they reach
        // the 1e-14 floor a few orders of magnitude before it; 1e-3 is a loose bound on where.
        assert!(matches!(err, StepError::StepTooSmall { t } if (t - 1.0).abs() < 1e-3), "{err:?}");
        assert!(m.steps < 10_000, "a bounded number of attempts: {}", m.steps);
    }
}
