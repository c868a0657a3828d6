//! Forward kinematics, down the tree from the root: every body's twist and acceleration in
//! its own axes ([`motion`], the forward pass the recursions share), its axes and origin in
//! the world, and every link's pose, Jacobian and `J' u` from them (Pinocchio's
//! `LOCAL_WORLD_ALIGNED`): a Jacobian's column is its joint's motion subspace carried to the
//! frame's origin in world axes, `J' u` the frame's classical acceleration at `u' = 0` from
//! the pass's accelerations. Nothing is differentiated: each frame costs a bounded amount
//! per joint above it.

use super::bodies::Bodies;
use super::local::{Local, base_sizes, matrix, vector};
use super::model::JointType;
use super::spatial::{M3, Ring, Spatial, V3, add3, apply, cross, matmul};
use crate::error::Result;
use kane_codegen::{Graph, NodeId};

/// A body's twist and acceleration, in its own axes.
pub(crate) type Motion<T> = (Spatial<T>, Spatial<T>);

/// Every body's twist and acceleration, in its own axes, root first.
pub(crate) type Motions<T> = (Vec<Spatial<T>>, Vec<Spatial<T>>);

/// Every body's twist and acceleration in its axes about its origin, from the root's
/// (`root`: its twist and acceleration): `V_k = X_k V_parent + S_k u_k` and
/// `A_k = X_k A_parent + S_k u'_k + V_k ×m S_k u_k` ([`Received::velocity_product`]).
pub(crate) fn motion<R: Ring>(
    g: &mut R,
    bodies: &Bodies,
    local: &Local<R::T>,
    u: &[R::T],
    u_dot: &[R::T],
    root: Motion<R::T>,
) -> Motions<R::T> {
    let nb = base_sizes(bodies).0;
    let (mut velocity, mut acceleration) = (vec![root.0], vec![root.1]);
    let mut received = Received::new(root.0);
    for (k, j) in bodies.joints.iter().enumerate() {
        let (m, r, s) = (&local.axes[k], &local.offset[k], local.subspace[k]);
        let su = s.scale(g, u[nb + k]);
        let carried = velocity[j.parent].to_child(g, m, r);
        let v = carried.add(g, &su);
        let su_dot = s.scale(g, u_dot[nb + k]);
        let rate = received.velocity_product(g, j, carried, &v, &su);
        let a = acceleration[j.parent].to_child(g, m, r).add(g, &su_dot).add(g, &rate);
        velocity.push(v);
        acceleration.push(a);
    }
    (velocity, acceleration)
}

/// The twist each body's joint step received from its parent (`X V_parent`), kept where a
/// spherical joint's later steps need it: their velocity-product acceleration is the joint's,
/// from the twist its first step received.
pub(crate) struct Received<T>(Vec<Spatial<T>>);

impl<T: Copy> Received<T> {
    /// From the root's twist.
    pub(crate) fn new(root: Spatial<T>) -> Self {
        Received(vec![root])
    }

    /// Joint `k`'s velocity-product acceleration `V_k ×m S_k u_k` (`su`), with its child's
    /// twist `V_k` (`v`, the `carried` twist plus `su`); for a spherical joint's steps
    /// `(X V_parent) ×m S_k u_k`, from the twist the joint's first step received. (For one
    /// speed the two are equal, `S u ×m S u` being zero; over a ball's three steps only the
    /// latter is the joint's, `(X V_parent + S ω) ×m S ω`.)
    pub(crate) fn velocity_product<R: Ring<T = T>>(
        &mut self,
        g: &mut R,
        joint: &super::bodies::Joint,
        carried: Spatial<T>,
        v: &Spatial<T>,
        su: &Spatial<T>,
    ) -> Spatial<T> {
        let entry = if joint.continues() { self.0[joint.parent] } else { carried };
        self.0.push(entry);
        if joint.kind == JointType::Spherical { entry.cross_motion(g, su) } else { v.cross_motion(g, su) }
    }
}

/// Every body's axes and origin in the world (the root's are the world's).
pub(crate) fn world(g: &mut Graph, bodies: &Bodies, local: &Local) -> (Vec<M3>, Vec<V3>) {
    let (zero, one) = (g.int(0), g.int(1));
    let identity: M3 = std::array::from_fn(|i| std::array::from_fn(|k| if i == k { one } else { zero }));
    let (root_rotation, root_origin) = local.root.unwrap_or((identity, [zero; 3]));
    let (mut rotation, mut origin) = (vec![root_rotation], vec![root_origin]);
    for (k, j) in bodies.joints.iter().enumerate() {
        let (rp, op) = (rotation[j.parent], origin[j.parent]);
        let along = apply(g, &rp, &local.offset[k]);
        origin.push(add3(g, &op, &along));
        rotation.push(matmul(g, &rp, &local.axes[k]));
    }
    (rotation, origin)
}

/// The pose of each link of `frames` (indices into `bodies.links`): its origin, then its
/// rotation to the world, row-major (12 nodes).
pub(crate) fn poses(
    g: &mut Graph,
    bodies: &Bodies,
    frames: &[usize],
    rotation: &[M3],
    origin: &[V3],
) -> Result<Vec<NodeId>> {
    let mut poses = Vec::with_capacity(12 * frames.len());
    for &f in frames {
        let (_, body, r, p) = &bodies.links[f];
        let (rb, ob) = (rotation[*body], origin[*body]);
        let p = vector(g, p)?;
        let along = apply(g, &rb, &p);
        poses.extend(add3(g, &ob, &along));
        let r = matrix(g, r)?;
        poses.extend(matmul(g, &rb, &r).into_iter().flatten());
    }
    Ok(poses)
}

/// `R e_i`: column `i` of `r`.
fn column(r: &M3, i: usize) -> V3 {
    [r[0][i], r[1][i], r[2][i]]
}

/// A twist in world axes at a frame's origin, linear part first, as a Jacobian column.
fn at_frame(g: &mut Graph, angular: V3, linear: V3, arm: &V3) -> [NodeId; 6] {
    let moment = cross(g, &angular, arm);
    let linear = add3(g, &linear, &moment);
    [linear[0], linear[1], linear[2], angular[0], angular[1], angular[2]]
}

/// The Jacobian of each link of `frames` (`poses` are theirs), `6 × NU` row-major per frame (the linear velocity of its origin,
/// then its angular velocity, world axes): joint `k` above the frame contributes its subspace
/// `S_k` in world axes carried from its child's origin `o` to the frame's `p`, `(R S_ω,
/// R S_v + R S_ω × (p - o))`; a free root's speeds, its axes' columns.
pub(crate) fn frame_jacobians(
    g: &mut Graph,
    bodies: &Bodies,
    local: &Local,
    frames: &[usize],
    world: (&[M3], &[V3]),
    poses: &[NodeId],
) -> Vec<NodeId> {
    let (rotation, origin) = world;
    let (nb, nu) = (base_sizes(bodies).0, base_sizes(bodies).0 + bodies.joints.len());
    let zero = g.int(0);
    let mut out = Vec::with_capacity(frames.len() * 6 * nu);
    for (f, &link) in frames.iter().enumerate() {
        let body = &bodies.links[link].1;
        let p = [poses[12 * f], poses[12 * f + 1], poses[12 * f + 2]];
        let mut columns = vec![[zero; 6]; nu];
        let arm = |g: &mut Graph, o: &V3| -> V3 {
            std::array::from_fn(|i| {
                let minus = g.neg(o[i]);
                g.add([p[i], minus])
            })
        };
        let mut b = *body;
        while b > 0 {
            let k = b - 1;
            let s = local.subspace[k];
            let (angular, linear) = (apply(g, &rotation[b], &s.angular), apply(g, &rotation[b], &s.linear));
            let d = arm(g, &origin[b]);
            columns[nb + k] = at_frame(g, angular, linear, &d);
            b = bodies.joints[k].parent;
        }
        if bodies.floating {
            let d = arm(g, &origin[0]);
            for i in 0..3 {
                let axis = column(&rotation[0], i);
                columns[i] = [axis[0], axis[1], axis[2], zero, zero, zero];
                columns[3 + i] = at_frame(g, axis, [zero; 3], &d);
            }
        }
        out.extend((0..6).flat_map(|r| columns.iter().map(move |c| c[r])).collect::<Vec<_>>());
    }
    out
}

/// The `J' u` of each link of `frames`: the classical acceleration of its origin at `u' = 0` (no gravity),
/// then its angular acceleration, in world axes. With the body's twist `(ω, v)` and
/// acceleration `(α, a)` from [`motion`] and the frame's origin at `r` in the body's axes:
/// `R (a + α × r + ω × (v + ω × r))` and `R α`.
pub(crate) fn frame_biases(
    g: &mut Graph,
    bodies: &Bodies,
    local: &Local,
    frames: &[usize],
    rotation: &[M3],
    u: &[NodeId],
    root_velocity: Spatial,
) -> Result<Vec<NodeId>> {
    let zero = vec![g.int(0); u.len()];
    let still = Spatial::zero(g);
    let (velocity, acceleration) = motion(g, bodies, local, u, &zero, (root_velocity, still));
    let mut out = Vec::with_capacity(6 * frames.len());
    for &f in frames {
        let (_, body, _, r) = &bodies.links[f];
        let r = vector(g, r)?;
        let (v, a) = (velocity[*body], acceleration[*body]);
        let w_r = cross(g, &v.angular, &r);
        let v_r = add3(g, &v.linear, &w_r);
        let alpha_r = cross(g, &a.angular, &r);
        let w_v = cross(g, &v.angular, &v_r);
        let a_r = add3(g, &a.linear, &alpha_r);
        let classical = add3(g, &a_r, &w_v);
        out.extend(apply(g, &rotation[*body], &classical));
        out.extend(apply(g, &rotation[*body], &a.angular));
    }
    Ok(out)
}
