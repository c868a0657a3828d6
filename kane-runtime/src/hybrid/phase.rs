//! One phase of a hybrid run: the active set's right-hand side (its speeds mapped onto the
//! family's, the controller's inputs, the step hook projecting onto its constraints), the
//! integrator advancing it, and the contacts' event functions.

use super::HybridError;
use super::family::{Family, Source};
use super::run::{Control, HybridRun};
use crate::integrate::{Dopri5, Integrator, Rhs, Rk4, StepError, advances_time};
use crate::model::EvalError;
use crate::stabilize::project;
use std::vec;
use std::vec::Vec;

/// The integrator the run's `Method` names, kept between steps (Dormand–Prince's step size).
#[derive(Clone)]
pub(super) enum Stepper {
    Rk4(Rk4),
    Dopri5(Dopri5),
}

/// The active set's `[q'; u']` with the controller, the step hook normalizing and projecting.
struct PhaseRhs<'a> {
    cx: &'a Context<'a>,
    set: usize,
    p: &'a [f64],
    w: Vec<f64>,
    xm: Vec<f64>,
    dxm: Vec<f64>,
}

impl PhaseRhs<'_> {
    /// The set's state `[q; u_set]` from the family's `x` into `self.xm`.
    fn load_member(&mut self, x: &[f64]) {
        let (nq, perm) = (self.cx.nq, &self.cx.family.members[self.set].perm);
        self.xm[..nq].copy_from_slice(&x[..nq]);
        for (i, &j) in perm.iter().enumerate() {
            self.xm[nq + j] = x[nq + i];
        }
    }
}

impl Rhs for PhaseRhs<'_> {
    type Error = HybridError;
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), HybridError> {
        let nq = self.cx.nq;
        self.cx.control_at(t, x, &mut self.w);
        self.load_member(x);
        let m = self.cx.family.model(self.set);
        let (q, u) = self.xm.split_at(nq);
        let (dq, du) = self.dxm.split_at_mut(nq);
        let err = |error| self.cx.eval_error(t, self.set, error);
        m.q_dot(t, q, u, self.p, &self.w, dq).map_err(err)?;
        m.u_dot(t, q, u, self.p, &self.w, du).map_err(err)?;
        dx[..nq].copy_from_slice(dq);
        for (i, &j) in self.cx.family.members[self.set].perm.iter().enumerate() {
            dx[nq + i] = du[j];
        }
        Ok(())
    }

    fn begin_step(&mut self, t: f64, x: &mut [f64]) -> bool {
        self.cx.control_at(t, x, &mut self.w);
        self.load_member(x);
        let m = self.cx.family.model(self.set);
        let normalized = m.normalize(&mut self.xm[..self.cx.nq]);
        let projected = project(m, t, &mut self.xm, self.p, &self.w);
        let nq = self.cx.nq;
        x[..nq].copy_from_slice(&self.xm[..nq]);
        for (i, &j) in self.cx.family.members[self.set].perm.iter().enumerate() {
            x[nq + i] = self.xm[nq + j];
        }
        normalized || projected
    }
}

/// What does not change during a run.
pub(super) struct Context<'a> {
    pub(super) family: &'a Family,
    pub(super) run: &'a HybridRun,
    pub(super) control: Control<'a>,
    pub(super) nq: usize,
}

impl Context<'_> {
    pub(super) fn control_at(&self, t: f64, x: &[f64], w: &mut [f64]) {
        w.fill(0.0);
        (self.control)(t, &x[..self.nq], &x[self.nq..], w);
    }

    pub(super) fn eval_error(&self, t: f64, set: usize, error: EvalError) -> HybridError {
        HybridError::Eval { t, set: self.family.members[set].name, error }
    }

    /// Advance `x` from `ta` to `tb` in `set`; a stretch shorter than the integrators resolve
    /// (1e-13 of `|t|`, Dormand–Prince's floor being 1e-14) is left as it is (its change is
    /// rounding).
    pub(super) fn advance(
        &self,
        stepper: &mut Stepper,
        set: usize,
        p: &[f64],
        (ta, tb): (f64, f64),
        x: &mut [f64],
    ) -> Result<usize, HybridError> {
        if !advances_time(ta, tb - ta) || tb - ta <= 1e-13 * ta.abs().max(1.0) {
            return Ok(0);
        }
        let n = x.len();
        let nw = self.family.free_model().inputs().len();
        let mut f = PhaseRhs { cx: self, set, p, w: vec![0.0; nw], xm: vec![0.0; n], dxm: vec![0.0; n] };
        let mut calls = 0;
        match stepper {
            Stepper::Rk4(m) => m.advance(&mut f, ta, tb, x, &mut calls),
            Stepper::Dopri5(m) => m.advance(&mut f, ta, tb, x, &mut calls),
        }
        .map_err(|e| match e {
            StepError::Rhs(e) => e,
            StepError::StepTooSmall { t } => HybridError::Step { t, why: "the adaptive step collapsed".into() },
            StepError::StepBelowResolution { t, dt } => {
                HybridError::Step { t, why: format!("the step {dt:e} cannot advance time") }
            }
            StepError::TooManySteps { t, steps } => HybridError::Step { t, why: format!("{steps} steps, the bound") },
        })?;
        Ok(calls)
    }
}

/// The state of the run that events change: the active set, its parameters, the anchors.
pub(super) struct Phase {
    pub(super) set: usize,
    pub(super) params: Vec<f64>,
    /// Each family contact's anchor (where it landed).
    pub(super) anchors: Vec<[f64; 3]>,
}

impl Phase {
    /// Parameters of set `k` from the free model's and the anchors.
    pub(super) fn params_for(&self, family: &Family, run: &HybridRun, k: usize) -> Vec<f64> {
        let source = |s: &Source| match *s {
            Source::Shared(i) => run.params[i],
            Source::Anchor { contact, axis } => self.anchors[contact][axis],
        };
        family.members[k].params.iter().map(source).collect()
    }

    pub(super) fn enter(&mut self, family: &Family, run: &HybridRun, k: usize) {
        self.set = k;
        self.params = self.params_for(family, run, k);
    }
}

impl Context<'_> {
    /// Normalize and project `x` onto the active set's constraints.
    pub(super) fn project(&self, phase: &Phase, t: f64, x: &mut [f64]) {
        let nw = self.family.free_model().inputs().len();
        let n = x.len();
        let mut f = PhaseRhs {
            cx: self,
            set: phase.set,
            p: &phase.params,
            w: vec![0.0; nw],
            xm: vec![0.0; n],
            dxm: vec![0.0; n],
        };
        f.begin_step(t, x);
    }

    /// Each contact's event function at `(t, x)`: its height in swing, its normal force in
    /// stance; also the forces (3 per contact, zero in swing) into `forces`.
    pub(super) fn events(&self, phase: &Phase, t: f64, x: &[f64], forces: &mut [f64]) -> Result<Vec<f64>, HybridError> {
        let (family, nq) = (self.family, self.nq);
        let err = |e| self.eval_error(t, phase.set, e);
        let mut origins = vec![[0.0; 3]; family.contacts.len()];
        family.contact_origins(t, &x[..nq], &self.run.params, &mut origins).map_err(err)?;
        let member = &family.members[phase.set];
        let mut w = vec![0.0; family.free_model().inputs().len()];
        self.control_at(t, x, &mut w);
        let mut um = vec![0.0; x.len() - nq];
        for (i, &j) in member.perm.iter().enumerate() {
            um[j] = x[nq + i];
        }
        let mut f = vec![0.0; 3 * member.contacts.len()];
        family.contact_forces(phase.set, t, &x[..nq], &um, &phase.params, &w, &mut f).map_err(err)?;
        forces.fill(0.0);
        let mut g: Vec<f64> = origins.iter().map(|o| o[2]).collect();
        for (k, &c) in member.contacts.iter().enumerate() {
            forces[3 * c..3 * c + 3].copy_from_slice(&f[3 * k..3 * k + 3]);
            g[c] = f[3 * k + 2];
        }
        Ok(g)
    }
}
