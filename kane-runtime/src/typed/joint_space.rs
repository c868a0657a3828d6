//! The joint-space quantities of a tree (a robot from URDF, a [`Tree`] of kane-sym): the mass
//! matrix `M(q)`, the bias `C(q, u) u + g(q)`, the gravity `g(q)`, the inverse dynamics
//! `τ = M u' + C u + g` and `M^{-1}`.
//!
//! [`Tree`]: https://docs.rs/kane-sym (`kane_sym::tree::Tree`)

use super::Precision;
#[cfg(feature = "nalgebra")]
use super::nalgebra::{array, matrix, rows, vector};
use crate::EvalError;
#[cfg(feature = "nalgebra")]
use nalgebra::{SMatrix, SVector};

/// The mass matrix `M(q)` (`NU × NU`, symmetric positive definite).
pub trait MassMatrix<const NQ: usize, const NU: usize, const NP: usize, const NW: usize>: Precision {
    /// `M` into `out`, row by row.
    fn mass_matrix_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        p: &[Self::Real; NP],
        out: &mut [[Self::Real; NU]; NU],
    ) -> Result<(), EvalError>;

    /// `M` as a matrix.
    #[cfg(feature = "nalgebra")]
    fn mass_matrix(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<SMatrix<Self::Real, NU, NU>, EvalError> {
        let mut out = rows();
        self.mass_matrix_into(t, array(q), array(p), &mut out)?;
        Ok(matrix(out))
    }
}

/// The inverse mass matrix `M(q)^{-1}` (`NU × NU`).
pub trait MassMatrixInverse<const NQ: usize, const NU: usize, const NP: usize, const NW: usize>: Precision {
    /// `M^{-1}` into `out`, row by row.
    fn mass_matrix_inverse_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        p: &[Self::Real; NP],
        out: &mut [[Self::Real; NU]; NU],
    ) -> Result<(), EvalError>;

    /// `M^{-1}` as a matrix.
    #[cfg(feature = "nalgebra")]
    fn mass_matrix_inverse(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<SMatrix<Self::Real, NU, NU>, EvalError> {
        let mut out = rows();
        self.mass_matrix_inverse_into(t, array(q), array(p), &mut out)?;
        Ok(matrix(out))
    }
}

/// The bias `C(q, u) u + g(q)`: the efforts that hold the robot at `u' = 0`.
pub trait Bias<const NQ: usize, const NU: usize, const NP: usize, const NW: usize>: Precision {
    /// The bias into `out`.
    fn bias_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        out: &mut [Self::Real; NU],
    ) -> Result<(), EvalError>;

    /// The bias as a vector.
    #[cfg(feature = "nalgebra")]
    fn bias(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<SVector<Self::Real, NU>, EvalError> {
        vector(|out| self.bias_into(t, array(q), array(u), array(p), out))
    }
}

/// The generalized gravity `g(q)`: the efforts that hold the robot still.
pub trait Gravity<const NQ: usize, const NU: usize, const NP: usize, const NW: usize>: Precision {
    /// `g` into `out`.
    fn gravity_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        p: &[Self::Real; NP],
        out: &mut [Self::Real; NU],
    ) -> Result<(), EvalError>;

    /// `g` as a vector.
    #[cfg(feature = "nalgebra")]
    fn gravity(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<SVector<Self::Real, NU>, EvalError> {
        vector(|out| self.gravity_into(t, array(q), array(p), out))
    }
}

/// The inverse dynamics: the inputs `w` (`NW`, the joints' efforts) that give the
/// accelerations `u_dot`.
pub trait InverseDynamics<const NQ: usize, const NU: usize, const NP: usize, const NW: usize>: Precision {
    /// The efforts into `out`.
    fn inverse_dynamics_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        u_dot: &[Self::Real; NU],
        p: &[Self::Real; NP],
        out: &mut [Self::Real; NW],
    ) -> Result<(), EvalError>;

    /// The efforts as a vector.
    #[cfg(feature = "nalgebra")]
    fn inverse_dynamics(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        u_dot: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<SVector<Self::Real, NW>, EvalError> {
        vector(|out| self.inverse_dynamics_into(t, array(q), array(u), array(u_dot), array(p), out))
    }
}
