//! The classical fixed-step fourth-order Runge–Kutta method.

use super::{Integrator, Rhs, StepError};

/// RK4 with step `dt` (the last step of an interval is shortened to land on its end).
#[derive(Clone, Debug)]
pub struct Rk4 {
    /// Step size.
    pub dt: f64,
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
        let n = x.len();
        let (mut k1, mut k2, mut k3, mut k4, mut tmp) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut t = t0;
        while t < t1 {
            let h = self.dt.min(t1 - t);
            if h <= f64::EPSILON * t.abs().max(1.0) {
                break;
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
