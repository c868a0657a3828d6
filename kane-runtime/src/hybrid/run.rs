//! The hybrid run: its inputs checked, the active set integrated step by step, events
//! located and applied, samples recorded.

use super::HybridError;
use super::events::{Event, crossed, locate_bracket, switching};
use super::family::{Family, Source};
use crate::integrate::{Dopri5, Integrator, MAX_STEPS, Rhs, Rk4, StepError, advances_time};
use crate::model::EvalError;
use crate::simulate::{MAX_RECORD_BYTES, Method};
use crate::stabilize::project;
use std::string::{String, ToString};
use std::vec;
use std::vec::Vec;

/// The most events one run may have (touchdowns and lift-offs together): a motion that
/// switches more often chatters between sets, and is stopped with
/// [`HybridError::TooManyEvents`].
pub const MAX_EVENTS: usize = 10_000;

/// The controller: `control(t, q, u, w)` writes the inputs `w` (zeroed before each call) at
/// the state (`u` in the family's speed order). It is called at every stage of every step.
pub type Control<'a> = &'a dyn Fn(f64, &[f64], &[f64], &mut [f64]);

/// A hybrid run to perform.
#[derive(Clone, Debug)]
pub struct HybridRun {
    /// The set the motion starts in (its feet anchored where `q0` puts them).
    pub start_set: String,
    /// The free model's parameters (a set's other parameters are its anchors).
    pub params: Vec<f64>,
    /// Initial coordinates.
    pub q0: Vec<f64>,
    /// Initial speeds, in the free model's speed order (projected onto the start set).
    pub u0: Vec<f64>,
    /// Start time.
    pub t0: f64,
    /// End time.
    pub t_end: f64,
    /// Equally spaced samples recorded, both ends included (at least 2).
    pub samples: usize,
    /// The integrator.
    pub method: Method,
    /// The longest time between two checks of the event functions (s): with RK4, its step
    /// (every step checked). Two crossings of one function within one gap are not seen.
    pub event_gap: f64,
    /// The width to which an event's time is bracketed (s).
    pub event_tol: f64,
}

impl HybridRun {
    /// A run from `start_set` over one second, two samples, RK4 at 1 ms with every step
    /// checked, events to 1e-12 s; sizes left empty for the caller to fill.
    pub fn new(start_set: &str) -> Self {
        HybridRun {
            start_set: start_set.to_string(),
            params: vec![],
            q0: vec![],
            u0: vec![],
            t0: 0.0,
            t_end: 1.0,
            samples: 2,
            method: Method::Rk4 { dt: 1e-3 },
            event_gap: 1e-3,
            event_tol: 1e-12,
        }
    }

    /// Sizes, finiteness and ranges of everything, naming the first bad value; returns the
    /// start set's index.
    fn validate(&self, family: &Family) -> Result<usize, HybridError> {
        let free = family.free_model();
        let lists = [
            ("params", &self.params, free.parameters().len()),
            ("q0", &self.q0, free.nq()),
            ("u0", &self.u0, free.nu()),
        ];
        for (what, v, n) in lists {
            if v.len() != n {
                return Err(HybridError::Size { what, expected: n, found: v.len() });
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(invalid(format!("{what}[{i}]"), "is not finite"));
            }
        }
        if !(self.t0.is_finite() && self.t_end.is_finite() && self.t_end >= self.t0) {
            return Err(invalid("t_end".into(), "must be finite and at least t0"));
        }
        if self.samples < 2 {
            return Err(invalid("samples".into(), "must be at least 2"));
        }
        let per_sample = 8 * (1 + free.nq() + free.nu() + 4 * family.contacts.len() + 3) + 7 * 24 + 8;
        if self.samples as u128 * per_sample as u128 > u128::from(MAX_RECORD_BYTES) {
            return Err(invalid("samples".into(), "would make a record over MAX_RECORD_BYTES (1 GiB)"));
        }
        for (what, v) in [("event_gap", self.event_gap), ("event_tol", self.event_tol)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(invalid(what.into(), "must be positive and finite"));
            }
        }
        let step = match self.method {
            Method::Rk4 { dt } if !(dt > 0.0 && dt.is_finite()) => {
                return Err(invalid("dt".into(), "must be positive"));
            }
            Method::Rk4 { dt } => dt.min(self.event_gap),
            Method::Dopri5 { rtol, atol } if !(rtol > 0.0 && atol > 0.0 && rtol.is_finite() && atol.is_finite()) => {
                return Err(invalid("rtol, atol".into(), "must be positive and finite"));
            }
            Method::Dopri5 { .. } => self.event_gap,
        };
        let far = self.t0.abs().max(self.t_end.abs());
        if !advances_time(far, step) || (self.t_end - self.t0) / step > MAX_STEPS as f64 {
            return Err(invalid("event_gap".into(), "gives steps that time cannot resolve or more than MAX_STEPS"));
        }
        family.set_index(&self.start_set).ok_or(HybridError::UnknownSet { name: self.start_set.clone() })
    }
}

fn invalid(what: String, why: &'static str) -> HybridError {
    HybridError::Invalid { what, why }
}

/// The recorded hybrid motion.
#[derive(Clone, Debug, Default)]
pub struct HybridRecord {
    /// The family's sets' names ([`HybridRecord::set`] indexes them).
    pub set_names: Vec<&'static str>,
    /// The family's contacts: the columns of [`HybridRecord::forces`] and `heights`.
    pub contacts: Vec<&'static str>,
    /// Sample times.
    pub t: Vec<f64>,
    /// Coordinates at each sample.
    pub q: Vec<Vec<f64>>,
    /// Speeds at each sample (the free model's order).
    pub u: Vec<Vec<f64>>,
    /// The active set at each sample.
    pub set: Vec<usize>,
    /// Each contact's force on the robot, world axes, 3 per contact (zero in swing).
    pub forces: Vec<Vec<f64>>,
    /// Each contact's height above the ground.
    pub heights: Vec<Vec<f64>>,
    /// `u^T M u / 2` at each sample.
    pub kinetic: Vec<f64>,
    /// The potential energy (of the first set whose module has `energy`; empty if none).
    pub potential: Vec<f64>,
    /// The switches, in order.
    pub events: Vec<Event>,
    /// Right-hand-side evaluations, bisection's included.
    pub rhs_calls: usize,
}

/// The integrator a [`Method`] names, kept between steps (Dormand–Prince's step size).
#[derive(Clone)]
enum Stepper {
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
struct Context<'a> {
    family: &'a Family,
    run: &'a HybridRun,
    control: Control<'a>,
    nq: usize,
}

impl Context<'_> {
    fn control_at(&self, t: f64, x: &[f64], w: &mut [f64]) {
        w.fill(0.0);
        (self.control)(t, &x[..self.nq], &x[self.nq..], w);
    }

    fn eval_error(&self, t: f64, set: usize, error: EvalError) -> HybridError {
        HybridError::Eval { t, set: self.family.members[set].name, error }
    }

    /// Advance `x` from `ta` to `tb` in `set`; a stretch shorter than time resolves is left as
    /// it is (its change is rounding).
    fn advance(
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
struct Phase {
    set: usize,
    params: Vec<f64>,
    /// Each family contact's anchor (where it landed).
    anchors: Vec<[f64; 3]>,
}

impl Phase {
    /// Parameters of set `k` from the free model's and the anchors.
    fn params_for(&self, family: &Family, run: &HybridRun, k: usize) -> Vec<f64> {
        let source = |s: &Source| match *s {
            Source::Shared(i) => run.params[i],
            Source::Anchor { contact, axis } => self.anchors[contact][axis],
        };
        family.members[k].params.iter().map(source).collect()
    }

    fn enter(&mut self, family: &Family, run: &HybridRun, k: usize) {
        self.set = k;
        self.params = self.params_for(family, run, k);
    }
}

/// Integrate `run` over `family` under `control`, switching contact sets at touchdowns and
/// lift-offs (see the [module](super)), recording `run.samples` equally spaced samples and
/// every event.
///
/// # Errors
/// Bad input as [`HybridError::Size`], [`HybridError::Invalid`], [`HybridError::UnknownSet`],
/// [`HybridError::StartsBelowGround`], all before integrating; during the run
/// [`HybridError::NoContactSet`] (an event asks for a set not given),
/// [`HybridError::TooManyEvents`], [`HybridError::Eval`], [`HybridError::Step`].
pub fn simulate_hybrid(family: &Family, run: &HybridRun, control: Control<'_>) -> Result<HybridRecord, HybridError> {
    let start = run.validate(family)?;
    let cx = Context { family, run, control, nq: family.free_model().nq() };
    let mut phase = Phase { set: start, params: vec![], anchors: vec![[0.0; 3]; family.contacts.len()] };
    let mut x: Vec<f64> = run.q0.iter().chain(&run.u0).copied().collect();
    cx.anchor_start(&mut phase, &x)?;
    let mut rec =
        HybridRecord { set_names: family.set_names(), contacts: family.contacts.clone(), ..Default::default() };
    let mut stepper = match run.method {
        Method::Rk4 { dt } => Stepper::Rk4(Rk4 { dt }),
        Method::Dopri5 { rtol, atol } => Stepper::Dopri5(Dopri5::new(rtol, atol)),
    };
    let mut t = run.t0;
    cx.project(&phase, t, &mut x)?;
    cx.record(&phase, t, &x, &mut rec)?;
    let sample_time = |k: usize| run.t0 + (run.t_end - run.t0) * k as f64 / (run.samples - 1) as f64;
    for k in 1..run.samples {
        let ts = sample_time(k);
        while t < ts {
            // Land on the sample rather than leave a sliver of a step before it.
            let tb = if t + run.event_gap >= ts - 1e-9 * run.event_gap { ts } else { t + run.event_gap };
            t = cx.step(&mut stepper, &mut phase, (t, tb), &mut x, &mut rec)?;
        }
        cx.project(&phase, ts, &mut x)?;
        cx.record(&phase, ts, &x, &mut rec)?;
    }
    Ok(rec)
}

impl Context<'_> {
    /// Anchor the start set's feet where `q0` puts them; every other foot must be above the
    /// ground.
    fn anchor_start(&self, phase: &mut Phase, x: &[f64]) -> Result<(), HybridError> {
        let mut origins = vec![[0.0; 3]; self.family.contacts.len()];
        let t = self.run.t0;
        self.family
            .contact_origins(t, &x[..self.nq], &self.run.params, &mut origins)
            .map_err(|e| self.eval_error(t, 0, e))?;
        let held = &self.family.members[phase.set].contacts;
        for (c, o) in origins.iter().enumerate() {
            if held.contains(&c) {
                phase.anchors[c] = *o;
            } else if !(o[2] > 0.0) {
                return Err(HybridError::StartsBelowGround { contact: self.family.contacts[c], height: o[2] });
            }
        }
        phase.enter(self.family, self.run, phase.set);
        Ok(())
    }

    /// Normalize and project `x` onto the active set's constraints.
    fn project(&self, phase: &Phase, t: f64, x: &mut [f64]) -> Result<(), HybridError> {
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
        Ok(())
    }

    /// Each contact's event function at `(t, x)`: its height in swing, its normal force in
    /// stance; also the forces (3 per contact, zero in swing) into `forces`.
    fn events(&self, phase: &Phase, t: f64, x: &[f64], forces: &mut [f64]) -> Result<Vec<f64>, HybridError> {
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

    /// One step `[ta, tb]` with its events: integrate; where an event function changed sign,
    /// bisect, apply the switch at the located time and return it (the caller goes on from
    /// there); else return `tb`.
    fn step(
        &self,
        stepper: &mut Stepper,
        phase: &mut Phase,
        (ta, tb): (f64, f64),
        x: &mut [f64],
        rec: &mut HybridRecord,
    ) -> Result<f64, HybridError> {
        let mut scratch = vec![0.0; 3 * self.family.contacts.len()];
        let (xa, at_a) = (x.to_vec(), stepper.clone());
        let ga = self.events(phase, ta, x, &mut scratch)?;
        rec.rhs_calls += self.advance(stepper, phase.set, &phase.params, (ta, tb), x)?;
        let gb = self.events(phase, tb, x, &mut scratch)?;
        if !crossed(&ga, &gb) {
            return Ok(tb);
        }
        let (mut x_hi, mut g_hi, mut g_lo) = (x.to_vec(), gb, ga.clone());
        let (lo, hi) = locate_bracket(ta, tb, self.run.event_tol, |tau| {
            let (mut y, mut s) = (xa.clone(), at_a.clone());
            rec.rhs_calls += self.advance(&mut s, phase.set, &phase.params, (ta, tau), &mut y)?;
            let g = self.events(phase, tau, &y, &mut scratch)?;
            if crossed(&ga, &g) {
                (x_hi, g_hi) = (y, g);
                return Ok(true);
            }
            g_lo = g;
            Ok(false)
        })?;
        x.copy_from_slice(&x_hi);
        let changed = switching(&ga, (lo, &g_lo), (hi, &g_hi), self.run.event_tol);
        let held = &self.family.members[phase.set].contacts;
        let (lifted, touched): (Vec<usize>, Vec<usize>) = changed.into_iter().partition(|c| held.contains(c));
        self.switch(phase, hi, x, (&touched, &lifted), hi - lo, rec)?;
        self.release_pulling_feet(phase, hi, x, rec)?;
        Ok(hi)
    }

    /// Stance feet that pull the ground as a set starts lift off at once (a zero-width event).
    fn release_pulling_feet(
        &self,
        phase: &mut Phase,
        t: f64,
        x: &mut [f64],
        rec: &mut HybridRecord,
    ) -> Result<(), HybridError> {
        let mut scratch = vec![0.0; 3 * self.family.contacts.len()];
        loop {
            let g = self.events(phase, t, x, &mut scratch)?;
            let pulling: Vec<usize> =
                self.family.members[phase.set].contacts.iter().copied().filter(|&c| g[c] < 0.0).collect();
            if pulling.is_empty() {
                return Ok(());
            }
            self.switch(phase, t, x, (&[], &pulling), 0.0, rec)?;
        }
    }

    /// Switch to the set held by the active set's contacts less `lifted`, plus `touched`
    /// (anchored where they are, the speeds through the new set's plastic impact); record the
    /// event.
    #[allow(clippy::too_many_arguments)]
    fn switch(
        &self,
        phase: &mut Phase,
        t: f64,
        x: &mut [f64],
        (touched, lifted): (&[usize], &[usize]),
        bracket: f64,
        rec: &mut HybridRecord,
    ) -> Result<(), HybridError> {
        let (family, nq) = (self.family, self.nq);
        let from = phase.set;
        let mut held: Vec<usize> =
            family.members[from].contacts.iter().copied().filter(|c| !lifted.contains(c)).collect();
        held.extend_from_slice(touched);
        let names = |cs: &[usize]| cs.iter().map(|&c| family.contacts[c]).collect::<Vec<_>>();
        let to = family.set_with(&held).ok_or_else(|| HybridError::NoContactSet { t, contacts: names(&held) })?;
        let mut origins = vec![[0.0; 3]; family.contacts.len()];
        family.contact_origins(t, &x[..nq], &self.run.params, &mut origins).map_err(|e| self.eval_error(t, from, e))?;
        for &c in touched {
            phase.anchors[c] = origins[c];
        }
        phase.enter(family, self.run, to);
        let (q, u_before) = (x[..nq].to_vec(), x[nq..].to_vec());
        let energy =
            |u: &[f64]| family.kinetic_energy(t, &q, u, &self.run.params).map_err(|e| self.eval_error(t, 0, e));
        let kinetic_before = energy(&u_before)?;
        if !touched.is_empty() {
            let perm = &family.members[to].perm;
            let mut um = vec![0.0; u_before.len()];
            for (i, &j) in perm.iter().enumerate() {
                um[j] = u_before[i];
            }
            let mut out = vec![0.0; um.len()];
            family.impact(to, t, &q, &um, &phase.params, &mut out).map_err(|e| self.eval_error(t, to, e))?;
            for (i, &j) in perm.iter().enumerate() {
                x[nq + i] = out[j];
            }
        }
        let u_after = x[nq..].to_vec();
        let kinetic_after = energy(&u_after)?;
        rec.events.push(Event {
            t,
            bracket,
            touchdown: names(touched),
            liftoff: names(lifted),
            from: family.members[from].name,
            to: family.members[to].name,
            q,
            u_before,
            u_after,
            kinetic_before,
            kinetic_after,
        });
        if rec.events.len() > MAX_EVENTS {
            return Err(HybridError::TooManyEvents { t });
        }
        Ok(())
    }

    /// One sample: state, set, forces, heights, energies.
    fn record(&self, phase: &Phase, t: f64, x: &[f64], rec: &mut HybridRecord) -> Result<(), HybridError> {
        let (family, nq) = (self.family, self.nq);
        let mut forces = vec![0.0; 3 * family.contacts.len()];
        self.events(phase, t, x, &mut forces)?;
        let mut origins = vec![[0.0; 3]; family.contacts.len()];
        family.contact_origins(t, &x[..nq], &self.run.params, &mut origins).map_err(|e| self.eval_error(t, 0, e))?;
        let kinetic =
            family.kinetic_energy(t, &x[..nq], &x[nq..], &self.run.params).map_err(|e| self.eval_error(t, 0, e))?;
        if let Some(v) = self.potential(phase, t, x)? {
            rec.potential.push(v);
        }
        rec.t.push(t);
        rec.q.push(x[..nq].to_vec());
        rec.u.push(x[nq..].to_vec());
        rec.set.push(phase.set);
        rec.forces.push(forces);
        rec.heights.push(origins.iter().map(|o| o[2]).collect());
        rec.kinetic.push(kinetic);
        Ok(())
    }

    /// `V` from the first set whose module has `energy` (it depends on `q` only).
    fn potential(&self, phase: &Phase, t: f64, x: &[f64]) -> Result<Option<f64>, HybridError> {
        let family = self.family;
        let Some(k) = (0..family.members.len()).find(|&k| family.model(k).has_energy()) else { return Ok(None) };
        let (nq, m) = (self.nq, family.model(k));
        let mut um = vec![0.0; x.len() - nq];
        for (i, &j) in family.members[k].perm.iter().enumerate() {
            um[j] = x[nq + i];
        }
        let w = vec![0.0; m.inputs().len()];
        let mut e = [0.0; 2];
        let p = phase.params_for(family, self.run, k);
        m.energy(t, &x[..nq], &um, &p, &w, &mut e).map_err(|err| self.eval_error(t, k, err))?;
        Ok(Some(e[1]))
    }
}
