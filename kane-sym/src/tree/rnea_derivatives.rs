//! The inverse dynamics' derivatives `∂τ/∂q` (tangent space) and `∂τ/∂u`, every column at
//! once, by the analytic recursions of Carpentier and Mansard (2018, "Analytical derivatives
//! of rigid body dynamics algorithms"; Pinocchio's `computeRNEADerivatives`): one forward
//! pass and one backward pass, where forward mode would pass over the subtree of every
//! column.
//!
//! Everything is in one fixed frame, the root's (the ground's axes for a fixed base; the
//! free base's axes at this instant for a floating one, gravity `R^T (-g)` in them, as the
//! other recursions have it). In a fixed frame a joint's motion subspace `J_c` (its axis
//! carried to the frame's origin) moves only with the joints above it, `∂J_d/∂q_c = J_c × J_d`,
//! and the subtree wrench of joint `d` changes with `q_c` (`c` above `d`) by the same amount
//! for every joint above `c`. So each column needs only what its own joint sees:
//!
//! - forward, per column: `dV/dq = V_p × J`, `dA/dq = A_p × J + V_p × dV/dq`,
//!   `dA/du = V × J + dV/dq` (`V_p`, `A_p` the twist and acceleration, gravity's `-g` in it,
//!   of the body the joint is mounted on, `V` its child's);
//! - per body: its inertia `Y` in the fixed frame, its momentum `h = Y V`, the rate of it
//!   `f = Y A + V ×* h`, and `Ẏ`, the operator `m ↦ V ×* Y m - Y (V × m) + m ×* h`. Written
//!   out (`Y` with mass `m`, first moment `c`, inertia `I_O` about the origin; `V = (ω, v)`)
//!   it reads only the angular part of `m`: `Ẏ (ω', v') = (D ω', -2 h_lin × ω')` with
//!   `D = [ω]× I_O - I_O [ω]× + 2 (v·c) 1 - c v^T - v c^T - [h_ang]×`. Summed over a subtree
//!   (`Y^c`, `Ẏ^c` as `D^c`, `Σ h_lin`, `f^c`), going up;
//! - backward, per column `c` with its subtree's sums: `dF/du' = Y^c J`, `(Ẏ^c)^T J`,
//!   `dF/dq = Ẏ^c dV/dq + Y^c dA/dq`, `dF/du = Ẏ^c J + Y^c dA/du`; then the entries: for `d` below
//!   `c`, `∂τ_d/∂q_c = dF_d/du' · dA_c/dq + ((Ẏ^c_d)^T J_d) · dV_c/dq` and
//!   `∂τ_d/∂u_c = dF_d/du' · dA_c/du + ((Ẏ^c_d)^T J_d) · J_c`; `∂τ_c/∂q_d = J_c · (dF_d/dq + J_d ×* f^c_d)`
//!   and `∂τ_c/∂u_d = J_c · dF_d/du`.
//!
//! A joint of several speeds (a free base, a spherical joint's three steps) is one joint:
//! its columns share the body it is mounted on and its child, and within it
//! `∂τ_c/∂q_d = J_c · dF_d/dq` (without `J_d ×* f`: the joint's own axes turn with each of its
//! speeds, which cancels that term). A free base is a joint of six speeds at the root,
//! `J = 1` (linear speeds first, as the base's speeds are); its tangent directions are the
//! base's local perturbation `q ⊕ δ`, Pinocchio's, and a spherical joint's the rotations
//! about its child's axes. Joint damping `d u` adds `d` to `∂τ/∂u`'s diagonal.

use super::bodies::Bodies;
use super::local::{Local, base_sizes};
use super::rnea::root_motion;
use super::spatial::{M3, Ring, Spatial, SpatialInertia, V3, add3, apply, cross, dot, matmul};
use crate::error::Result;
use kane_codegen::{Graph, NodeId};

/// `∂τ/∂q` (tangent space) and `∂τ/∂u` of the inverse dynamics at speeds `u` and
/// accelerations `u_dot`, each as columns (column = the speed, row = the input).
pub(crate) struct Jacobians {
    pub(crate) dq: Vec<Vec<NodeId>>,
    pub(crate) du: Vec<Vec<NodeId>>,
}

/// A speed's column as the recursions see it: its motion subspace in the fixed frame, the
/// body it moves, the body its joint is mounted on (`None`: the ground, or the world for a
/// free base), its joint's child, and its joint (the joint's first column).
struct Column {
    axis: Spatial,
    body: usize,
    mounted_on: Option<usize>,
    child: usize,
    joint: usize,
}

/// What the backward pass keeps of each column for the entries.
struct Kept {
    dv_dq: Spatial,
    da_dq: Spatial,
    da_du: Spatial,
    df_da: Spatial,
    yt_j: V3,
    df_dq: Spatial,
    df_dq_carried: Spatial,
    df_du: Spatial,
}

/// A subtree's sums: its inertia, `Ẏ` as `D` and `Σ h_lin`, and its wrench `f`.
struct Sums {
    inertia: SpatialInertia,
    d: M3,
    h_linear: V3,
    wrench: Spatial,
}

/// The Jacobians of [`super::rnea::rnea`] at `u`, `u_dot`, by the module's recursions.
pub(crate) fn rnea_derivatives(
    g: &mut Graph,
    bodies: &Bodies,
    local: &Local,
    u: &[NodeId],
    u_dot: &[NodeId],
) -> Result<Jacobians> {
    let nb = base_sizes(bodies).0;
    let n = nb + bodies.joints.len();
    let columns = columns(g, bodies, local);
    let root = root_motion(g, bodies, local, u, u_dot)?;
    let zeros = vec![g.int(0); n];
    let world = root_motion(g, bodies, local, &zeros, &zeros)?.1;
    // Forward: every body's twist and acceleration in the fixed frame.
    let (mut velocity, mut acceleration) = (vec![root.0], vec![root.1]);
    for (k, j) in bodies.joints.iter().enumerate() {
        let c = &columns[nb + k];
        let su = c.axis.scale(g, u[nb + k]);
        let received = match c.mounted_on {
            Some(b) => velocity[b],
            None => Spatial::zero(g),
        };
        let v = total(g, &[velocity[j.parent], su]);
        let (su_dot, product) = (c.axis.scale(g, u_dot[nb + k]), received.cross_motion(g, &su));
        let a = total(g, &[acceleration[j.parent], su_dot, product]);
        velocity.push(v);
        acceleration.push(a);
    }
    let (rotation, origin) = poses(g, bodies, local);
    let mut sums: Vec<Sums> = (0..=bodies.joints.len())
        .map(|b| {
            let inertia = local.inertia[b].map(|i| i.to_parent(g, &rotation[b], &origin[b]));
            body_sums(g, inertia, &velocity[b], &acceleration[b])
        })
        .collect();
    // Backward: each column from its subtree's sums, each body's sums added to its parent's.
    let mut kept: Vec<Option<Kept>> = (0..n).map(|_| None).collect();
    for c in (0..n).rev() {
        let col = &columns[c];
        let (vp, ap) = col.mounted_on.map_or((None, world), |b| (Some(velocity[b]), acceleration[b]));
        kept[c] = Some(keep(g, &col.axis, vp, &ap, &velocity[col.child], &sums[col.body]));
        if c >= nb {
            let (body, parent) = (col.body, bodies.joints[c - nb].parent);
            let child = std::mem::replace(&mut sums[body], body_sums(g, None, &velocity[0], &acceleration[0]));
            sums[parent] = add_sums(g, &sums[parent], &child);
        }
    }
    let kept: Vec<Kept> = kept.into_iter().map(|k| k.expect("every column is kept")).collect();
    let zero = g.int(0);
    let (mut dq, mut du) = (vec![vec![zero; n]; n], vec![vec![zero; n]; n]);
    let parents: Vec<usize> = bodies.joints.iter().map(|j| j.parent).collect();
    let above = |a: usize, mut b: usize| {
        while b != 0 {
            b = parents[b - 1];
            if b == a {
                return true;
            }
        }
        false
    };
    for c in 0..n {
        let (jc, kc) = (&columns[c].axis, &kept[c]);
        for d in 0..n {
            let kd = &kept[d];
            if columns[d].joint == columns[c].joint {
                dq[d][c] = jc.pair(g, &kd.df_dq);
                du[d][c] = jc.pair(g, &kd.df_du);
            } else if above(columns[c].body, columns[d].body) {
                let (a, b) = (kd.df_da.pair(g, &kc.da_dq), dot(g, &kd.yt_j, &kc.dv_dq.angular));
                dq[c][d] = g.add([a, b]);
                let (a, b) = (kd.df_da.pair(g, &kc.da_du), dot(g, &kd.yt_j, &jc.angular));
                du[c][d] = g.add([a, b]);
                dq[d][c] = jc.pair(g, &kd.df_dq_carried);
                du[d][c] = jc.pair(g, &kd.df_du);
            }
        }
    }
    for (k, j) in bodies.joints.iter().enumerate() {
        if let Some(d) = &j.damping {
            let d = d.node(g)?;
            du[nb + k][nb + k] = g.add([du[nb + k][nb + k], d]);
        }
    }
    Ok(Jacobians { dq, du })
}

/// Every speed's [`Column`]: a free base's six (linear, then angular), then each joint step's.
fn columns(g: &mut Graph, bodies: &Bodies, local: &Local) -> Vec<Column> {
    let (zero, one) = (g.int(0), g.int(1));
    let mut out = vec![];
    if bodies.floating {
        for i in 0..6 {
            let unit: V3 = std::array::from_fn(|k| if k == i % 3 { one } else { zero });
            let axis = if i < 3 {
                Spatial { angular: [zero; 3], linear: unit }
            } else {
                Spatial { angular: unit, linear: [zero; 3] }
            };
            out.push(Column { axis, body: 0, mounted_on: None, child: 0, joint: 0 });
        }
    }
    let nb = out.len();
    let (rotation, origin) = poses(g, bodies, local);
    for (k, j) in bodies.joints.iter().enumerate() {
        let (b, s) = (k + 1, &local.subspace[k]);
        let angular = apply(g, &rotation[b], &s.angular);
        let (linear, moment) = (apply(g, &rotation[b], &s.linear), cross(g, &origin[b], &angular));
        let axis = Spatial { angular, linear: add3(g, &linear, &moment) };
        let (mounted_on, joint) = if j.continues() {
            let first: &Column = &out[nb + k - 1];
            (first.mounted_on, first.joint)
        } else {
            ((j.parent > 0 || bodies.floating).then_some(j.parent), nb + k)
        };
        // The joint's child: its last step's body.
        let last = (k + 1..bodies.joints.len()).take_while(|&l| bodies.joints[l].continues()).last().unwrap_or(k);
        out.push(Column { axis, body: b, mounted_on, child: last + 1, joint });
    }
    out
}

/// Every body's axes and origin in the fixed frame, each origin a running total down the
/// tree (kept: flattened, every origin would repeat its ancestors' terms).
fn poses(g: &mut Graph, bodies: &Bodies, local: &Local) -> (Vec<M3>, Vec<V3>) {
    let (zero, one) = (g.int(0), g.int(1));
    let identity: M3 = std::array::from_fn(|i| std::array::from_fn(|k| if i == k { one } else { zero }));
    let (mut rotation, mut origin) = (vec![identity], vec![[zero; 3]]);
    for (k, j) in bodies.joints.iter().enumerate() {
        let along = apply(g, &rotation[j.parent], &local.offset[k]);
        let o = origin[j.parent];
        origin.push(std::array::from_fn(|i| g.add_kept([o[i], along[i]])));
        rotation.push(matmul(g, &rotation[j.parent], &local.axes[k]));
    }
    (rotation, origin)
}

/// The sum of twists (or wrenches) as a running total, each component kept.
fn total(g: &mut Graph, terms: &[Spatial]) -> Spatial {
    let part = |g: &mut Graph, f: &dyn Fn(&Spatial) -> V3| -> V3 {
        std::array::from_fn(|i| g.add_kept(terms.iter().map(|t| f(t)[i])))
    };
    Spatial { angular: part(g, &|t| t.angular), linear: part(g, &|t| t.linear) }
}

/// A body's [`Sums`] alone (`inertia` in the fixed frame; none: a massless body, all zero).
fn body_sums(g: &mut Graph, inertia: Option<SpatialInertia>, v: &Spatial, a: &Spatial) -> Sums {
    let zero = g.int(0);
    let Some(y) = inertia else {
        let inertia = SpatialInertia { mass: zero, moment: [zero; 3], about_origin: [[zero; 3]; 3] };
        return Sums { inertia, d: [[zero; 3]; 3], h_linear: [zero; 3], wrench: Spatial::zero(g) };
    };
    let h = y.times(g, v);
    let (ya, vh) = (y.times(g, a), v.cross_force(g, &h));
    let wrench = ya.add(g, &vh);
    // D = P + P^T + 2 (v·c) 1 - c v^T - v c^T - [h_ang]×, P = [ω]× I_O (column by column).
    let (w, lin, c) = (&v.angular, &v.linear, &y.moment);
    let columns: [V3; 3] = std::array::from_fn(|k| {
        let column = [y.about_origin[0][k], y.about_origin[1][k], y.about_origin[2][k]];
        cross(g, w, &column)
    });
    let vc = dot(g, lin, c);
    let two_vc = g.double(vc);
    let skew = skew(g, &h.angular);
    let d = std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let (cv, vc) = (g.mul([c[i], lin[k]]), g.mul([lin[i], c[k]]));
            let mut terms = vec![columns[k][i], columns[i][k], g.neg(cv), g.neg(vc), g.neg(skew[i][k])];
            if i == k {
                terms.push(two_vc);
            }
            g.add(terms)
        })
    });
    Sums { inertia: y, d, h_linear: h.linear, wrench }
}

/// `[x]×`, the matrix of `x × ·`.
fn skew(g: &mut Graph, x: &V3) -> M3 {
    let (zero, minus) = (g.int(0), x.map(|e| g.neg(e)));
    [[zero, minus[2], x[1]], [x[2], zero, minus[0]], [minus[1], x[0], zero]]
}

/// Two subtrees' sums, each entry a running total up the tree (kept).
fn add_sums(g: &mut Graph, a: &Sums, b: &Sums) -> Sums {
    let mut sum = |x: NodeId, y: NodeId| g.add_kept([x, y]);
    let (ia, ib) = (&a.inertia, &b.inertia);
    let inertia = SpatialInertia {
        mass: sum(ia.mass, ib.mass),
        moment: std::array::from_fn(|i| sum(ia.moment[i], ib.moment[i])),
        about_origin: std::array::from_fn(|i| {
            std::array::from_fn(|k| sum(ia.about_origin[i][k], ib.about_origin[i][k]))
        }),
    };
    let d = std::array::from_fn(|i| std::array::from_fn(|k| sum(a.d[i][k], b.d[i][k])));
    let h_linear = std::array::from_fn(|i| sum(a.h_linear[i], b.h_linear[i]));
    let wrench = total(g, &[a.wrench, b.wrench]);
    Sums { inertia, d, h_linear, wrench }
}

/// `Ẏ m` of a subtree's sums: `(D ω', -2 Σh_lin × ω')`.
fn y_dot(g: &mut Graph, s: &Sums, m: &Spatial) -> Spatial {
    let angular = apply(g, &s.d, &m.angular);
    let hw = cross(g, &s.h_linear, &m.angular);
    let linear = hw.map(|x| {
        let minus = g.neg(x);
        g.double(minus)
    });
    Spatial { angular, linear }
}

/// A column's quantities (module doc) from the twist `vp` and acceleration `ap` of the body
/// its joint is mounted on (`vp` none at the ground or the world), its joint's child's twist
/// `v`, and its subtree's sums.
fn keep(g: &mut Graph, j: &Spatial, vp: Option<Spatial>, ap: &Spatial, v: &Spatial, s: &Sums) -> Kept {
    let dv_dq = match vp {
        Some(vp) => vp.cross_motion(g, j),
        None => Spatial::zero(g),
    };
    let mut da_dq = ap.cross_motion(g, j);
    if let Some(vp) = vp {
        let twice = vp.cross_motion(g, &dv_dq);
        da_dq = da_dq.add(g, &twice);
    }
    let vj = v.cross_motion(g, j);
    let da_du = vj.add(g, &dv_dq);
    let df_da = s.inertia.times(g, j);
    // (Ẏ^c)^T J = D^T J_ang + 2 Σh_lin × J_lin.
    let dt: M3 = std::array::from_fn(|i| std::array::from_fn(|k| s.d[k][i]));
    let (dtj, hj) = (apply(g, &dt, &j.angular), cross(g, &s.h_linear, &j.linear));
    let hj2 = hj.map(|x| g.double(x));
    let yt_j = add3(g, &dtj, &hj2);
    let (yv, ya) = (y_dot(g, s, &dv_dq), s.inertia.times(g, &da_dq));
    let df_dq = yv.add(g, &ya);
    let carried = j.cross_force(g, &s.wrench);
    let df_dq_carried = df_dq.add(g, &carried);
    let (yj, yadu) = (y_dot(g, s, j), s.inertia.times(g, &da_du));
    let df_du = yj.add(g, &yadu);
    Kept { dv_dq, da_dq, da_du, df_da, yt_j, df_dq, df_dq_carried, df_du }
}
