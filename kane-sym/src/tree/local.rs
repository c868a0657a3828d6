//! What the recursions know of each joint and body, in the bodies' own axes: each joint's
//! place in its parent (`M_pj Rot(q)` and the child's origin), its motion subspace `S`, each
//! body's inertia about its origin (the file's numbers folded in, or named parameters), and a
//! free root's pose in the world. Built once on the graph; the algorithms (`rnea.rs`,
//! `crba.rs`, `kinematics.rs`) read it.

use super::bodies::{Bodies, Joint};
use super::mass::{MassProperties, Matrix, Vector, apply as apply_exact, dot};
use super::model::{JointType, coordinate_name};
use super::spatial::{M3, Spatial, SpatialInertia, V3, add3, scale3};
use crate::error::Result;
use crate::exact::Exact;
use kane_codegen::{Func, Graph, NodeId};

/// What the recursion knows of each joint and body, in the bodies' own axes: graph nodes, or
/// their numbers at a state ([`Local::map`]).
pub(crate) struct Local<T = NodeId> {
    /// Joint `k`'s child axes in its parent body's (`M_pj Rot(q)`) and the child's origin there.
    pub(crate) axes: Vec<M3<T>>,
    pub(crate) offset: Vec<V3<T>>,
    /// `S_k` of joint `k` in its child's axes: `(a, 0)` for a revolute joint, `(0, a)` for a
    /// prismatic one, `(e_i, 0)` for step `i` of a spherical one.
    pub(crate) subspace: Vec<Spatial<T>>,
    /// Body `b`'s inertia about its origin in its axes (none for a massless body or the ground).
    pub(crate) inertia: Vec<Option<SpatialInertia<T>>>,
    /// A free base's axes and origin in the world, from its coordinates.
    pub(crate) root: Option<(M3<T>, V3<T>)>,
}

impl<T: Copy> Local<T> {
    /// The same quantities with every scalar replaced by `f` of it, in one fixed order (so a
    /// first pass can collect the nodes and a second hand out their values).
    pub(crate) fn map<U: Copy>(&self, f: &mut impl FnMut(T) -> U) -> Local<U> {
        let axes = self.axes.iter().map(|m| m.map(|row| row.map(&mut *f))).collect();
        let offset = self.offset.iter().map(|v| v.map(&mut *f)).collect();
        let subspace = self
            .subspace
            .iter()
            .map(|s| Spatial { angular: s.angular.map(&mut *f), linear: s.linear.map(&mut *f) })
            .collect();
        let inertia = self
            .inertia
            .iter()
            .map(|i| {
                i.map(|i| SpatialInertia {
                    mass: f(i.mass),
                    moment: i.moment.map(&mut *f),
                    about_origin: i.about_origin.map(|row| row.map(&mut *f)),
                })
            })
            .collect();
        let root = self.root.map(|(m, r)| (m.map(|row| row.map(&mut *f)), r.map(&mut *f)));
        Local { axes, offset, subspace, inertia, root }
    }
}

/// The free base's coordinates (position, then the unit quaternion `x y z w`), speeds (the
/// origin's velocity, then the angular velocity, both in the base's axes) and inputs (the
/// force at the origin, then the torque, in the base's axes), in order: one list for the
/// dense form and the recursive one.
pub(crate) const BASE_COORDINATES: [&str; 7] =
    ["base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw"];
pub(crate) const BASE_SPEEDS: [&str; 6] = ["base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"];
pub(crate) const BASE_INPUTS: [&str; 6] = ["base_fx", "base_fy", "base_fz", "base_mx", "base_my", "base_mz"];

/// The number of base speeds (six for a free base) and base coordinates (seven).
pub(crate) fn base_sizes(bodies: &Bodies) -> (usize, usize) {
    if bodies.floating { (6, 7) } else { (0, 0) }
}

pub(crate) fn vector(g: &mut Graph, v: &Vector) -> Result<V3> {
    Ok([v[0].node(g)?, v[1].node(g)?, v[2].node(g)?])
}

pub(crate) fn matrix(g: &mut Graph, m: &Matrix) -> Result<M3> {
    Ok([vector(g, &m[0])?, vector(g, &m[1])?, vector(g, &m[2])?])
}

/// `Σ_i k_i x_i` over the nonzero constants `k_i`.
fn combination(g: &mut Graph, terms: &[(Exact, NodeId)]) -> Result<NodeId> {
    let mut parts = Vec::with_capacity(terms.len());
    for (k, x) in terms.iter().filter(|(k, _)| !k.is_zero()) {
        let k = k.node(g)?;
        parts.push(g.mul([k, *x]));
    }
    Ok(g.add(parts))
}

/// Joint `j`'s child axes in its parent body's (`q`: the joints' coordinates): `R_pj Rot(axis,
/// q)` with `Rot = a a^T + cos q (1 - a a^T) + sin q [a]x` for a revolute joint (each entry
/// one combination of `1`, `cos q`, `sin q` with exact coefficients), `R_pj` for a prismatic
/// one, `R_pj R(Q)` for a spherical joint's first step and the identity for its others.
fn child_axes(g: &mut Graph, j: &Joint, q: &[NodeId]) -> Result<M3> {
    let one = g.int(1);
    match j.kind {
        JointType::Revolute => {}
        JointType::Spherical if !j.continues() => return turned(g, &j.rotation, &q[j.q_at..j.q_at + 4]),
        _ => return matrix(g, &j.rotation),
    }
    let q = q[j.q_at];
    let (c, s) = (g.call(Func::Cos, q), g.call(Func::Sin, q));
    let a = &j.axis;
    let delta = |i: usize, k: usize| Exact::int(i64::from(i == k));
    let skew = |i: usize, k: usize| -> Exact {
        // [a]x_ik = -ε_ikl a_l.
        match (i, k) {
            (0, 1) => -&a[2],
            (0, 2) => a[1].clone(),
            (1, 0) => a[2].clone(),
            (1, 2) => -&a[0],
            (2, 0) => -&a[1],
            (2, 1) => a[0].clone(),
            _ => Exact::zero(),
        }
    };
    let r = &j.rotation;
    let mut m = [[one; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            let coeff =
                |f: &dyn Fn(usize, usize) -> Exact| (0..3).fold(Exact::zero(), |acc, l| acc + &r[i][l] * &f(l, k));
            let fixed = coeff(&|l, k| &a[l] * &a[k]);
            let cosine = coeff(&|l, k| delta(l, k) - &a[l] * &a[k]);
            let sine = coeff(&skew);
            *entry = combination(g, &[(fixed, one), (cosine, c), (sine, s)])?;
        }
    }
    Ok(m)
}

/// A spherical joint's child axes in its parent body's: `R_pj R(Q)`, the quaternion `Q`
/// the four coordinates from `q[j.q_at]`, each entry one combination of `R(Q)`'s with exact
/// coefficients.
fn turned(g: &mut Graph, r: &Matrix, q: &[NodeId]) -> Result<M3> {
    let rq = super::quaternion::rotation(g, q);
    let mut m = rq;
    for (i, row) in m.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            let terms: Vec<(Exact, NodeId)> = (0..3).map(|l| (r[i][l].clone(), rq[l][k])).collect();
            *entry = combination(g, &terms)?;
        }
    }
    Ok(m)
}

/// Every joint's place and motion and every body's inertia, in the bodies' own axes.
pub(crate) fn local(g: &mut Graph, bodies: &Bodies, q: &[NodeId], parameters: &[NodeId]) -> Result<Local> {
    let zero = g.int(0);
    let (_, nq_base) = base_sizes(bodies);
    let root = bodies.floating.then(|| {
        let (p, quaternion) = (&q[..3], &q[3..7]);
        (super::quaternion::rotation(g, quaternion), [p[0], p[1], p[2]])
    });
    let q = &q[nq_base..];
    let mut local = Local { axes: vec![], offset: vec![], subspace: vec![], inertia: vec![], root };
    for j in &bodies.joints {
        let axis = vector(g, &j.axis)?;
        let mut offset = vector(g, &j.offset)?;
        let subspace = match j.kind {
            JointType::Revolute | JointType::Spherical => Spatial { angular: axis, linear: [zero; 3] },
            _ => {
                let along = vector(g, &apply_exact(&j.rotation, &j.axis))?;
                let slide = scale3(g, q[j.q_at], &along);
                offset = add3(g, &offset, &slide);
                Spatial { angular: [zero; 3], linear: axis }
            }
        };
        local.axes.push(child_axes(g, j, q)?);
        local.offset.push(offset);
        local.subspace.push(subspace);
    }
    if parameters.is_empty() {
        for (b, props) in bodies.mass.iter().enumerate() {
            let moving = (b > 0 || bodies.floating) && !props.mass.is_zero();
            local.inertia.push(if moving { Some(body_inertia(g, props)?) } else { None });
        }
    } else {
        local.inertia = named_inertias(g, bodies, parameters)?;
        if !bodies.floating {
            local.inertia[0] = None;
        }
    }
    Ok(local)
}

/// Mass, first moment `h = m c` and the inertia about the origin `I_O = I_c + m (|c|^2 1 -
/// c c^T)` of `props`, exactly.
pub(crate) fn about_origin(props: &MassProperties) -> (Exact, Vector, Matrix) {
    let (m, c) = (&props.mass, &props.center);
    let c2 = dot(c, c);
    let about: Matrix = std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let shift = if i == k { &c2 - &c[i] * &c[k] } else { -(&c[i] * &c[k]) };
            &props.inertia[i][k] + m * &shift
        })
    });
    (m.clone(), c.clone().map(|x| m * &x), about)
}

/// A body's inertia about its origin in its axes, the file's numbers folded in.
fn body_inertia(g: &mut Graph, props: &MassProperties) -> Result<SpatialInertia> {
    let (m, moment, about) = about_origin(props);
    Ok(SpatialInertia { mass: m.node(g)?, moment: vector(g, &moment)?, about_origin: matrix(g, &about)? })
}

/// The ten inertial parameters of every massive link that moves, in the frames' order.
pub(crate) fn parameter_names(bodies: &Bodies) -> Vec<String> {
    let suffixes = ["m", "mcx", "mcy", "mcz", "ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
    let links = bodies.link_masses.iter().map(|(l, _)| coordinate_name(&bodies.links[*l].0));
    links.flat_map(|link| suffixes.map(|x| format!("{link}_{x}"))).collect()
}

/// Every body's inertia over the named parameters: each named link's ten, carried from its
/// axes into its body's and summed, with the numbers of the body's other links.
fn named_inertias(g: &mut Graph, bodies: &Bodies, parameters: &[NodeId]) -> Result<Vec<Option<SpatialInertia>>> {
    let mut out: Vec<Option<SpatialInertia>> = Vec::with_capacity(bodies.folded.len());
    for (b, props) in bodies.folded.iter().enumerate() {
        let moving = (b > 0 || bodies.floating) && !props.mass.is_zero();
        out.push(if moving { Some(body_inertia(g, props)?) } else { None });
    }
    for (k, (l, _)) in bodies.link_masses.iter().enumerate() {
        let p = &parameters[10 * k..10 * k + 10];
        let about = [[p[4], p[5], p[6]], [p[5], p[7], p[8]], [p[6], p[8], p[9]]];
        let own = SpatialInertia { mass: p[0], moment: [p[1], p[2], p[3]], about_origin: about };
        let (_, body, r, offset) = &bodies.links[*l];
        let (r, offset) = (matrix(g, r)?, vector(g, offset)?);
        let moved = own.to_parent(g, &r, &offset);
        out[*body] = Some(match out[*body] {
            Some(sum) => sum.add(g, &moved),
            None => moved,
        });
    }
    Ok(out)
}
