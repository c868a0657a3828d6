//! Keeping a simulation on its constraints.
//!
//! The paper's acceleration form keeps only the constraints' derivatives zero, so their values
//! drift with integration error (its Example 3 remark). Two remedies: [`project`] moves the
//! state back onto the constraints between steps; [`baumgarte_u_dot`] changes the
//! acceleration-level constraints so that drift decays by itself.

use crate::model::{EvalError, Model};
use std::vec;
use std::vec::Vec;

/// How constraint drift is controlled. The paper's acceleration form keeps the constraints'
/// derivatives zero, so their values drift with integration error (its Example 3 remark).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Stabilization {
    /// Integrate the acceleration form as it is.
    #[default]
    None,
    /// Before each step, move `q` back onto the configuration constraints by Gauss–Newton
    /// (minimal-norm corrections `dq = -J^T (J J^T)^-1 f` with the generated exact Jacobian
    /// `J`), then set the dependent speeds from the velocity constraints (`u_D = A u_I + B`).
    Projection,
    /// Baumgarte's stabilization: integrate [`Model::u_dot_corrected`] with the
    /// acceleration-level constraints `e_v' = 0` replaced by `e_v' = -2 alpha e_v - beta^2 h`,
    /// where `e_v = u_D - A u_I - B` are the velocity residuals and `h = J_D^+ f` carries the
    /// configuration residuals `f` into them (`J_D = (df/dq C)_D`, so `f' = J_D e_v` and
    /// `f'' + 2 alpha f' + beta^2 f = 0` to first order). Drift then decays at rates set by
    /// `alpha` and `beta` (in 1/s; `alpha = beta` is critically damped) instead of growing.
    /// Needs the model generated with `u_dot_corrected` (`Options::stabilization`).
    Baumgarte {
        /// Damping of the velocity residuals (1/s).
        alpha: f64,
        /// Stiffness of the configuration residuals (1/s).
        beta: f64,
    },
}

/// Project `x = [q; u]` onto the constraints (see [`Stabilization::Projection`]); returns
/// whether anything moved. Gives up quietly (leaving the state as it is) where the Jacobian
/// is singular: the step's own error check reports real trouble.
pub fn project(model: &dyn Model, t: f64, x: &mut [f64], p: &[f64], w: &[f64]) -> bool {
    let (nq, nu, ni, npos) = (model.nq(), model.nu(), model.n_independent(), model.n_position_constraints());
    let mut moved = false;
    let (q, u) = x.split_at_mut(nq);
    if npos > 0 {
        let mut f = vec![0.0; npos];
        let mut jac = vec![0.0; npos * nq];
        for _ in 0..4 {
            if model.residual_position(t, q, p, w, &mut f).is_err()
                || model.position_jacobian(t, q, p, w, &mut jac).is_err()
            {
                break;
            }
            let scale = q.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            if f.iter().all(|r| r.abs() <= 4.0 * f64::EPSILON * scale) {
                break;
            }
            let Some(dq) = min_norm(&jac, nq, &f) else { break };
            for (qk, d) in q.iter_mut().zip(dq) {
                *qk -= d;
            }
            moved = true;
        }
    }
    if nu > ni {
        let mut r = vec![0.0; nu - ni];
        if model.residual_velocity(t, q, u, p, w, &mut r).is_ok() && r.iter().any(|v| *v != 0.0) {
            // u_D - A u_I - B is linear in u_D with unit coefficient: one step is exact.
            for k in 0..nu - ni {
                u[ni + k] -= r[k];
            }
            moved = true;
        }
    }
    moved
}

/// The minimal-norm `x` with `J x = f`: `J^T (J J^T)^-1 f`, for `J` row-major with `cols`
/// columns and one row per entry of `f`; `None` where `J J^T` is singular.
fn min_norm(j: &[f64], cols: usize, f: &[f64]) -> Option<Vec<f64>> {
    let rows = f.len();
    let m = (0..rows)
        .map(|a| (0..rows).map(|b| (0..cols).map(|k| j[a * cols + k] * j[b * cols + k]).sum()).collect())
        .collect();
    let y = solve_dense(m, f.to_vec())?;
    Some((0..cols).map(|k| (0..rows).map(|a| j[a * cols + k] * y[a]).sum()).collect())
}

/// Gaussian elimination with partial pivoting for the small normal equations of [`min_norm`].
fn solve_dense(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for k in 0..n {
        let piv = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if a[piv][k] == 0.0 || a[piv][k].is_nan() {
            return None;
        }
        a.swap(k, piv);
        b.swap(k, piv);
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            let (pivot_rows, rest) = a.split_at_mut(i);
            for (x, y) in rest[0][k..].iter_mut().zip(&pivot_rows[k][k..]) {
                *x -= f * y;
            }
            b[i] -= f * b[k];
        }
    }
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * b[j]).sum();
        b[k] = (b[k] - s) / a[k][k];
    }
    Some(b)
}

/// `u'` under Baumgarte stabilization with gains `alpha`, `beta` (see
/// [`Stabilization::Baumgarte`]): the shift `-2 alpha e_v - beta^2 J_D^+ f` from the
/// generated residuals, the generated position Jacobian and `q' = C u + D` (whose columns `C_D`
/// it reads off by evaluating `q'` at unit dependent speeds: `q'` is affine in `u`), then the
/// generated [`Model::u_dot_corrected`]. On the constraints the shift is zero and this is `u_dot`.
///
/// # Errors
/// [`EvalError::NotGenerated`] when the model has no `u_dot_corrected`; [`EvalError::Singular`]
/// when `J_D J_D^T` is singular (the dependent speeds do not move every configuration
/// constraint: a toggle position of this partition); the model's own errors otherwise.
#[allow(clippy::too_many_arguments)]
pub fn baumgarte_u_dot<M: Model + ?Sized>(
    model: &M,
    t: f64,
    q: &[f64],
    u: &[f64],
    p: &[f64],
    w: &[f64],
    alpha: f64,
    beta: f64,
    out: &mut [f64],
) -> Result<(), EvalError> {
    let (nq, nu, ni, npos) = (model.nq(), model.nu(), model.n_independent(), model.n_position_constraints());
    let nd = nu - ni;
    if nd == 0 {
        return model.u_dot(t, q, u, p, w, out);
    }
    let mut shift = vec![0.0; nd];
    model.residual_velocity(t, q, u, p, w, &mut shift)?;
    for s in shift.iter_mut() {
        *s *= -2.0 * alpha;
    }
    if npos > 0 && beta != 0.0 {
        let mut f = vec![0.0; npos];
        model.residual_position(t, q, p, w, &mut f)?;
        if f.iter().any(|x| *x != 0.0) {
            let mut jac = vec![0.0; npos * nq];
            model.position_jacobian(t, q, p, w, &mut jac)?;
            // C_D column by column: q'(u + e_j) - q'(u) for the dependent speeds j.
            let (mut base, mut col) = (vec![0.0; nq], vec![0.0; nq]);
            model.q_dot(t, q, u, p, w, &mut base)?;
            let mut unit = u.to_vec();
            let mut jd = vec![0.0; npos * nd];
            for k in 0..nd {
                unit[ni + k] += 1.0;
                model.q_dot(t, q, &unit, p, w, &mut col)?;
                unit[ni + k] = u[ni + k];
                for i in 0..npos {
                    jd[i * nd + k] = (0..nq).map(|j| jac[i * nq + j] * (col[j] - base[j])).sum();
                }
            }
            let h = min_norm(&jd, nd, &f).ok_or(EvalError::Singular { pivot: 0 })?;
            for (s, h) in shift.iter_mut().zip(h) {
                *s -= beta * beta * h;
            }
        }
    }
    model.u_dot_corrected(t, q, u, p, w, &shift, out)
}
