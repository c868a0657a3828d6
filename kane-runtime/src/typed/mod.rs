//! The generated functions at the model's own sizes, as traits: generic controller code is
//! written once over any generated model (`fn computed_torque<M: InverseDynamics<..>>`), and
//! with the `nalgebra` feature every trait also takes and returns nalgebra's `SVector` and
//! `SMatrix`.
//!
//! [`Model`](crate::Model) is the runtime's dynamic view (slices, sizes checked at run time,
//! `f64`); these traits are the static one (arrays sized by const generics, checked at compile
//! time, `f64` or `f32`). A module generated with a runtime path
//! (`kane_codegen::Config::model_impl`) implements, on its `Model` struct, [`Precision`] and
//! one trait per function it has: [`Dynamics`] when it has `q_dot` and `u_dot`,
//! [`MassMatrix`] when it has `mass_matrix`, and so on. A function not generated is a trait
//! not implemented: a controller that needs it does not compile against that module.
//!
//! Every trait takes the module's sizes as its const parameters in one order,
//! `<NQ, NU, NP, NW>` (coordinates, speeds, parameters, inputs; the frame traits add `NF`, a
//! contact set's `N_CONTACT_FORCES` or `N_POINT_CONTACTS`, [`Linearization`] `N_STATES`,
//! [`ManifoldDerivatives`] `N_INDEPENDENT` and `N_CONTACT_FORCES`), so
//! bounds read alike: `M: Dynamics<7, 7, 0, 7> + MassMatrix<7, 7, 0, 7>`.
//!
//! Each method comes in two forms:
//! - `*_into(.., out: &mut [..])` writes into caller arrays (no allocation, `no_std`);
//!   matrices are arrays of rows, `out[i][j]` the entry of row `i`, column `j`.
//! - with the `nalgebra` feature, the same name without `_into` returns nalgebra values
//!   (`SVector<R, NU>`, `SMatrix<R, NU, NU>`), built on the stack: vectors are read in place,
//!   a matrix is written as its transpose's column storage and transposed once.
//!
//! Both forms check every entry finite before any output is written
//! ([`EvalError::NonFinite`](crate::EvalError)); on an error the `_into` outputs keep what
//! they held.
//!
//! The names `q_dot`, `u_dot`, `constraint_forces` and `linearize` are [`Model`](crate::Model)'s too: code
//! that imports both `Model` and a typed trait calls `Dynamics::u_dot(&m, ..)` by its trait.
//!
//! ```
//! use kane_runtime::typed::{Dynamics, MassMatrix, Precision};
//! use kane_runtime::EvalError;
//!
//! /// `u'` of any model whose mass matrix is generated too, with its kinetic energy
//! /// `u^T M u / 2`: one generic function for every such module.
//! fn accelerations_and_energy<M, const NQ: usize, const NU: usize, const NP: usize, const NW: usize>(
//!     model: &M,
//!     q: &[f64; NQ],
//!     u: &[f64; NU],
//!     p: &[f64; NP],
//!     w: &[f64; NW],
//! ) -> Result<([f64; NU], f64), EvalError>
//! where
//!     M: Dynamics<NQ, NU, NP, NW> + MassMatrix<NQ, NU, NP, NW> + Precision<Real = f64>,
//! {
//!     let (mut a, mut m) = ([0.0; NU], [[0.0; NU]; NU]);
//!     model.u_dot_into(0.0, q, u, p, w, &mut a)?;
//!     model.mass_matrix_into(0.0, q, p, &mut m)?;
//!     let energy = (0..NU).map(|i| (0..NU).map(|j| u[i] * m[i][j] * u[j]).sum::<f64>()).sum::<f64>() / 2.0;
//!     Ok((a, energy))
//! }
//! # struct Point;
//! # impl Precision for Point { type Real = f64; }
//! # impl Dynamics<1, 1, 1, 1> for Point {
//! #     fn q_dot_into(&self, _: f64, _: &[f64; 1], u: &[f64; 1], _: &[f64; 1], _: &[f64; 1], out: &mut [f64; 1]) -> Result<(), EvalError> { *out = *u; Ok(()) }
//! #     fn u_dot_into(&self, _: f64, _: &[f64; 1], _: &[f64; 1], p: &[f64; 1], w: &[f64; 1], out: &mut [f64; 1]) -> Result<(), EvalError> { out[0] = w[0] / p[0]; Ok(()) }
//! # }
//! # impl MassMatrix<1, 1, 1, 1> for Point {
//! #     fn mass_matrix_into(&self, _: f64, _: &[f64; 1], p: &[f64; 1], out: &mut [[f64; 1]; 1]) -> Result<(), EvalError> { out[0][0] = p[0]; Ok(()) }
//! # }
//! // A point of mass 2 pushed by 1 N at 3 m/s.
//! let (a, energy) = accelerations_and_energy(&Point, &[0.0], &[3.0], &[2.0], &[1.0]).unwrap();
//! assert_eq!((a, energy), ([0.5], 9.0));
//! ```
#![cfg_attr(
    feature = "nalgebra",
    doc = r#"
With the `nalgebra` feature, the same bounds take and return nalgebra's types:

```
use kane_runtime::typed::{Dynamics, MassMatrix, Precision};
use kane_runtime::EvalError;
use nalgebra::SVector;

/// The power `u · M u'` the accelerations take, for any model with a mass matrix.
fn inertial_power<M, const NQ: usize, const NU: usize, const NP: usize, const NW: usize>(
    model: &M,
    (q, u): (&SVector<f64, NQ>, &SVector<f64, NU>),
    p: &SVector<f64, NP>,
    w: &SVector<f64, NW>,
) -> Result<f64, EvalError>
where
    M: Dynamics<NQ, NU, NP, NW> + MassMatrix<NQ, NU, NP, NW> + Precision<Real = f64>,
{
    let (a, m) = (model.u_dot(0.0, q, u, p, w)?, model.mass_matrix(0.0, q, p)?);
    Ok(u.dot(&(m * a)))
}
# struct Point;
# impl Precision for Point { type Real = f64; }
# impl Dynamics<1, 1, 1, 1> for Point {
#     fn q_dot_into(&self, _: f64, _: &[f64; 1], u: &[f64; 1], _: &[f64; 1], _: &[f64; 1], out: &mut [f64; 1]) -> Result<(), EvalError> { *out = *u; Ok(()) }
#     fn u_dot_into(&self, _: f64, _: &[f64; 1], _: &[f64; 1], p: &[f64; 1], w: &[f64; 1], out: &mut [f64; 1]) -> Result<(), EvalError> { out[0] = w[0] / p[0]; Ok(()) }
# }
# impl MassMatrix<1, 1, 1, 1> for Point {
#     fn mass_matrix_into(&self, _: f64, _: &[f64; 1], p: &[f64; 1], out: &mut [[f64; 1]; 1]) -> Result<(), EvalError> { out[0][0] = p[0]; Ok(()) }
# }
// A point of mass 2 pushed by 1 N at 3 m/s: the force's power, 3 W.
let one = |x: f64| SVector::from([x]);
assert_eq!(inertial_power(&Point, (&one(0.0), &one(3.0)), &one(2.0), &one(1.0)).unwrap(), 3.0);
```
"#
)]

mod contacts;
mod derivatives;
mod frames;
mod joint_space;
#[cfg(feature = "nalgebra")]
mod nalgebra;

#[cfg(feature = "nalgebra")]
pub use contacts::ManifoldJacobians;
pub use contacts::{ConstraintForces, ContactForces, FrictionConeRatios, Impact, ManifoldDerivatives};
pub use derivatives::{InverseDynamicsDerivatives, Linearization, UDotDerivatives};
pub use frames::{ForwardKinematics, FrameJacobian};
pub use joint_space::{Bias, Gravity, InverseDynamics, MassMatrix, MassMatrixInverse};

use crate::EvalError;
#[cfg(feature = "nalgebra")]
use ::nalgebra::SVector;

/// The number type a generated module computes in: `f64`, or `f32` for firmware.
pub trait Precision {
    /// `f64` or `f32`.
    type Real: Copy + Default + PartialEq + core::fmt::Debug + 'static;
}

/// The equations of motion: `q' = C(q) u + D` and the accelerations `u'(t, q, u, p, w)`.
pub trait Dynamics<const NQ: usize, const NU: usize, const NP: usize, const NW: usize>: Precision {
    /// `q'` into `out`.
    fn q_dot_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        w: &[Self::Real; NW],
        out: &mut [Self::Real; NQ],
    ) -> Result<(), EvalError>;

    /// `u'` into `out`.
    fn u_dot_into(
        &self,
        t: Self::Real,
        q: &[Self::Real; NQ],
        u: &[Self::Real; NU],
        p: &[Self::Real; NP],
        w: &[Self::Real; NW],
        out: &mut [Self::Real; NU],
    ) -> Result<(), EvalError>;

    /// `q'` as a vector.
    #[cfg(feature = "nalgebra")]
    fn q_dot(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
        w: &SVector<Self::Real, NW>,
    ) -> Result<SVector<Self::Real, NQ>, EvalError> {
        nalgebra::vector(|out| {
            self.q_dot_into(t, nalgebra::array(q), nalgebra::array(u), nalgebra::array(p), nalgebra::array(w), out)
        })
    }

    /// `u'` as a vector.
    #[cfg(feature = "nalgebra")]
    fn u_dot(
        &self,
        t: Self::Real,
        q: &SVector<Self::Real, NQ>,
        u: &SVector<Self::Real, NU>,
        p: &SVector<Self::Real, NP>,
        w: &SVector<Self::Real, NW>,
    ) -> Result<SVector<Self::Real, NU>, EvalError> {
        nalgebra::vector(|out| {
            self.u_dot_into(t, nalgebra::array(q), nalgebra::array(u), nalgebra::array(p), nalgebra::array(w), out)
        })
    }
}
