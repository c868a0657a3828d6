//! The dynamics' derivatives, in the tangent space: column `k` of a derivative by `q` is the
//! derivative along `q' = C(q) u` with `u = e_k` (Pinocchio's convention), so every matrix
//! here is `NU` columns wide in `q`.

use super::Precision;
#[cfg(feature = "nalgebra")]
use super::nalgebra::{array, matrix, rows};
use crate::EvalError;
#[cfg(feature = "nalgebra")]
use nalgebra::{SMatrix, SVector};

/// The inverse dynamics' derivatives `∂τ/∂q`, `∂τ/∂u`, `∂τ/∂u'` (each `NU × NU`).
pub trait InverseDynamicsDerivatives<const NQ: usize, const NU: usize, const NP: usize, const NW: usize>:
    Precision
{
    /// The three matrices into `dtau_dq`, `dtau_du`, `dtau_da`, row by row.
    #[allow(clippy::too_many_arguments)]
    fn inverse_dynamics_derivatives_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        u_dot: &[Self::Real; NU],
        p: &[Self::Real; NP],
        dtau_dq: &mut [[Self::Real; NU]; NU],
        dtau_du: &mut [[Self::Real; NU]; NU],
        dtau_da: &mut [[Self::Real; NU]; NU],
    ) -> Result<(), EvalError>;

    /// `(∂τ/∂q, ∂τ/∂u, ∂τ/∂u')` as matrices.
    #[cfg(feature = "nalgebra")]
    #[allow(clippy::type_complexity)]
    fn inverse_dynamics_derivatives(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        u_dot: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<(SMatrix<Self::Real, NU, NU>, SMatrix<Self::Real, NU, NU>, SMatrix<Self::Real, NU, NU>), EvalError>
    {
        let (mut dq, mut du, mut da) = (rows(), rows(), rows());
        self.inverse_dynamics_derivatives_into(
            t,
            array(q),
            array(u),
            array(u_dot),
            array(p),
            &mut dq,
            &mut du,
            &mut da,
        )?;
        Ok((matrix(dq), matrix(du), matrix(da)))
    }
}

/// The forward dynamics' derivatives `∂u'/∂q`, `∂u'/∂u` (`NU × NU`) and `∂u'/∂w` (`NU × NW`):
/// the `A` and `B` of a linearization about any state, for iLQR, MPC and estimators.
pub trait UDotDerivatives<const NQ: usize, const NU: usize, const NP: usize, const NW: usize>: Precision {
    /// The three matrices into `du_dq`, `du_du`, `du_dw`, row by row.
    #[allow(clippy::too_many_arguments)]
    fn u_dot_derivatives_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        w: &[Self::Real; NW],
        du_dq: &mut [[Self::Real; NU]; NU],
        du_du: &mut [[Self::Real; NU]; NU],
        du_dw: &mut [[Self::Real; NW]; NU],
    ) -> Result<(), EvalError>;

    /// `(∂u'/∂q, ∂u'/∂u, ∂u'/∂w)` as matrices.
    #[cfg(feature = "nalgebra")]
    #[allow(clippy::type_complexity)]
    fn u_dot_derivatives(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
        w: &SVector<Self::Real, NW>,
    ) -> Result<(SMatrix<Self::Real, NU, NU>, SMatrix<Self::Real, NU, NU>, SMatrix<Self::Real, NU, NW>), EvalError>
    {
        let (mut dq, mut du, mut dw) = (rows(), rows(), rows());
        self.u_dot_derivatives_into(t, array(q), array(u), array(p), array(w), &mut dq, &mut du, &mut dw)?;
        Ok((matrix(dq), matrix(du), matrix(dw)))
    }
}

/// The linearization `x' = A x + B w` about a state, in the independent states `x = [q_I; u_I]`
/// (the module's `STATES`, `N_STATES` of them): the plant an LQR or an MPC is designed on, on
/// the constraint manifold for a model with constraints.
pub trait Linearization<const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const N_STATES: usize>:
    Precision
{
    /// `A` into `a_matrix` (row `i`: the rate of state `i`), `B` into `b_matrix` (column `j`:
    /// input `j`).
    #[allow(clippy::too_many_arguments)]
    fn linearize_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        w: &[Self::Real; NW],
        a_matrix: &mut [[Self::Real; N_STATES]; N_STATES],
        b_matrix: &mut [[Self::Real; NW]; N_STATES],
    ) -> Result<(), EvalError>;

    /// `(A, B)` as matrices.
    #[cfg(feature = "nalgebra")]
    #[allow(clippy::type_complexity)]
    fn linearize(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
        w: &SVector<Self::Real, NW>,
    ) -> Result<(SMatrix<Self::Real, N_STATES, N_STATES>, SMatrix<Self::Real, N_STATES, NW>), EvalError> {
        let (mut a, mut b) = (rows(), rows());
        self.linearize_into(t, array(q), array(u), array(p), array(w), &mut a, &mut b)?;
        Ok((matrix(a), matrix(b)))
    }
}
