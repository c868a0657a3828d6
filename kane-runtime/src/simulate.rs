//! Simulating a [`Model`]: validated inputs, integration, and a record of the motion.

use crate::integrate::{Dopri5, Integrator, MAX_STEPS, Rhs, Rk4, StepError, advances_time};
use crate::model::{EvalError, Model};
use crate::stabilize::{Stabilization, project};
use std::fmt;

/// The most memory a [`Record`] may take: 1 GiB. [`Simulation::validate`] refuses a run whose
/// record ([`Simulation::record_bytes`]) would be larger before anything is allocated, so a
/// huge sample count is an error, not an allocation abort.
pub const MAX_RECORD_BYTES: u64 = 1 << 30;

/// The rows a [`Record`] keeps per sample besides the time: `q`, `u`, constraint forces, the
/// two residuals, energy.
const ROWS_PER_SAMPLE: u128 = 6;

/// The integration method.
#[derive(Clone, Debug)]
pub enum Method {
    /// Fixed-step RK4.
    Rk4 {
        /// Step.
        dt: f64,
    },
    /// Adaptive Dormand–Prince 5(4).
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

/// A run to perform.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// Parameters, in the model's order.
    pub params: Vec<f64>,
    /// Constant inputs, in the model's order (time-varying ones through the `inputs_at`
    /// argument of [`simulate`]).
    pub inputs: Vec<f64>,
    /// Initial coordinates.
    pub q0: Vec<f64>,
    /// Initial speeds (all of them; dependent ones should satisfy the constraints).
    pub u0: Vec<f64>,
    /// Start time.
    pub t0: f64,
    /// End time.
    pub t_end: f64,
    /// Number of equally spaced samples recorded, both ends included (at least 2).
    pub samples: usize,
    /// Method.
    pub method: Method,
    /// How constraint drift is controlled.
    pub stabilization: Stabilization,
}

/// The recorded motion.
#[derive(Clone, Debug, Default)]
pub struct Record {
    /// Sample times.
    pub t: Vec<f64>,
    /// Coordinates at each sample.
    pub q: Vec<Vec<f64>>,
    /// Speeds at each sample.
    pub u: Vec<Vec<f64>>,
    /// Generalized constraint forces at each sample (empty rows if not generated).
    pub constraint_forces: Vec<Vec<f64>>,
    /// Configuration-constraint residuals at each sample.
    pub residual_position: Vec<Vec<f64>>,
    /// Velocity-constraint residuals at each sample.
    pub residual_velocity: Vec<Vec<f64>>,
    /// `[T, V]` at each sample (empty rows if the model has no energy).
    pub energy: Vec<Vec<f64>>,
    /// Right-hand-side evaluations.
    pub rhs_calls: usize,
    /// Projections performed (with [`Stabilization::Projection`]).
    pub projections: usize,
}

/// Why a simulation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// An argument is wrong: names what and why.
    Invalid(String),
    /// The model failed at time `t`.
    Eval {
        /// Time.
        t: f64,
        /// The model's error.
        error: EvalError,
    },
    /// The adaptive step collapsed.
    StepTooSmall {
        /// Time.
        t: f64,
    },
    /// The RK4 step cannot advance time at `t`, the end of the run where `f64` is coarsest
    /// (see [`crate::integrate::advances_time`]): refused before integrating, where it would
    /// otherwise leave the state frozen.
    StepBelowResolution {
        /// Time.
        t: f64,
        /// The step.
        dt: f64,
    },
    /// More than [`MAX_STEPS`] steps: needed by an RK4 run (refused before integrating, `t` its
    /// start) or taken by a Dormand–Prince one (stopped at `t`).
    TooManySteps {
        /// Time.
        t: f64,
        /// Steps needed or taken.
        steps: f64,
    },
    /// The record of `samples` samples would take `bytes` bytes: more than [`MAX_RECORD_BYTES`]
    /// (refused before allocating), or more than the allocator could give.
    RecordTooLarge {
        /// Samples asked for.
        samples: usize,
        /// Bytes their record takes ([`Simulation::record_bytes`]).
        bytes: u128,
    },
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Invalid(s) => write!(f, "{s}"),
            SimError::Eval { t, error } => write!(f, "at t = {t}: {error}"),
            SimError::StepTooSmall { t } => write!(f, "step size underflow at t = {t} (stiff or singular motion)"),
            SimError::StepBelowResolution { t, dt } => write!(
                f,
                "the RK4 step {dt:e} cannot advance time at t = {t} (f64 resolves steps above {:.1e} there)",
                f64::EPSILON * t.abs().max(1.0)
            ),
            // A fixed step's count is estimated over the whole run, so it exceeds the bound;
            // an adaptive run stops when it reaches it.
            SimError::TooManySteps { t, steps } if *steps > MAX_STEPS as f64 => write!(
                f,
                "the run needs {steps:.3e} steps from t = {t}, more than the bound of {MAX_STEPS}; take a larger step"
            ),
            SimError::TooManySteps { t, steps } => {
                write!(f, "stopped at t = {t} after {steps} steps, the bound of {MAX_STEPS}; loosen the tolerances")
            }
            SimError::RecordTooLarge { samples, bytes } if *bytes > u128::from(MAX_RECORD_BYTES) => write!(
                f,
                "recording {samples} samples would take {bytes} bytes, more than the bound of {MAX_RECORD_BYTES} (1 GiB); record fewer samples"
            ),
            SimError::RecordTooLarge { samples, bytes } => {
                write!(f, "recording {samples} samples ({bytes} bytes): out of memory")
            }
        }
    }
}

impl std::error::Error for SimError {}

impl From<StepError<(f64, EvalError)>> for SimError {
    fn from(e: StepError<(f64, EvalError)>) -> Self {
        match e {
            StepError::Rhs((t, error)) => SimError::Eval { t, error },
            StepError::StepTooSmall { t } => SimError::StepTooSmall { t },
            StepError::StepBelowResolution { t, dt } => SimError::StepBelowResolution { t, dt },
            StepError::TooManySteps { t, steps } => SimError::TooManySteps { t, steps },
        }
    }
}

fn check_finite(values: &[f64], names: &[&str], what: &str) -> Result<(), SimError> {
    if values.len() != names.len() {
        return Err(SimError::Invalid(format!(
            "{what}: {} values for {} names ({})",
            values.len(),
            names.len(),
            names.join(", ")
        )));
    }
    for (v, n) in values.iter().zip(names) {
        if !v.is_finite() {
            return Err(SimError::Invalid(format!("{what} `{n}` is {v}, not a finite number")));
        }
    }
    Ok(())
}

impl Simulation {
    /// Check sizes and finiteness of everything, naming the first bad value; then that the
    /// record fits ([`MAX_RECORD_BYTES`]), that the samples are far enough apart for time to
    /// tell them apart, and that an RK4 step advances time in at most [`MAX_STEPS`] steps.
    pub fn validate(&self, model: &dyn Model) -> Result<(), SimError> {
        check_finite(&self.params, model.parameters(), "parameter")?;
        check_finite(&self.inputs, model.inputs(), "input")?;
        check_finite(&self.q0, model.coordinates(), "coordinate")?;
        check_finite(&self.u0, model.speeds(), "speed")?;
        if !(self.t0.is_finite() && self.t_end.is_finite() && self.t_end >= self.t0) {
            return Err(SimError::Invalid(format!(
                "times must be finite with t_end >= t0 (got {} .. {})",
                self.t0, self.t_end
            )));
        }
        self.check_samples(model)?;
        self.check_baumgarte(model)?;
        match self.method {
            Method::Rk4 { dt } if !(dt > 0.0 && dt.is_finite()) => {
                Err(SimError::Invalid(format!("RK4 step must be positive (got {dt})")))
            }
            Method::Rk4 { dt } => Ok(Rk4 { dt }.check::<(f64, EvalError)>(self.t0, self.t_end)?),
            Method::Dopri5 { rtol, atol } if !(rtol > 0.0 && atol > 0.0) => {
                Err(SimError::Invalid(format!("tolerances must be positive (got rtol {rtol}, atol {atol})")))
            }
            Method::Dopri5 { .. } => Ok(()),
        }
    }

    /// The bytes the record of this run takes for `model`: per sample its time, the headers of
    /// its six rows and their values (the allocator's own overhead is not counted). In `u128`,
    /// where no sample count can overflow it.
    pub fn record_bytes(&self, model: &dyn Model) -> u128 {
        let nu = model.nu();
        let values = model.nq()
            + nu
            + if model.has_constraint_forces() { nu } else { 0 }
            + model.n_position_constraints()
            + (nu - model.n_independent())
            + if model.has_energy() { 2 } else { 0 };
        let row = std::mem::size_of::<Vec<f64>>() as u128;
        self.samples as u128 * (8 + ROWS_PER_SAMPLE * row + 8 * values as u128)
    }

    /// At least two samples, a record within [`MAX_RECORD_BYTES`], and samples far enough
    /// apart that each interval advances time (else RK4 would silently skip it).
    fn check_samples(&self, model: &dyn Model) -> Result<(), SimError> {
        if self.samples < 2 {
            return Err(SimError::Invalid("at least 2 samples (start and end) are needed".into()));
        }
        let bytes = self.record_bytes(model);
        if bytes > u128::from(MAX_RECORD_BYTES) {
            return Err(SimError::RecordTooLarge { samples: self.samples, bytes });
        }
        let spacing = (self.t_end - self.t0) / (self.samples - 1) as f64;
        let far = self.t0.abs().max(self.t_end.abs());
        if self.t_end > self.t0 && !advances_time(far, spacing) {
            return Err(SimError::Invalid(format!(
                "{} samples over {} .. {} are {spacing:e} apart, closer than time resolves at t = {far}; record fewer samples",
                self.samples, self.t0, self.t_end
            )));
        }
        Ok(())
    }

    /// Baumgarte's gains are finite and non-negative, and the model has `u_dot_corrected`.
    fn check_baumgarte(&self, model: &dyn Model) -> Result<(), SimError> {
        let Stabilization::Baumgarte { alpha, beta } = self.stabilization else { return Ok(()) };
        if !(alpha >= 0.0 && beta >= 0.0 && alpha.is_finite() && beta.is_finite()) {
            return Err(SimError::Invalid(format!(
                "Baumgarte gains must be finite and non-negative (got alpha {alpha}, beta {beta})"
            )));
        }
        let mut du = vec![0.0; model.nu()];
        if let Err(EvalError::NotGenerated { .. }) =
            model.u_dot_baumgarte(self.t0, &self.q0, &self.u0, &self.params, &self.inputs, alpha, beta, &mut du)
        {
            return Err(SimError::Invalid(format!(
                "model `{}` was generated without `u_dot_corrected`, which Baumgarte stabilization integrates (generate it with Options::stabilization, or use projection)",
                model.name()
            )));
        }
        Ok(())
    }
}

/// `[q'; u']` of the model, with the step hook (normalization, projection, progress).
struct ModelRhs<'a, 'p> {
    model: &'a dyn Model,
    sim: &'a Simulation,
    inputs_at: &'a dyn Fn(f64, &mut [f64]),
    w: Vec<f64>,
    nq: usize,
    projections: usize,
    progress: Option<&'p mut dyn FnMut(f64)>,
}

impl Rhs for ModelRhs<'_, '_> {
    type Error = (f64, EvalError);
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Self::Error> {
        (self.inputs_at)(t, &mut self.w);
        let (q, u) = x.split_at(self.nq);
        let (dq, du) = dx.split_at_mut(self.nq);
        self.model.q_dot(t, q, u, &self.sim.params, &self.w, dq).map_err(|e| (t, e))?;
        match self.sim.stabilization {
            Stabilization::Baumgarte { alpha, beta } => {
                self.model.u_dot_baumgarte(t, q, u, &self.sim.params, &self.w, alpha, beta, du)
            }
            _ => self.model.u_dot(t, q, u, &self.sim.params, &self.w, du),
        }
        .map_err(|e| (t, e))
    }
    fn begin_step(&mut self, t: f64, x: &mut [f64]) -> bool {
        if let Some(progress) = self.progress.as_mut() {
            progress(t);
        }
        (self.inputs_at)(t, &mut self.w);
        let normalized = self.model.normalize(&mut x[..self.nq]);
        let changed = self.model.begin_step(t, &x[..self.nq], &self.sim.params, &self.w);
        let projected = match self.sim.stabilization {
            Stabilization::None | Stabilization::Baumgarte { .. } => false,
            Stabilization::Projection => {
                self.projections += 1;
                project(self.model, t, x, &self.sim.params, &self.w)
            }
        };
        changed || projected || normalized
    }
}

/// One sample of the motion at `(t, x)` with inputs `w`: the state, `F^c`, residuals, energy.
fn record_sample(
    model: &dyn Model,
    sim: &Simulation,
    t: f64,
    x: &[f64],
    w: &[f64],
    rec: &mut Record,
) -> Result<(), SimError> {
    let (nq, nu) = (model.nq(), model.nu());
    let eval = |error| SimError::Eval { t, error };
    let (q, u) = x.split_at(nq);
    model.begin_step(t, q, &sim.params, w);
    let mut du = vec![0.0; nu];
    model.u_dot(t, q, u, &sim.params, w, &mut du).map_err(eval)?;
    let mut fc = vec![0.0; if model.has_constraint_forces() { nu } else { 0 }];
    if model.has_constraint_forces() {
        model.constraint_forces(t, q, u, &du, &sim.params, w, &mut fc).map_err(eval)?;
    }
    let mut rp = vec![0.0; model.n_position_constraints()];
    model.residual_position(t, q, &sim.params, w, &mut rp).map_err(eval)?;
    let mut rv = vec![0.0; nu - model.n_independent()];
    model.residual_velocity(t, q, u, &sim.params, w, &mut rv).map_err(eval)?;
    let mut e = vec![0.0; if model.has_energy() { 2 } else { 0 }];
    if model.has_energy() {
        model.energy(t, q, u, &sim.params, w, &mut e).map_err(eval)?;
    }
    rec.t.push(t);
    rec.q.push(q.to_vec());
    rec.u.push(u.to_vec());
    rec.constraint_forces.push(fc);
    rec.residual_position.push(rp);
    rec.residual_velocity.push(rv);
    rec.energy.push(e);
    Ok(())
}

/// An empty record with room for `sim.samples` samples, or [`SimError::RecordTooLarge`] when
/// the allocator refuses (within [`MAX_RECORD_BYTES`], memory can still run out).
fn reserve(model: &dyn Model, sim: &Simulation) -> Result<Record, SimError> {
    let mut rec = Record::default();
    let n = sim.samples;
    let rows = [
        &mut rec.q,
        &mut rec.u,
        &mut rec.constraint_forces,
        &mut rec.residual_position,
        &mut rec.residual_velocity,
        &mut rec.energy,
    ];
    let ok = rec.t.try_reserve_exact(n).is_ok() && rows.into_iter().all(|r| r.try_reserve_exact(n).is_ok());
    if !ok {
        return Err(SimError::RecordTooLarge { samples: n, bytes: sim.record_bytes(model) });
    }
    Ok(rec)
}

/// The integrator a [`Method`] names.
enum Stepper {
    Rk4(Rk4),
    Dopri5(Dopri5),
}

impl Stepper {
    fn advance(
        &mut self,
        f: &mut ModelRhs<'_, '_>,
        ta: f64,
        tb: f64,
        x: &mut [f64],
        calls: &mut usize,
    ) -> Result<(), SimError> {
        Ok(match self {
            Stepper::Rk4(m) => m.advance(f, ta, tb, x, calls),
            Stepper::Dopri5(m) => m.advance(f, ta, tb, x, calls),
        }?)
    }
}

/// Integrate `sim` for `model`, recording `sim.samples` equally spaced samples.
///
/// `inputs_at(t, w)` may overwrite the inputs at each time (prescribed functions); pass
/// `|_, _| {}` for constant inputs.
pub fn simulate(model: &dyn Model, sim: &Simulation, inputs_at: &dyn Fn(f64, &mut [f64])) -> Result<Record, SimError> {
    simulate_with(model, sim, inputs_at, None)
}

/// [`simulate`], telling `progress` (when given) the time reached at the start of every step
/// (attempt) and at every sample, so a command can show how far a long run is. It is called
/// once per step: keep it cheap, and throttle any printing (the runtime itself never prints).
pub fn simulate_with(
    model: &dyn Model,
    sim: &Simulation,
    inputs_at: &dyn Fn(f64, &mut [f64]),
    progress: Option<&mut dyn FnMut(f64)>,
) -> Result<Record, SimError> {
    sim.validate(model)?;
    let mut rec = reserve(model, sim)?;
    let mut x: Vec<f64> = sim.q0.iter().chain(&sim.u0).copied().collect();
    let mut w = sim.inputs.clone();
    inputs_at(sim.t0, &mut w);
    record_sample(model, sim, sim.t0, &x, &w, &mut rec)?;
    let mut stepper = match sim.method {
        Method::Rk4 { dt } => Stepper::Rk4(Rk4 { dt }),
        Method::Dopri5 { rtol, atol } => Stepper::Dopri5(Dopri5::new(rtol, atol)),
    };
    let mut rhs = ModelRhs { model, sim, inputs_at, w: sim.inputs.clone(), nq: model.nq(), projections: 0, progress };
    let mut calls = 0;
    let sample_time = |k: usize| sim.t0 + (sim.t_end - sim.t0) * k as f64 / (sim.samples - 1) as f64;
    for k in 1..sim.samples {
        let (ta, tb) = (sample_time(k - 1), sample_time(k));
        stepper.advance(&mut rhs, ta, tb, &mut x, &mut calls)?;
        let mut w = sim.inputs.clone();
        inputs_at(tb, &mut w);
        // With projection every recorded state lies on the constraints, not only those the
        // steps start from (the next step would project this one anyway).
        if sim.stabilization == Stabilization::Projection {
            model.normalize(&mut x[..model.nq()]);
            rhs.projections += 1;
            project(model, tb, &mut x, &sim.params, &w);
        }
        record_sample(model, sim, tb, &x, &w, &mut rec)?;
        if let Some(p) = rhs.progress.as_mut() {
            p(tb);
        }
    }
    rec.rhs_calls = calls;
    rec.projections = rhs.projections;
    Ok(rec)
}
