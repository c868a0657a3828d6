//! The subtree wrenches: the recursive Newton–Euler sums, `S_k · W_k` per joint with `W_k`
//! the rate of momentum of everything beyond joint `k` (gravity as the root's acceleration
//! `-g`). At speeds `u` and accelerations `u'` they are the inverse dynamics; at `u' = 0` the
//! bias `L - F(w = 0)`; at `u = u' = 0` gravity's generalized forces. Twists and
//! accelerations go down the tree (the forward pass), wrenches come up it (the backward pass).

use super::bodies::Bodies;
use super::kinematics::Motion;
use super::local::{Local, base_sizes};
use super::spatial::{Ring, Spatial, SpatialInertia, add3, scale3};
use crate::error::Result;

/// `S_k · W_k` per joint: the recursive Newton–Euler sums at speeds `u` and accelerations
/// `u_dot` (gravity as the root's acceleration), plus each joint's damping `d u`: on the
/// graph for generated code, in `f64` for the checks.
pub(crate) fn rnea<R: Ring>(
    g: &mut R,
    bodies: &Bodies,
    local: &Local<R::T>,
    u: &[R::T],
    u_dot: &[R::T],
) -> Result<Vec<R::T>> {
    let (nb, nj) = (base_sizes(bodies).0, bodies.joints.len());
    let root = root_motion(g, bodies, local, u, u_dot)?;
    let ju = &u[nb..];
    let (velocity, acceleration) = super::kinematics::motion(g, bodies, local, u, u_dot, root);
    let mut wrench = vec![Spatial::zero(g); nj + 1];
    for (b, inertia) in local.inertia.iter().enumerate() {
        if let Some(inertia) = inertia {
            wrench[b] = momentum_rate(g, inertia, &velocity[b], &acceleration[b]);
        }
    }
    let zero = g.int(0);
    let mut out = vec![zero; nb + nj];
    for (k, j) in bodies.joints.iter().enumerate().rev() {
        let mut tau = local.subspace[k].pair(g, &wrench[k + 1]);
        if let Some(d) = &j.damping {
            let d = g.constant(d)?;
            let du = g.product(d, ju[k]);
            tau = g.sum(&[tau, du]);
        }
        out[nb + k] = tau;
        let up = wrench[k + 1].to_parent(g, &local.axes[k], &local.offset[k]);
        wrench[j.parent] = wrench[j.parent].add(g, &up);
    }
    if bodies.floating {
        // The base speeds pair with the root's wrench: force first, then moment (its axes).
        let w = wrench[0];
        out[..6].copy_from_slice(&[w.linear[0], w.linear[1], w.linear[2], w.angular[0], w.angular[1], w.angular[2]]);
    }
    Ok(out)
}

/// `f = I A + V ×* I V`: the rate of a body's momentum.
fn momentum_rate<R: Ring>(
    g: &mut R,
    inertia: &SpatialInertia<R::T>,
    v: &Spatial<R::T>,
    a: &Spatial<R::T>,
) -> Spatial<R::T> {
    let ia = inertia.times(g, a);
    let h = inertia.times(g, v);
    let vh = v.cross_force(g, &h);
    ia.add(g, &vh)
}

/// The root's twist and acceleration in its axes: at rest on a fixed base (gravity as the
/// upward acceleration `-g`); the base speeds `(v, ω)` and their rates for a free one, with
/// `-g` in its axes, `R^T (-g)` (each nonzero component of `-g` times its row of `R`).
pub(crate) fn root_motion<R: Ring>(
    g: &mut R,
    bodies: &Bodies,
    local: &Local<R::T>,
    u: &[R::T],
    u_dot: &[R::T],
) -> Result<Motion<R::T>> {
    let zero = g.int(0);
    let up = [g.constant(&bodies.up[0])?, g.constant(&bodies.up[1])?, g.constant(&bodies.up[2])?];
    let Some((r, _)) = &local.root else {
        return Ok((Spatial::zero(g), Spatial { angular: [zero; 3], linear: up }));
    };
    let velocity = Spatial { angular: [u[3], u[4], u[5]], linear: [u[0], u[1], u[2]] };
    let mut linear = [u_dot[0], u_dot[1], u_dot[2]];
    for i in (0..3).filter(|&i| !bodies.up[i].is_zero()) {
        let gravity = scale3(g, up[i], &r[i]);
        linear = add3(g, &linear, &gravity);
    }
    Ok((velocity, Spatial { angular: [u_dot[3], u_dot[4], u_dot[5]], linear }))
}
