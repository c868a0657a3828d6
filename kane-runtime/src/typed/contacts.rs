//! What a constrained model's module adds: the generalized constraint forces of Eq. 96
//! (`F^c = -F + Q u' + L`), and for a robot held by a contact set the contact forces and
//! moments, the friction cones' ratios and the impact that closes the set.

use super::Precision;
#[cfg(feature = "nalgebra")]
use super::nalgebra::{array, vector};
use crate::EvalError;
#[cfg(feature = "nalgebra")]
use nalgebra::SVector;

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
