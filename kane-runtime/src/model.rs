//! The interface every generated model implements.

use core::fmt;

/// Errors a generated function or the runtime reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvalError {
    /// An output came out NaN or infinite: a singular configuration (toggle position, a
    /// division by a coordinate that is zero) or a non-finite input.
    NonFinite {
        /// The function (`u_dot`, `constraint_forces`, ...).
        output: &'static str,
        /// The index within that output.
        index: usize,
    },
    /// The numeric solve of `T u' = rhs` met a (numerically) zero pivot: `T` is singular here.
    Singular {
        /// The elimination step.
        pivot: usize,
    },
    /// A slice argument has the wrong length.
    Dimension {
        /// Which argument.
        argument: &'static str,
        /// The model's size for it.
        expected: usize,
        /// What was passed.
        found: usize,
    },
    /// The model was generated without this output.
    NotGenerated {
        /// Which output.
        output: &'static str,
    },
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::NonFinite { output, index } => {
                write!(f, "{output}[{index}] is not finite (singular configuration or non-finite input)")
            }
            EvalError::Singular { pivot } => {
                write!(f, "T is singular at this state (zero pivot at step {pivot}): a toggle position?")
            }
            EvalError::Dimension { argument, expected, found } => {
                write!(f, "`{argument}` has length {found}, the model needs {expected}")
            }
            EvalError::NotGenerated { output } => write!(f, "the model was generated without `{output}`"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for EvalError {}

/// The outputs a model generates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// `q'`.
    QDot,
    /// `u'`.
    UDot,
    /// Generalized constraint forces.
    ConstraintForces,
    /// Configuration-constraint residuals.
    ResidualPosition,
    /// Velocity-constraint residuals.
    ResidualVelocity,
    /// The constraint matrix `A`.
    ConstraintMatrix,
    /// The configuration constraints' Jacobian.
    PositionJacobian,
    /// Kinetic and potential energy.
    Energy,
}

/// Which parameters and inputs (indices) an output reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Uses {
    /// Parameter indices.
    pub parameters: &'static [usize],
    /// Input indices.
    pub inputs: &'static [usize],
}

/// A compiled model: sizes, names, and the generated functions on slices.
///
/// Slices are checked against the model's sizes ([`EvalError::Dimension`]); use the generated
/// module's array functions directly where the sizes are known at compile time.
pub trait Model {
    /// Model name.
    fn name(&self) -> &'static str;
    /// Coordinate names, `q` order.
    fn coordinates(&self) -> &'static [&'static str];
    /// Speed names, `u` order (independent first).
    fn speeds(&self) -> &'static [&'static str];
    /// Number of independent speeds.
    fn n_independent(&self) -> usize;
    /// Parameter names.
    fn parameters(&self) -> &'static [&'static str];
    /// Input names.
    fn inputs(&self) -> &'static [&'static str];
    /// Number of configuration constraints.
    fn n_position_constraints(&self) -> usize;
    /// Whether constraint forces were generated.
    fn has_constraint_forces(&self) -> bool;
    /// Which parameters and inputs an output reads.
    fn uses(&self, output: Output) -> Uses;
    /// `q' = C u + D`.
    fn q_dot(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError>;
    /// `u'` (all speeds).
    fn u_dot(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError>;
    /// `F^c = -F + Q u' + L`, given `u'`.
    #[allow(clippy::too_many_arguments)]
    fn constraint_forces(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
        u_dot: &[f64],
        p: &[f64],
        w: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError>;
    /// `A` of `u_D = A u_I + B`, row-major `(n - p) × p`.
    fn constraint_matrix(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError>;
    /// Configuration-constraint residuals.
    fn residual_position(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError>;
    /// Velocity-constraint residuals `u_D - A u_I - B`.
    fn residual_velocity(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
        p: &[f64],
        w: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError>;

    /// `df/dq` of the configuration constraints, row-major `n_position_constraints × nq`
    /// (exact: the differentiated generated expressions). Projection onto the constraint
    /// manifold uses it.
    fn position_jacobian(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError>;

    /// `u'` with the acceleration-level constraints shifted, `u_D' - A u_I' - A' u_I - B' =
    /// shift` (one entry per dependent speed; `shift = 0` gives [`Model::u_dot`]): what
    /// Baumgarte stabilization integrates. Generated on request (`Options::stabilization`).
    #[allow(clippy::too_many_arguments)]
    fn u_dot_corrected(
        &self,
        _t: f64,
        _q: &[f64],
        _u: &[f64],
        _p: &[f64],
        _w: &[f64],
        _shift: &[f64],
        _out: &mut [f64],
    ) -> Result<(), EvalError> {
        Err(EvalError::NotGenerated { output: "u_dot_corrected" })
    }

    /// `u'` under Baumgarte stabilization with gains `alpha`, `beta`
    /// ([`crate::baumgarte_u_dot`]). Models made of pieces evaluate it in the piece of the step.
    #[cfg(feature = "std")]
    #[allow(clippy::too_many_arguments)]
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
        crate::baumgarte_u_dot(self, t, q, u, p, w, alpha, beta, out)
    }

    /// Whether [`Model::energy`] was generated (the model's loads other than gravity vanish
    /// with the inputs).
    fn has_energy(&self) -> bool {
        false
    }

    /// Floating-point operations of one [`Model::u_dot`] call as emitted (the generated
    /// `U_DOT_OPS`), where known: benchmarks compare run time against it.
    fn u_dot_ops(&self) -> Option<usize> {
        None
    }

    /// Kinetic and potential energy `[T, V]`.
    fn energy(
        &self,
        _t: f64,
        _q: &[f64],
        _u: &[f64],
        _p: &[f64],
        _w: &[f64],
        _out: &mut [f64],
    ) -> Result<(), EvalError> {
        Err(EvalError::NotGenerated { output: "energy" })
    }

    /// The states `x = [q_I; u_I]` of [`Model::linearize`]; empty when the model was generated
    /// without a linearization.
    fn states(&self) -> &'static [&'static str] {
        &[]
    }

    /// The linearization `x' = A x + B w` about `(t, q, u, w)` in the states of
    /// [`Model::states`], dependent coordinates and speeds eliminated; `a` row-major
    /// `n_states × n_states`, `b` row-major `n_states × n_inputs`. `q` and `u` must satisfy
    /// the constraints.
    #[allow(clippy::too_many_arguments)]
    fn linearize(
        &self,
        _t: f64,
        _q: &[f64],
        _u: &[f64],
        _p: &[f64],
        _w: &[f64],
        _a: &mut [f64],
        _b: &mut [f64],
    ) -> Result<(), EvalError> {
        Err(EvalError::NotGenerated { output: "linearize" })
    }

    /// Called by simulations before each step: divide the model's unit-norm groups of
    /// coordinates (a free base's quaternion) by their norms, removing the integrator's drift.
    /// Returns whether `q` moved. Models without such groups do nothing.
    fn normalize(&self, _q: &mut [f64]) -> bool {
        false
    }

    /// Called by integrators before each step from `(t, q)`: a model made of pieces
    /// ([`Partitioned`](crate::Partitioned)) fixes its piece for the step. Returns whether the
    /// piece changed. Generated models have one piece and do nothing.
    fn begin_step(&self, _t: f64, _q: &[f64], _p: &[f64], _w: &[f64]) -> bool {
        false
    }

    /// Number of coordinates.
    fn nq(&self) -> usize {
        self.coordinates().len()
    }
    /// Number of speeds.
    fn nu(&self) -> usize {
        self.speeds().len()
    }
}
