//! The joint-space functions a controller calls, from the holonomic terms of Kane's equations:
//! with `F = F_0 + G w` (the generalized active forces, `F_0` at zero inputs) and
//! `F* = -M u' - L`, the motion obeys `M u' + L - F_0 = G w`. So
//!
//! - `mass_matrix` is `M` (the paper's `Q`),
//! - `bias` is `L - F_0` (Coriolis, centrifugal, gravity and every other load at zero input),
//! - `gravity` is the bias at rest, `u = 0`,
//! - `inverse_dynamics` is the input `w = M u' + bias`, where each input is one speed's
//!   generalized force (`G = I`, as a joint's effort is for its joint speed).
//!
//! For a system with constraints these are the terms of all its speeds before the
//! constraints act; inverse dynamics is not defined there (the constraint forces share the
//! work) and is refused.
//!
//! The functions' names, docs and shapes are here, one set for every form of the equations;
//! `system.rs` derives their entries from a `System`'s Kane's equations (with the CAS), the
//! tree's recursive forms on the code generator's graph, and `output.rs` turns either into
//! the code generator's outputs.

mod output;
#[cfg(feature = "cas")]
mod system;

pub(crate) use output::output;

use crate::error::Result;
#[cfg(feature = "cas")]
pub(crate) use system::{check, derive};

/// Which of the joint-space functions to derive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct JointSpace {
    /// `mass_matrix(t, q, p, out)`.
    pub mass_matrix: bool,
    /// `bias(t, q, u, p, out)`.
    pub bias: bool,
    /// `gravity(t, q, p, out)`.
    pub gravity: bool,
    /// `inverse_dynamics(t, q, u, u_dot, p, out)`.
    pub inverse_dynamics: bool,
    /// `forward_kinematics(t, q, p, out)`: every kinematic frame's pose.
    pub forward_kinematics: bool,
    /// `frame_jacobian(t, q, p, out)` and `frame_acceleration_bias(t, q, u, p, out)`.
    pub frame_jacobian: bool,
    /// `mass_matrix_inverse(t, q, p, out)`: `M^{-1}`, row-major (`∂u'/∂w` for joint efforts).
    pub mass_matrix_inverse: bool,
    /// `inverse_dynamics_derivatives(t, q, u, u_dot, p, dtau_dq, dtau_du, dtau_da)`: the
    /// inverse dynamics' Jacobians (`∂τ/∂q` in the tangent space, `∂τ/∂u`, `∂τ/∂u' = M`).
    pub inverse_dynamics_derivatives: bool,
    /// `u_dot_derivatives(t, q, u, p, w, du_dq, du_du, du_dw)`: the forward dynamics'
    /// Jacobians (`∂u'/∂q` in the tangent space, `∂u'/∂u`, `∂u'/∂w`).
    pub u_dot_derivatives: bool,
}

impl JointSpace {
    /// Every function both forms of a tree derive: all but the derivatives
    /// ([`JointSpace::derivatives`]), which the recursive forms alone have.
    pub fn all() -> Self {
        JointSpace {
            mass_matrix: true,
            bias: true,
            gravity: true,
            inverse_dynamics: true,
            forward_kinematics: true,
            frame_jacobian: true,
            ..JointSpace::default()
        }
    }
    /// The derivatives a controller calls: `mass_matrix_inverse`,
    /// `inverse_dynamics_derivatives` and `u_dot_derivatives` (every form of a tree; a
    /// `System` without constraints, `u_dot_derivatives` when its `u'` has a closed form).
    pub fn derivatives() -> Self {
        JointSpace {
            mass_matrix_inverse: true,
            inverse_dynamics_derivatives: true,
            u_dot_derivatives: true,
            ..JointSpace::default()
        }
    }
    /// Whether any of the [`JointSpace::derivatives`] is wanted.
    pub fn any_derivative(&self) -> bool {
        self.mass_matrix_inverse || self.inverse_dynamics_derivatives || self.u_dot_derivatives
    }
    /// Whether any kinematic function (over the kinematic frames) is wanted.
    pub fn kinematics(&self) -> bool {
        self.forward_kinematics || self.frame_jacobian
    }
    /// Whether any is wanted.
    pub fn any(&self) -> bool {
        self.mass_matrix
            || self.bias
            || self.gravity
            || self.inverse_dynamics
            || self.forward_kinematics
            || self.frame_jacobian
            || self.any_derivative()
    }
}

/// How a function's entries come from its atoms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Form {
    /// The atoms are the entries.
    Direct,
    /// The atoms are poses (12 per frame); the entries are their Jacobians, formed on the
    /// code generator's graph by exact derivatives.
    Jacobians,
    /// The atoms are poses; the entries are `J'(q, u) u` per frame.
    JacobianRates,
}

/// One function: what the code generator is told about it, and its entries in `out` order
/// (atoms of the dense form, or nodes of the recursive one).
pub(crate) struct Entries<T> {
    pub(crate) form: Form,
    pub(crate) name: &'static str,
    pub(crate) doc: &'static str,
    pub(crate) reads: kane_codegen::Reads,
    pub(crate) len: &'static str,
    pub(crate) names: Vec<String>,
    pub(crate) atoms: Vec<T>,
}

impl<T> Entries<T> {
    #[cfg(feature = "cas")]
    /// The same function over other entries (the atoms lowered to nodes).
    pub(crate) fn with<U>(&self, atoms: Vec<U>) -> Entries<U> {
        let Entries { form, name, doc, reads, len, .. } = *self;
        Entries { form, name, doc, reads, len, names: self.names.clone(), atoms }
    }
}

const MASS_MATRIX_DOC: &str = "The mass matrix `M(q)` (the paper's `Q` of `F* = -Q u' - L`), row-major over\n[`SPEEDS`] (`out[r * NU + s] = M[r][s]`), symmetric and positive definite. In SI units:\nkg, kg m and kg m^2 for pairs of translational and rotational speeds. For a model with\nconstraints it is the matrix of all its speeds before the constraints act.";
const BIAS_DOC: &str = "The bias `C(q, u) u + g(q) = L - F(w = 0)`, one per speed: what the efforts must supply\nbeyond `M u'` (Coriolis, centrifugal and gravity terms, and every other load at zero input),\nso that `mass_matrix * u' + bias = inverse_dynamics`. Units of the generalized forces (N\nfor a translational speed, N m for a rotational one).";
const GRAVITY_DOC: &str = "The generalized gravity `g(q)`: the [`bias`] at rest (`u = 0`), the efforts that hold the\nconfiguration still (gravity, and any spring or other load that acts at rest).";
const FORWARD_KINEMATICS_DOC: &str = "Forward kinematics: per frame of [`FRAMES`], 12 numbers: its origin's position in the\ninertial frame (3, m), then its rotation matrix to the inertial frame, row-major (9: the\ncolumns are the frame's axes in inertial coordinates, `x_world = R x_frame`), as\nPinocchio's `oMf[frame].translation` and `.rotation`.";
const FRAME_JACOBIAN_DOC: &str = "Frame Jacobians: per frame of [`FRAMES`], a 6 × NU block, row-major: the linear velocity\nof its origin (3 rows, m/s per unit speed), then its angular velocity (3 rows), both in\ninertial-frame axes (Pinocchio's `LOCAL_WORLD_ALIGNED`). Exact derivatives of\n[`forward_kinematics`] composed with `q' = C u + D`.";
const FRAME_ACCELERATION_BIAS_DOC: &str = "`J'(q, u) u` per frame of [`FRAMES`] (6 each: linear, then angular, inertial-frame axes):\nthe frame's classical acceleration at `u' = 0`, so that its acceleration is\n`J u' + J' u` (for operational-space control).";
const INVERSE_DYNAMICS_DOC: &str = "Inverse dynamics: the inputs, in the order of [`INPUTS`], that produce the accelerations\n`u_dot` at the state `(q, u)`: `w = M(q) u' + C(q, u) u + g(q)`. Each input is the\ngeneralized force of its own speed (a joint's torque in N m, or force in N).";

/// The dynamic quantities of the joint space, one function each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Quantity {
    MassMatrix,
    Bias,
    Gravity,
    InverseDynamics,
}

/// The wanted dynamic functions, in the order above, their entries from `entries` (asked only
/// for those wanted): names, docs and shapes are the same for every form of the equations.
pub(crate) fn dynamics<T>(
    wanted: JointSpace,
    speeds: &[String],
    inputs: &[String],
    mut entries: impl FnMut(Quantity) -> Result<Vec<T>>,
) -> Result<Vec<Entries<T>>> {
    let per_speed = |what: &str| speeds.iter().map(|s| format!("{what}_{s}")).collect::<Vec<_>>();
    let reads = |u: bool, u_dot: bool| kane_codegen::Reads { u, u_dot, w: false };
    let table = [
        (wanted.mass_matrix, Quantity::MassMatrix, "mass_matrix", MASS_MATRIX_DOC, reads(false, false), "NU * NU"),
        (wanted.bias, Quantity::Bias, "bias", BIAS_DOC, reads(true, false), "NU"),
        (wanted.gravity, Quantity::Gravity, "gravity", GRAVITY_DOC, reads(false, false), "NU"),
        (
            wanted.inverse_dynamics,
            Quantity::InverseDynamics,
            "inverse_dynamics",
            INVERSE_DYNAMICS_DOC,
            reads(true, true),
            "NW",
        ),
    ];
    let mut out = Vec::new();
    for (want, function, name, doc, reads, len) in table {
        if !want {
            continue;
        }
        let names = match function {
            Quantity::MassMatrix => {
                speeds.iter().flat_map(|r| speeds.iter().map(move |s| format!("M[{r}][{s}]"))).collect()
            }
            Quantity::Bias => per_speed("bias"),
            Quantity::Gravity => per_speed("g"),
            Quantity::InverseDynamics => inputs.to_vec(),
        };
        out.push(Entries { form: Form::Direct, name, doc, reads, len, names, atoms: entries(function)? });
    }
    Ok(out)
}

/// Forward kinematics, and the frames' Jacobians and `J' u`, over `frames` from their
/// `poses` (12 per frame: origin, then rotation row-major).
pub(crate) fn kinematics<T: Clone>(
    wanted: JointSpace,
    frames: &[String],
    speeds: &[String],
    poses: Vec<T>,
) -> Vec<Entries<T>> {
    let per_frame = |labels: &[String]| -> Vec<String> {
        frames.iter().flat_map(|f| labels.iter().map(move |l| format!("{f}.{l}"))).collect()
    };
    let labels = |ls: &[&str]| ls.iter().map(|l| l.to_string()).collect::<Vec<_>>();
    let none = kane_codegen::Reads::default();
    let mut out = Vec::new();
    if wanted.forward_kinematics {
        let names = per_frame(&labels(&["x", "y", "z", "R00", "R01", "R02", "R10", "R11", "R12", "R20", "R21", "R22"]));
        let doc = FORWARD_KINEMATICS_DOC;
        let atoms = poses.clone();
        out.push(Entries {
            form: Form::Direct,
            name: "forward_kinematics",
            doc,
            reads: none,
            len: "12 * NF",
            names,
            atoms,
        });
    }
    if wanted.frame_jacobian {
        let rows: Vec<String> = ["vx", "vy", "vz", "wx", "wy", "wz"]
            .iter()
            .flat_map(|r| speeds.iter().map(move |s| format!("J{r}[{s}]")))
            .collect();
        out.push(Entries {
            form: Form::Jacobians,
            name: "frame_jacobian",
            doc: FRAME_JACOBIAN_DOC,
            reads: none,
            len: "6 * NU * NF",
            names: per_frame(&rows),
            atoms: poses.clone(),
        });
        out.push(Entries {
            form: Form::JacobianRates,
            name: "frame_acceleration_bias",
            doc: FRAME_ACCELERATION_BIAS_DOC,
            reads: kane_codegen::Reads { u: true, ..none },
            len: "6 * NF",
            names: per_frame(&labels(&["ax", "ay", "az", "alpha_x", "alpha_y", "alpha_z"])),
            atoms: poses,
        });
    }
    out
}
