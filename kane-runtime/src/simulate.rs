//! Simulating a [`Model`]: validated inputs, integration, and a record of the motion.

use crate::integrate::{Dopri5, Integrator, Rk4, StepError};
use crate::model::{EvalError, Model};
use crate::stabilize::{Stabilization, project};
use std::fmt;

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
    /// Constant inputs, in the model's order (see [`Simulation::inputs_at`] for time-varying).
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
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Invalid(s) => write!(f, "{s}"),
            SimError::Eval { t, error } => write!(f, "at t = {t}: {error}"),
            SimError::StepTooSmall { t } => write!(f, "step size underflow at t = {t} (stiff or singular motion)"),
        }
    }
}

impl std::error::Error for SimError {}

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
    /// Check sizes and finiteness of everything, naming the first bad value.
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
        if self.samples < 2 {
            return Err(SimError::Invalid("at least 2 samples (start and end) are needed".into()));
        }
        if let Stabilization::Baumgarte { alpha, beta } = self.stabilization {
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
        }
        match self.method {
            Method::Rk4 { dt } if !(dt > 0.0 && dt.is_finite()) => {
                Err(SimError::Invalid(format!("RK4 step must be positive (got {dt})")))
            }
            Method::Dopri5 { rtol, atol } if !(rtol > 0.0 && atol > 0.0) => {
                Err(SimError::Invalid(format!("tolerances must be positive (got rtol {rtol}, atol {atol})")))
            }
            _ => Ok(()),
        }
    }
}

/// Integrate `sim` for `model`, recording `sim.samples` equally spaced samples.
///
/// `inputs_at(t, w)` may overwrite the inputs at each time (prescribed functions); pass
/// `|_, _| {}` for constant inputs.
pub fn simulate(model: &dyn Model, sim: &Simulation, inputs_at: &dyn Fn(f64, &mut [f64])) -> Result<Record, SimError> {
    sim.validate(model)?;
    let (nq, nu) = (model.nq(), model.nu());
    let mut x: Vec<f64> = sim.q0.iter().chain(&sim.u0).copied().collect();
    let mut w = sim.inputs.clone();
    let mut rec = Record::default();
    /// `[q'; u']` of the model, with the step hook passed through.
    struct ModelRhs<'a> {
        model: &'a dyn Model,
        sim: &'a Simulation,
        inputs_at: &'a dyn Fn(f64, &mut [f64]),
        w: Vec<f64>,
        nq: usize,
        projections: usize,
    }
    impl crate::integrate::Rhs for ModelRhs<'_> {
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
    let mut rhs = ModelRhs { model, sim, inputs_at, w: sim.inputs.clone(), nq, projections: 0 };
    let record = |t: f64, x: &[f64], w: &[f64], rec: &mut Record| -> Result<(), SimError> {
        let (q, u) = x.split_at(nq);
        model.begin_step(t, q, &sim.params, w);
        let mut du = vec![0.0; nu];
        model.u_dot(t, q, u, &sim.params, w, &mut du).map_err(|error| SimError::Eval { t, error })?;
        let mut fc = vec![0.0; if model.has_constraint_forces() { nu } else { 0 }];
        if model.has_constraint_forces() {
            model
                .constraint_forces(t, q, u, &du, &sim.params, w, &mut fc)
                .map_err(|error| SimError::Eval { t, error })?;
        }
        let mut rp = vec![0.0; model.n_position_constraints()];
        model.residual_position(t, q, &sim.params, w, &mut rp).map_err(|error| SimError::Eval { t, error })?;
        let mut rv = vec![0.0; nu - model.n_independent()];
        model.residual_velocity(t, q, u, &sim.params, w, &mut rv).map_err(|error| SimError::Eval { t, error })?;
        rec.t.push(t);
        rec.q.push(q.to_vec());
        rec.u.push(u.to_vec());
        rec.constraint_forces.push(fc);
        rec.residual_position.push(rp);
        rec.residual_velocity.push(rv);
        let mut e = vec![0.0; if model.has_energy() { 2 } else { 0 }];
        if model.has_energy() {
            model.energy(t, q, u, &sim.params, w, &mut e).map_err(|error| SimError::Eval { t, error })?;
        }
        rec.energy.push(e);
        Ok(())
    };
    enum Stepper {
        Rk4(Rk4),
        Dopri5(Dopri5),
    }
    let mut stepper = match sim.method {
        Method::Rk4 { dt } => Stepper::Rk4(Rk4 { dt }),
        Method::Dopri5 { rtol, atol } => Stepper::Dopri5(Dopri5::new(rtol, atol)),
    };
    inputs_at(sim.t0, &mut w);
    record(sim.t0, &x, &w, &mut rec)?;
    let mut calls = 0;
    for k in 1..sim.samples {
        let ta = sim.t0 + (sim.t_end - sim.t0) * (k - 1) as f64 / (sim.samples - 1) as f64;
        let tb = sim.t0 + (sim.t_end - sim.t0) * k as f64 / (sim.samples - 1) as f64;
        let step = match &mut stepper {
            Stepper::Rk4(m) => m.advance(&mut rhs, ta, tb, &mut x, &mut calls),
            Stepper::Dopri5(m) => m.advance(&mut rhs, ta, tb, &mut x, &mut calls),
        };
        step.map_err(|e| match e {
            StepError::Rhs((t, error)) => SimError::Eval { t, error },
            StepError::StepTooSmall { t } => SimError::StepTooSmall { t },
        })?;
        let mut w = sim.inputs.clone();
        inputs_at(tb, &mut w);
        record(tb, &x, &w, &mut rec)?;
    }
    rec.rhs_calls = calls;
    rec.projections = rhs.projections;
    Ok(rec)
}
