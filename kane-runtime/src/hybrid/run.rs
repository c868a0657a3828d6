//! The hybrid run: its inputs checked, the active set integrated step by step (events
//! located and applied in `switch.rs`), samples recorded.

use super::HybridError;
use super::events::Event;
use super::family::Family;
use super::phase::{Context, Phase, Stepper};
use crate::integrate::{Dopri5, MAX_STEPS, Rk4, advances_time};
use crate::simulate::{MAX_RECORD_BYTES, Method};
use std::string::{String, ToString};
use std::vec;
use std::vec::Vec;

/// The most events a run may have by default ([`HybridRun::max_events`]; touchdowns and
/// lift-offs together): a motion that switches more often chatters between sets, and is
/// stopped with [`HybridError::TooManyEvents`].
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
    /// The most events the run may have ([`MAX_EVENTS`] from [`HybridRun::new`]).
    pub max_events: usize,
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
            max_events: MAX_EVENTS,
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
    cx.project(&phase, t, &mut x);
    cx.release_pulling_feet(&mut phase, t, &mut x, &mut rec)?;
    cx.record(&phase, t, &x, &mut rec)?;
    let sample_time = |k: usize| run.t0 + (run.t_end - run.t0) * k as f64 / (run.samples - 1) as f64;
    let mut at_start = None;
    for k in 1..run.samples {
        let ts = sample_time(k);
        while t < ts {
            // Land on the sample rather than leave a sliver of a step before it.
            let tb = if t + run.event_gap >= ts - 1e-9 * run.event_gap { ts } else { t + run.event_gap };
            t = cx.step(&mut stepper, &mut phase, (t, tb), &mut x, &mut at_start, &mut rec)?;
        }
        cx.project(&phase, ts, &mut x);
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
