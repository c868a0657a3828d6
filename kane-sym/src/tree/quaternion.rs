//! The unit quaternion of a free root (Hamilton, `x y z w`, scalar last, base to world) or of
//! a spherical joint (child to joint frame): its rotation `R(q)` and its kinematics
//! `q' = q ⊗ (0, ω) / 2` (`ω` in the axes it turns to), with `p' = R v` for a free root's
//! origin. (The dense form's free-flyer, `dense.rs`, writes the same two in atoms.)

use super::bodies::Bodies;
use super::local::Local;
use super::model::JointType;
use super::spatial::{M3, apply};
use kane_codegen::{Graph, NodeId};

/// The free base's rotation from its unit quaternion `(x, y, z, w)`.
pub(crate) fn rotation(g: &mut Graph, q: &[NodeId]) -> M3 {
    let (x, y, z, w) = (q[0], q[1], q[2], q[3]);
    let two = kane_codegen::Rational::integer(2);
    let one = g.int(1);
    let mut p = |a: NodeId, b: NodeId, c: NodeId, d: NodeId, sign: i128| {
        let (ab, cd) = (g.mul([a, b]), g.mul([c, d]));
        let cd = g.scale(kane_codegen::Rational::integer(sign), cd);
        let sum = g.add([ab, cd]);
        g.scale(two, sum)
    };
    let (xy_m, xy_p) = (p(x, y, z, w, -1), p(x, y, z, w, 1));
    let (xz_p, xz_m) = (p(x, z, y, w, 1), p(x, z, y, w, -1));
    let (yz_m, yz_p) = (p(y, z, x, w, -1), p(y, z, x, w, 1));
    let mut diag = |a: NodeId, b: NodeId| {
        let (aa, bb) = (g.mul([a, a]), g.mul([b, b]));
        let sum = g.add([aa, bb]);
        let minus = g.scale(kane_codegen::Rational::integer(-2), sum);
        g.add([one, minus])
    };
    let (d0, d1, d2) = (diag(y, z), diag(x, z), diag(x, y));
    [[d0, xy_m, xz_p], [xy_p, d1, yz_m], [xz_m, yz_p, d2]]
}

/// `q' = u` for the one-speed joints; for a free base `p' = R v` and `q' = q ⊗ (0, ω) / 2`,
/// which keeps the quaternion's norm (the dense form's kinematics; [`crate::urdf`], "Floating
/// base"), and the same quaternion rate for each spherical joint, `ω` its three speeds.
pub(crate) fn q_dot(g: &mut Graph, bodies: &Bodies, local: &Local, q: &[NodeId], u: &[NodeId]) -> Vec<NodeId> {
    let (nb, nq_base) = super::local::base_sizes(bodies);
    let mut out = Vec::with_capacity(q.len());
    if let Some((r, _)) = &local.root {
        out.extend(apply(g, r, &[u[0], u[1], u[2]]));
        out.extend(rate(g, &q[3..7], &u[3..6]));
    }
    for (k, j) in bodies.joints.iter().enumerate().filter(|(_, j)| !j.coordinates.is_empty()) {
        if j.kind == JointType::Spherical {
            let at = nq_base + j.q_at;
            out.extend(rate(g, &q[at..at + 4], &u[nb + k..nb + k + 3]));
        } else {
            out.push(u[nb + k]);
        }
    }
    out
}

/// `q ⊗ (0, ω) / 2` for the unit quaternion `q` (`x y z w`) and the angular velocity `ω` in
/// the axes it turns to.
fn rate(g: &mut Graph, q: &[NodeId], w: &[NodeId]) -> [NodeId; 4] {
    let (x, y, z, qw) = (q[0], q[1], q[2], q[3]);
    let (wx, wy, wz) = (w[0], w[1], w[2]);
    let half = kane_codegen::Rational::new(1, 2).expect("a rational");
    [
        [(qw, wx, 1), (y, wz, 1), (z, wy, -1)],
        [(qw, wy, 1), (z, wx, 1), (x, wz, -1)],
        [(qw, wz, 1), (x, wy, 1), (y, wx, -1)],
        [(x, wx, -1), (y, wy, -1), (z, wz, -1)],
    ]
    .map(|terms| {
        let parts: Vec<NodeId> = terms
            .iter()
            .map(|&(a, b, sign)| {
                let ab = g.mul([a, b]);
                g.scale(kane_codegen::Rational::integer(sign), ab)
            })
            .collect();
        let sum = g.add(parts);
        g.scale(half, sum)
    })
}

/// Where a free root's quaternion stands among its seven coordinates (position first): its
/// `x`, then `y z w`.
pub(crate) const BASE_QUATERNION: usize = 3;

/// `q ⊗ exp(δ)` for the unit quaternion `q` (`x y z w`) and the rotation vector `δ` in the axes
/// it turns to (`exp(δ) = (sin(|δ|/2) δ/|δ|, cos(|δ|/2))`): `q` turned by `δ` for unit time, in
/// `f64`.
pub(crate) fn exp_times(q: &[f64], delta: &[f64]) -> [f64; 4] {
    let angle = (delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2]).sqrt();
    // sin(a/2)/a, whose series holds to rounding below 1e-4.
    let s = if angle > 1e-4 { (angle / 2.0).sin() / angle } else { 0.5 - angle * angle / 48.0 };
    let p = [s * delta[0], s * delta[1], s * delta[2], (angle / 2.0).cos()];
    let (x, y, z, w) = (q[0], q[1], q[2], q[3]);
    [
        w * p[0] + x * p[3] + y * p[2] - z * p[1],
        w * p[1] - x * p[2] + y * p[3] + z * p[0],
        w * p[2] + x * p[1] - y * p[0] + z * p[3],
        w * p[3] - x * p[0] - y * p[1] - z * p[2],
    ]
}
