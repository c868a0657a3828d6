//! The kinematic frames' poses, Jacobians and acceleration biases, frame by frame in the
//! module's `FRAMES` order, all in the world's axes.

use super::Precision;
#[cfg(feature = "nalgebra")]
use super::nalgebra::{array, matrix};
use crate::EvalError;
#[cfg(feature = "nalgebra")]
use nalgebra::{SMatrix, SVector};

/// Each frame's pose: `[x, y, z, R00, R01, R02, R10, .., R22]`, its origin and the rotation
/// from the frame's axes to the world's, row by row.
pub trait ForwardKinematics<const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NF: usize>:
    Precision
{
    /// The poses into `out`, one row of 12 per frame.
    fn forward_kinematics_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        p: &[Self::Real; NP],
        out: &mut [[Self::Real; 12]; NF],
    ) -> Result<(), EvalError>;

    /// Each frame's origin and rotation matrix.
    #[cfg(feature = "nalgebra")]
    #[allow(clippy::type_complexity)]
    fn forward_kinematics(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<[(SVector<Self::Real, 3>, SMatrix<Self::Real, 3, 3>); NF], EvalError> {
        let mut out = [[Self::Real::default(); 12]; NF];
        self.forward_kinematics_into(t, array(q), array(p), &mut out)?;
        Ok(out.map(|f| {
            let origin = SVector::from([f[0], f[1], f[2]]);
            (origin, matrix([[f[3], f[4], f[5]], [f[6], f[7], f[8]], [f[9], f[10], f[11]]]))
        }))
    }
}

/// Each frame's Jacobian `J` (`6 × NU`: the origin's velocity `v`, then the angular velocity
/// `ω`, as `[v; ω] = J u`) and its acceleration bias `J' u` (`[a; α]` at `u' = 0`).
pub trait FrameJacobian<const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NF: usize>:
    Precision
{
    /// The Jacobians into `out`, six rows per frame.
    fn frame_jacobian_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        p: &[Self::Real; NP],
        out: &mut [[[Self::Real; NU]; 6]; NF],
    ) -> Result<(), EvalError>;

    /// The acceleration biases into `out`, six entries per frame.
    fn frame_acceleration_bias_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        out: &mut [[Self::Real; 6]; NF],
    ) -> Result<(), EvalError>;

    /// The Jacobians as matrices.
    #[cfg(feature = "nalgebra")]
    fn frame_jacobian(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<[SMatrix<Self::Real, 6, NU>; NF], EvalError> {
        let mut out = [[[Self::Real::default(); NU]; 6]; NF];
        self.frame_jacobian_into(t, array(q), array(p), &mut out)?;
        Ok(out.map(matrix))
    }

    /// The acceleration biases as vectors.
    #[cfg(feature = "nalgebra")]
    fn frame_acceleration_bias(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
    ) -> Result<[SVector<Self::Real, 6>; NF], EvalError> {
        let mut out = [[Self::Real::default(); 6]; NF];
        self.frame_acceleration_bias_into(t, array(q), array(u), array(p), &mut out)?;
        Ok(out.map(SVector::from))
    }
}
