//! Switching the choice of independent speeds at toggle positions.
//!
//! Near a toggle position the constraint matrix `A` of `u_D = A u_I + B` grows without bound
//! and `T` becomes ill-conditioned (the paper's remark). A [`Partitioned`] model holds the same
//! system generated for several choices of dependent speeds and evaluates each call with the
//! one whose `A` is smallest (max-norm), so `T` stays well conditioned. The state is full
//! order in every partition (all speeds, by name), and on the constraint manifold every
//! partition gives the same `u'`, so switching changes nothing in the motion but the
//! conditioning: no jump, no restart.
//!
//! Off the manifold (inside a Runge–Kutta step, whose stages stray from it by the local error)
//! the partitions' `u'` differ slightly, so the choice is made once per step
//! ([`Model::begin_step`]): within a step the right-hand side stays smooth, and switches happen
//! only at step boundaries, where the state is as close to the manifold as the integration is.

use crate::model::{EvalError, Model, Output, Uses};
use core::cell::Cell;
use std::vec::Vec;

/// One system under several partitions into independent and dependent speeds.
pub struct Partitioned {
    members: Vec<&'static dyn Model>,
    /// `perm[k][i]`: position in member `k`'s `u` of speed `i` of member 0.
    perm: Vec<Vec<usize>>,
    /// The partition fixed for the current integration step, if an integrator set one.
    active: Cell<Option<usize>>,
}

impl Partitioned {
    /// Combine `members` (the first defines the order of speeds seen by callers). They must be
    /// the same system: same coordinates, parameters, inputs and set of speed names.
    pub fn new(members: &[&'static dyn Model]) -> Result<Self, String> {
        let first = *members.first().ok_or("no partitions given")?;
        let mut perm = Vec::new();
        for m in members {
            if m.coordinates() != first.coordinates()
                || m.parameters() != first.parameters()
                || m.inputs() != first.inputs()
            {
                return Err(format!("`{}` and `{}` are not the same system", m.name(), first.name()));
            }
            let p: Option<Vec<usize>> = first.speeds().iter().map(|s| m.speeds().iter().position(|t| t == s)).collect();
            perm.push(p.ok_or_else(|| format!("`{}` and `{}` have different speeds", m.name(), first.name()))?);
        }
        Ok(Partitioned { members: members.to_vec(), perm, active: Cell::new(None) })
    }

    /// The index of the best-conditioned partition at `(t, q)`: the smallest `max |A_ij|`.
    pub fn choose(&self, t: f64, q: &[f64], p: &[f64], w: &[f64]) -> usize {
        let mut best = (0, f64::INFINITY);
        for (k, m) in self.members.iter().enumerate() {
            let mut a = vec![0.0; (m.nu() - m.n_independent()) * m.n_independent()];
            let size = match m.constraint_matrix(t, q, p, w, &mut a) {
                Ok(()) => a.iter().fold(0.0f64, |s, x| s.max(x.abs())),
                Err(_) => f64::INFINITY,
            };
            if size < best.1 {
                best = (k, size);
            }
        }
        best.0
    }

    /// The partition to evaluate with: the one fixed for this step, else the best one here.
    fn current(&self, t: f64, q: &[f64], p: &[f64], w: &[f64]) -> usize {
        self.active.get().unwrap_or_else(|| self.choose(t, q, p, w))
    }

    /// The member models.
    pub fn members(&self) -> &[&'static dyn Model] {
        &self.members
    }

    fn to_member(&self, k: usize, u: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; u.len()];
        for (i, &j) in self.perm[k].iter().enumerate() {
            out[j] = u[i];
        }
        out
    }

    fn unpermute(&self, k: usize, v: &[f64], out: &mut [f64]) {
        for (i, &j) in self.perm[k].iter().enumerate() {
            out[i] = v[j];
        }
    }

    /// Speeds' rates `out` from `eval(member, u in its order, its out)` in the partition of the
    /// step, mapped back to the caller's speed order.
    #[allow(clippy::too_many_arguments)]
    fn accelerations(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
        p: &[f64],
        w: &[f64],
        out: &mut [f64],
        eval: impl Fn(&dyn Model, &[f64], &mut [f64]) -> Result<(), EvalError>,
    ) -> Result<(), EvalError> {
        self.check("u", u)?;
        self.check("out", out)?;
        let k = self.current(t, q, p, w);
        let mut v = vec![0.0; out.len()];
        eval(self.members[k], &self.to_member(k, u), &mut v)?;
        self.unpermute(k, &v, out);
        Ok(())
    }

    fn check(&self, what: &'static str, s: &[f64]) -> Result<(), EvalError> {
        if s.len() != self.members[0].nu() {
            return Err(EvalError::Dimension { argument: what, expected: self.members[0].nu(), found: s.len() });
        }
        Ok(())
    }
}

impl Model for Partitioned {
    fn name(&self) -> &'static str {
        self.members[0].name()
    }
    fn coordinates(&self) -> &'static [&'static str] {
        self.members[0].coordinates()
    }
    fn speeds(&self) -> &'static [&'static str] {
        self.members[0].speeds()
    }
    fn n_independent(&self) -> usize {
        self.members[0].n_independent()
    }
    fn parameters(&self) -> &'static [&'static str] {
        self.members[0].parameters()
    }
    fn inputs(&self) -> &'static [&'static str] {
        self.members[0].inputs()
    }
    fn n_position_constraints(&self) -> usize {
        self.members[0].n_position_constraints()
    }
    fn has_constraint_forces(&self) -> bool {
        self.members.iter().all(|m| m.has_constraint_forces())
    }
    fn uses(&self, output: Output) -> Uses {
        // Members are one system; the first one's use sets stand for all of them.
        self.members[0].uses(output)
    }
    fn begin_step(&self, t: f64, q: &[f64], p: &[f64], w: &[f64]) -> bool {
        let k = self.choose(t, q, p, w);
        self.active.replace(Some(k)) != Some(k)
    }
    fn q_dot(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        self.check("u", u)?;
        let k = self.current(t, q, p, w);
        self.members[k].q_dot(t, q, &self.to_member(k, u), p, w, out)
    }
    fn u_dot(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        self.accelerations(t, q, u, p, w, out, |m, u, v| m.u_dot(t, q, u, p, w, v))
    }
    /// Baumgarte's shift is formed in the partition of the step, from its own residuals.
    fn u_dot_baumgarte(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
        p: &[f64],
        w: &[f64],
        alpha: f64,
        beta: f64,
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        self.accelerations(t, q, u, p, w, out, |m, u, v| m.u_dot_baumgarte(t, q, u, p, w, alpha, beta, v))
    }
    fn constraint_forces(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
        u_dot: &[f64],
        p: &[f64],
        w: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        self.check("u", u)?;
        self.check("out", out)?;
        let k = self.choose(t, q, p, w);
        let mut v = vec![0.0; out.len()];
        self.members[k].constraint_forces(t, q, &self.to_member(k, u), &self.to_member(k, u_dot), p, w, &mut v)?;
        self.unpermute(k, &v, out);
        Ok(())
    }
    fn constraint_matrix(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        self.members[self.choose(t, q, p, w)].constraint_matrix(t, q, p, w, out)
    }
    fn residual_position(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        self.members[0].residual_position(t, q, p, w, out)
    }
    fn position_jacobian(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        self.members[0].position_jacobian(t, q, p, w, out)
    }
    fn has_energy(&self) -> bool {
        self.members[0].has_energy()
    }
    /// The energy does not depend on the partition: the first one's (caller's speed order).
    fn energy(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        self.members[0].energy(t, q, u, p, w, out)
    }
    /// The residuals `u_D - A u_I - B` of the first partition (whose dependent speeds the
    /// caller's speed order names); where that partition is singular, those of the active one.
    fn residual_velocity(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
        p: &[f64],
        w: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        self.check("u", u)?;
        match self.members[0].residual_velocity(t, q, u, p, w, out) {
            Err(EvalError::NonFinite { .. }) => {
                let k = self.choose(t, q, p, w);
                self.members[k].residual_velocity(t, q, &self.to_member(k, u), p, w, out)
            }
            r => r,
        }
    }
}
