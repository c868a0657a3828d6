//! What a constrained model's module adds: the generalized constraint forces of Eq. 96
//! (`F^c = -F + Q u' + L`), and for a robot held by a contact set the contact forces and
//! moments, the friction cones' ratios, the impact that closes the set and the derivatives
//! along the set's constraints.

use super::Precision;
#[cfg(feature = "nalgebra")]
use super::nalgebra::{array, matrix, rows, vector};
use crate::EvalError;
#[cfg(feature = "nalgebra")]
use nalgebra::{SMatrix, SVector};

/// The generalized constraint forces `F^c` (`NU`) at a state and its accelerations (Eq. 96).
pub trait ConstraintForces<const NQ: usize, const NU: usize, const NP: usize, const NW: usize>: Precision {
    /// `F^c` into `out`.
    #[allow(clippy::too_many_arguments)]
    fn constraint_forces_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        u_dot: &[Self::Real; NU],
        p: &[Self::Real; NP],
        w: &[Self::Real; NW],
        out: &mut [Self::Real; NU],
    ) -> Result<(), EvalError>;

    /// `F^c` as a vector.
    #[cfg(feature = "nalgebra")]
    #[allow(clippy::too_many_arguments)]
    fn constraint_forces(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        u_dot: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
        w: &SVector<Self::Real, NW>,
    ) -> Result<SVector<Self::Real, NU>, EvalError> {
        vector(|out| self.constraint_forces_into(t, array(q), array(u), array(u_dot), array(p), array(w), out))
    }
}

/// A contact set's forces (and moments, for a held frame) in the module's
/// `CONTACT_FORCES` order (`NC` of them), in closed form of the state: what the ground
/// pushes with while the set holds.
pub trait ContactForces<const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NC: usize>:
    Precision
{
    /// The contact forces into `out`.
    fn contact_forces_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        w: &[Self::Real; NW],
        out: &mut [Self::Real; NC],
    ) -> Result<(), EvalError>;

    /// The contact forces as a vector.
    #[cfg(feature = "nalgebra")]
    fn contact_forces(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
        w: &SVector<Self::Real, NW>,
    ) -> Result<SVector<Self::Real, NC>, EvalError> {
        vector(|out| self.contact_forces_into(t, array(q), array(u), array(p), array(w), out))
    }
}

/// Each point contact's friction-cone ratio `|f_t| / f_n` (`NPC` point contacts): where the
/// set stops holding without slipping at a friction coefficient.
pub trait FrictionConeRatios<const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NPC: usize>:
    Precision
{
    /// The ratios into `out`.
    fn friction_cone_ratios_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        w: &[Self::Real; NW],
        out: &mut [Self::Real; NPC],
    ) -> Result<(), EvalError>;

    /// The ratios as a vector.
    #[cfg(feature = "nalgebra")]
    fn friction_cone_ratios(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
        w: &SVector<Self::Real, NW>,
    ) -> Result<SVector<Self::Real, NPC>, EvalError> {
        vector(|out| self.friction_cone_ratios_into(t, array(q), array(u), array(p), array(w), out))
    }
}

/// The impact that closes the contact set: the speeds just after it (`NU`) and the contact
/// impulses (`NC`) that take the speeds there.
pub trait Impact<const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NC: usize>:
    Precision
{
    /// The speeds after the impact into `out`.
    fn impact_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        out: &mut [Self::Real; NU],
    ) -> Result<(), EvalError>;

    /// The contact impulses into `out`.
    fn contact_impulses_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        out: &mut [Self::Real; NC],
    ) -> Result<(), EvalError>;

    /// The speeds after the impact as a vector.
    #[cfg(feature = "nalgebra")]
    fn impact(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<SVector<Self::Real, NU>, EvalError> {
        vector(|out| self.impact_into(t, array(q), array(u), array(p), out))
    }

    /// The contact impulses as a vector.
    #[cfg(feature = "nalgebra")]
    fn contact_impulses(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<SVector<Self::Real, NC>, EvalError> {
        vector(|out| self.contact_impulses_into(t, array(q), array(u), array(p), out))
    }
}

/// A contact set's derivatives along its constraints, as [`ManifoldDerivatives`] hands them
/// out at the nalgebra boundary: `u'` (`NU` rows) and the contact forces (`NC` rows) by the
/// set's `NI` position directions, its `NI` independent speeds and the `NW` inputs.
#[cfg(feature = "nalgebra")]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ManifoldJacobians<R: nalgebra::Scalar, const NU: usize, const NW: usize, const NI: usize, const NC: usize> {
    /// `∂u'/∂q` along the position directions.
    pub du_dq: SMatrix<R, NU, NI>,
    /// `∂u'/∂u_I`, the dependent speeds following.
    pub du_du: SMatrix<R, NU, NI>,
    /// `∂u'/∂w`.
    pub du_dw: SMatrix<R, NU, NW>,
    /// The contact forces' derivatives along the position directions.
    pub dforce_dq: SMatrix<R, NC, NI>,
    /// The contact forces' derivatives by `u_I`.
    pub dforce_du: SMatrix<R, NC, NI>,
    /// The contact forces' derivatives by `w`.
    pub dforce_dw: SMatrix<R, NC, NW>,
}

/// A contact set's `manifold_derivatives`: the derivatives of `u'` and of the contact forces
/// along the set's constraints, in its `NI` (`N_INDEPENDENT`) independent directions (the
/// generated function's doc says which), `NC` (`N_CONTACT_FORCES`) force components: what a
/// controller linearizes about a stance.
pub trait ManifoldDerivatives<
    const NQ: usize,
    const NU: usize,
    const NP: usize,
    const NW: usize,
    const NI: usize,
    const NC: usize,
>: Precision
{
    /// The six matrices into `du_dq`, `du_du`, `du_dw`, `dforce_dq`, `dforce_du`,
    /// `dforce_dw`, row by row.
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn manifold_derivatives_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        w: &[Self::Real; NW],
        du_dq: &mut [[Self::Real; NI]; NU],
        du_du: &mut [[Self::Real; NI]; NU],
        du_dw: &mut [[Self::Real; NW]; NU],
        dforce_dq: &mut [[Self::Real; NI]; NC],
        dforce_du: &mut [[Self::Real; NI]; NC],
        dforce_dw: &mut [[Self::Real; NW]; NC],
    ) -> Result<(), EvalError>;

    /// The six matrices, named.
    #[cfg(feature = "nalgebra")]
    fn manifold_derivatives(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
        w: &SVector<Self::Real, NW>,
    ) -> Result<ManifoldJacobians<Self::Real, NU, NW, NI, NC>, EvalError> {
        let (mut uq, mut uu, mut uw) = (rows(), rows(), rows());
        let (mut fq, mut fu, mut fw) = (rows(), rows(), rows());
        let (q, u, p, w) = (array(q), array(u), array(p), array(w));
        self.manifold_derivatives_into(t, q, u, p, w, &mut uq, &mut uu, &mut uw, &mut fq, &mut fu, &mut fw)?;
        Ok(ManifoldJacobians {
            du_dq: matrix(uq),
            du_du: matrix(uu),
            du_dw: matrix(uw),
            dforce_dq: matrix(fq),
            dforce_du: matrix(fu),
            dforce_dw: matrix(fw),
        })
    }
}
