//! The unit quaternion of a free root (Hamilton, `x y z w`, scalar last, base to world): its
//! rotation `R(q)` and its kinematics `q' = q ⊗ (0, ω) / 2`, with `p' = R v` for the origin.
//! (The dense form's free-flyer, `dense.rs`, writes the same two in atoms.)

use super::local::Local;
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

/// `q' = u` for the joints; for a free base `p' = R v` and `q' = q ⊗ (0, ω) / 2`, which keeps
/// the quaternion's norm (the dense form's kinematics; [`crate::urdf`], "Floating base").
pub(crate) fn q_dot(g: &mut Graph, local: &Local, q: &[NodeId], u: &[NodeId]) -> Vec<NodeId> {
    let Some((r, _)) = &local.root else { return u.to_vec() };
    let mut out = apply(g, r, &[u[0], u[1], u[2]]).to_vec();
    let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
    let (wx, wy, wz) = (u[3], u[4], u[5]);
    let half = kane_codegen::Rational::new(1, 2).expect("a rational");
    for terms in [
        [(w, wx, 1), (y, wz, 1), (z, wy, -1)],
        [(w, wy, 1), (z, wx, 1), (x, wz, -1)],
        [(w, wz, 1), (x, wy, 1), (y, wx, -1)],
        [(x, wx, -1), (y, wy, -1), (z, wz, -1)],
    ] {
        let parts: Vec<NodeId> = terms
            .iter()
            .map(|&(a, b, sign)| {
                let ab = g.mul([a, b]);
                g.scale(kane_codegen::Rational::integer(sign), ab)
            })
            .collect();
        let sum = g.add(parts);
        out.push(g.scale(half, sum));
    }
    out.extend_from_slice(&u[6..]);
    out
}

/// The quaternion's coordinates among a free root's seven (position first): what the module's
/// `normalize_coordinates` keeps unit.
pub(crate) const COORDINATES: [usize; 4] = [3, 4, 5, 6];
