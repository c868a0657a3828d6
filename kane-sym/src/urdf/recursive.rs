//! Kane's equations of a robot's tree, summed by subtree: the order-n form.
//!
//! Kane's generalized inertia and active forces are sums over the bodies of partial
//! velocities dotted with each body's forces, `F_r + F*_r = Σ_k (v_k,r · R_k + ω_k,r · T_k)`.
//! In a tree the partial velocities of joint `r` are one twist for every body beyond the
//! joint, its motion subspace `S_r` (its axis, at its place), and zero for every other body.
//! So each sum over bodies is `S_r` paired with one wrench, the sum of the wrenches of joint
//! `r`'s subtree, and those sums are built once, from the leaves to the root:
//!
//! - `bias_r = S_r · W_r` and `inverse_dynamics_r = S_r · W_r` with `W_r = Σ_{k ⊒ r} f_k`,
//!   `f_k = I_k A_k + V_k ×* I_k V_k` the rate of body `k`'s momentum (gravity enters as the
//!   root's acceleration `-g`), at `u' = 0` for the bias, `u = 0` too for gravity;
//! - `M_rs = S_r · (I^c_s S_s)` for `r` on the path from the root to `s`, with `I^c_s` the
//!   inertia of `s`'s subtree, zero for joints on different branches.
//!
//! These are the same equations as the dense form (`M = Q`, `bias = L - F(w = 0)`), with the
//! sums grouped. Each body's quantities are in its own axes about its own origin
//! ([`spatial`](super::spatial)): there its inertia, its joint's axis `S` and its place in the
//! parent are the file's constants, sparse where the file is (an axis along `z`, a right-angle
//! `rpy`), so a pairing with `S` is one product and a transform to the parent costs only the
//! nonzero entries of `M_pj Rot(q)`. Twists go down the tree, wrenches and composite inertias
//! come up it. The quantities are built on the code generator's graph directly (the file's
//! numbers as exact constants): no symbolic expansion, and each body costs a bounded number
//! of operations, which is what makes large trees cheap. World poses are formed only for the
//! kinematic functions and the potential energy.
//! `u'` is the generated LDLᵀ solve of `M u' = w - bias`.

use super::mass::{MassProperties, Matrix, apply as apply_atoms, rpy_matrix};
use super::parse::JointKind;
use super::spatial::{Inertia, M3, Spatial, V3, add3, apply, dot, matmul, scale3};
use super::{Builder, valid_name};
use crate::error::Result;
use crate::frame::{identity, matmul as matmul_atoms};
use crate::joint_space::{JointSpace, Quantity};
use kane_codegen::{Accelerations, Equations, Func, Graph, NodeId, Output, Var, VarKind};
use symbolica::atom::{Atom, AtomCore};

/// A movable joint as the recursion needs it: where it sits in its parent body, how it moves.
struct Joint {
    name: String,
    kind: JointKind,
    /// The body it is mounted on (0: the ground).
    parent: usize,
    /// The joint frame's axes and origin in the parent body's axes.
    rotation: Matrix,
    offset: [Atom; 3],
    /// Its unit axis, in the joint frame.
    axis: [Atom; 3],
    damping: Option<Atom>,
}

/// The tree as bodies: movable joint `k` carries body `k + 1`; body 0 is the ground.
struct Bodies {
    joints: Vec<Joint>,
    mass: Vec<MassProperties>,
    /// Every link in the frames' order (root, then depth-first): its body and its pose in it.
    links: Vec<(String, usize, Matrix, [Atom; 3])>,
}

/// What the recursion knows of each joint and body, in the bodies' own axes.
struct Local {
    /// Joint `k`'s child axes in its parent body's (`M_pj Rot(q)`) and the child's origin there.
    axes: Vec<M3>,
    offset: Vec<V3>,
    /// `S_k` of joint `k` in its child's axes: `(a, 0)` for a revolute joint, `(0, a)` for a
    /// prismatic one.
    subspace: Vec<Spatial>,
    /// Body `b`'s inertia about its origin in its axes (none for a massless body).
    inertia: Vec<Option<Inertia>>,
}

impl Builder<'_> {
    /// The robot's bodies, joints and links, welded links merged into their bodies.
    fn bodies(&self) -> Result<Bodies> {
        let d = self.description;
        let zero = || [Atom::num(0), Atom::num(0), Atom::num(0)];
        let mut at: Vec<Option<(usize, Matrix, [Atom; 3])>> = vec![None; d.links.len()];
        at[self.tree.root] = Some((0, identity(), zero()));
        let mut joints = Vec::new();
        for &j in &self.tree.order {
            let joint = &d.joints[j];
            let (body, r, p) = at[joint.parent].clone().expect("parents are placed first");
            let moved = apply_atoms(&r, &joint.origin.xyz.clone().map(|v| v.exact));
            let rotation = matmul_atoms(&r, &rpy_matrix(&joint.origin.rpy));
            let offset: [Atom; 3] = std::array::from_fn(|i| (&p[i] + &moved[i]).expand());
            if joint.kind == JointKind::Fixed {
                at[joint.child] = Some((body, rotation, offset));
                continue;
            }
            let axis = self.unit_axis(&joint.axis, &format!("joint `{}`", joint.name))?;
            let damping = if self.damping { joint.damping.as_ref().map(|v| v.exact.clone()) } else { None };
            let name = valid_name(&joint.name);
            joints.push(Joint { name, kind: joint.kind, parent: body, rotation, offset, axis, damping });
            at[joint.child] = Some((joints.len(), identity(), zero()));
        }
        let mut mass = vec![MassProperties::none(); joints.len() + 1];
        let links = std::iter::once(self.tree.root).chain(self.tree.order.iter().map(|&j| d.joints[j].child));
        let mut placed = Vec::new();
        for l in links {
            let (body, r, p) = at[l].clone().expect("every link is placed");
            if let Some(inertial) = &d.links[l].inertial {
                mass[body] = mass[body].merged(&MassProperties::of(inertial).moved(&r, &p));
            }
            placed.push((d.links[l].name.clone(), body, r, p));
        }
        Ok(Bodies { joints, mass, links: placed })
    }

    /// The robot's joint-space functions (those `wanted`), `u'` and, on request, the
    /// energies, by the recursion of the module's documentation.
    pub(super) fn recursive(
        &self,
        name: &str,
        wanted: JointSpace,
        energy: bool,
        linearization: bool,
    ) -> Result<Equations> {
        self.check_inertials()?;
        self.check_moves_mass()?;
        self.movable_names()?;
        let bodies = self.bodies()?;
        let mut g = Graph::new();
        let vars = declare(&mut g, &bodies.joints);
        let kin = local(&mut g, &bodies, &vars.q)?;
        let n = bodies.joints.len();
        let zero = vec![g.int(0); n];
        let bias = rnea(&mut g, &bodies, &kin, &vars.u, &zero)?;
        let mass_matrix = mass_matrix(&mut g, &bodies, &kin);
        let rhs: Vec<NodeId> = (0..n)
            .map(|k| {
                let minus_bias = g.neg(bias[k]);
                g.add([vars.w[k], minus_bias])
            })
            .collect();
        let inputs = vars.inputs.clone();
        let dynamics = crate::joint_space::dynamics(wanted, &vars.speeds, &inputs, |function| {
            Ok(match function {
                Quantity::MassMatrix => mass_matrix.clone(),
                Quantity::Bias => bias.clone(),
                Quantity::Gravity => rnea(&mut g, &bodies, &kin, &zero, &zero)?,
                Quantity::InverseDynamics => rnea(&mut g, &bodies, &kin, &vars.u, &vars.u_dot)?,
            })
        })?;
        let mut outputs: Vec<Output> = dynamics.iter().map(|e| crate::lower::output(&mut g, e, &vars.u, n)).collect();
        let frames: Vec<String> = bodies.links.iter().map(|l| l.0.clone()).collect();
        if wanted.kinematics() {
            let (rotation, origin) = world(&mut g, &bodies, &kin);
            let poses = poses(&mut g, &bodies, &rotation, &origin)?;
            for e in crate::joint_space::kinematics(wanted, &frames, &vars.speeds, poses) {
                outputs.push(crate::lower::output(&mut g, &e, &vars.u, n));
            }
        }
        let energy = if energy { Some(energies(&mut g, &bodies, &kin, &vars.u)) } else { None };
        Ok(Equations {
            name: name.into(),
            title: format!("{} (from URDF, recursive)", self.description.name),
            coordinates: vars.coordinates,
            n_independent: n,
            speeds: vars.speeds,
            parameters: vec![],
            inputs: vars.inputs,
            graph: g,
            q_dot: vars.u.clone(),
            u_dot: Accelerations::Linear { t: mass_matrix, rhs },
            u_dot_corrected: None,
            constraint_forces: None,
            constraint_matrix: vec![],
            constraint_offset: vec![],
            intermediates: vec![],
            patterns: vec![],
            residual_position: vec![],
            residual_velocity: vec![],
            linearization: linearization.then(Vec::new),
            energy,
            unit_norm: vec![],
            frames: if wanted.kinematics() { frames } else { vec![] },
            outputs,
        })
    }
}

/// The model's variables, named and in order.
struct Vars {
    coordinates: Vec<String>,
    speeds: Vec<String>,
    inputs: Vec<String>,
    q: Vec<NodeId>,
    u: Vec<NodeId>,
    u_dot: Vec<NodeId>,
    w: Vec<NodeId>,
}

fn declare(g: &mut Graph, joints: &[Joint]) -> Vars {
    g.name_var(Var { kind: VarKind::Time, index: 0 }, "t");
    let mut vars =
        Vars { coordinates: vec![], speeds: vec![], inputs: vec![], q: vec![], u: vec![], u_dot: vec![], w: vec![] };
    for (k, j) in joints.iter().enumerate() {
        let (speed, input) = (format!("u_{}", j.name), format!("tau_{}", j.name));
        let named = |g: &mut Graph, kind: VarKind, name: &str| {
            let v = Var { kind, index: k };
            g.name_var(v, name);
            g.var(v)
        };
        vars.q.push(named(g, VarKind::Coordinate, &j.name));
        vars.u.push(named(g, VarKind::Speed, &speed));
        vars.u_dot.push(named(g, VarKind::Acceleration, &format!("{speed}_dot")));
        vars.w.push(named(g, VarKind::Input, &input));
        vars.coordinates.push(j.name.clone());
        vars.speeds.push(speed);
        vars.inputs.push(input);
    }
    vars
}

/// An exact constant of the file as a node (its `f64` when it is not a small rational).
fn constant(g: &mut Graph, a: &Atom) -> Result<NodeId> {
    crate::lower::constant(g, a)
}

fn vector(g: &mut Graph, v: &[Atom; 3]) -> Result<V3> {
    Ok([constant(g, &v[0])?, constant(g, &v[1])?, constant(g, &v[2])?])
}

fn matrix(g: &mut Graph, m: &Matrix) -> Result<M3> {
    Ok([vector(g, &m[0])?, vector(g, &m[1])?, vector(g, &m[2])?])
}

/// `Σ_i k_i x_i` over the nonzero constants `k_i`.
fn combination(g: &mut Graph, terms: &[(Atom, NodeId)]) -> Result<NodeId> {
    let mut parts = Vec::with_capacity(terms.len());
    for (k, x) in terms.iter().filter(|(k, _)| !k.is_zero()) {
        let k = constant(g, k)?;
        parts.push(g.mul([k, *x]));
    }
    Ok(g.add(parts))
}

/// Joint `j`'s child axes in its parent body's: `R_pj Rot(axis, q)` with `Rot = a a^T +
/// cos q (1 - a a^T) + sin q [a]x` for a revolute joint (each entry one combination of `1`,
/// `cos q`, `sin q` with exact coefficients), `R_pj` for a prismatic one.
fn child_axes(g: &mut Graph, j: &Joint, q: NodeId) -> Result<M3> {
    let one = g.int(1);
    if j.kind != JointKind::Revolute {
        return matrix(g, &j.rotation);
    }
    let (c, s) = (g.call(Func::Cos, q), g.call(Func::Sin, q));
    let a = &j.axis;
    let delta = |i: usize, k: usize| Atom::num(i64::from(i == k));
    let skew = |i: usize, k: usize| -> Atom {
        // [a]x_ik = -ε_ikl a_l.
        match (i, k) {
            (0, 1) => -&a[2],
            (0, 2) => a[1].clone(),
            (1, 0) => a[2].clone(),
            (1, 2) => -&a[0],
            (2, 0) => -&a[1],
            (2, 1) => a[0].clone(),
            _ => Atom::num(0),
        }
    };
    let r = &j.rotation;
    let mut m = [[one; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            let coeff = |f: &dyn Fn(usize, usize) -> Atom| {
                (0..3).fold(Atom::num(0), |acc, l| acc + &r[i][l] * &f(l, k)).expand()
            };
            let fixed = coeff(&|l, k| &a[l] * &a[k]);
            let cosine = coeff(&|l, k| delta(l, k) - &a[l] * &a[k]);
            let sine = coeff(&skew);
            *entry = combination(g, &[(fixed, one), (cosine, c), (sine, s)])?;
        }
    }
    Ok(m)
}

/// Every joint's place and motion and every body's inertia, in the bodies' own axes.
fn local(g: &mut Graph, bodies: &Bodies, q: &[NodeId]) -> Result<Local> {
    let zero = g.int(0);
    let mut local = Local { axes: vec![], offset: vec![], subspace: vec![], inertia: vec![] };
    for (k, j) in bodies.joints.iter().enumerate() {
        let axis = vector(g, &j.axis)?;
        let mut offset = vector(g, &j.offset)?;
        let subspace = match j.kind {
            JointKind::Revolute => Spatial { angular: axis, linear: [zero; 3] },
            _ => {
                let along = vector(g, &apply_atoms(&j.rotation, &j.axis).map(|x| x.expand()))?;
                let slide = scale3(g, q[k], &along);
                offset = add3(g, &offset, &slide);
                Spatial { angular: [zero; 3], linear: axis }
            }
        };
        local.axes.push(child_axes(g, j, q[k])?);
        local.offset.push(offset);
        local.subspace.push(subspace);
    }
    for (b, props) in bodies.mass.iter().enumerate() {
        let moving = b > 0 && !props.mass.is_zero();
        local.inertia.push(if moving { Some(body_inertia(g, props)?) } else { None });
    }
    Ok(local)
}

/// A body's inertia about its origin in its axes, exactly: `h = m c`,
/// `I_O = I_c + m (|c|^2 1 - c c^T)`.
fn body_inertia(g: &mut Graph, props: &MassProperties) -> Result<Inertia> {
    let (m, c) = (&props.mass, &props.center);
    let c2 = (&c[0] * &c[0] + &c[1] * &c[1] + &c[2] * &c[2]).expand();
    let about: Matrix = std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let shift = if i == k { &c2 - &c[i] * &c[k] } else { -(&c[i] * &c[k]) };
            (&props.inertia[i][k] + m * &shift).expand()
        })
    });
    let moment = c.clone().map(|x| (m * &x).expand());
    Ok(Inertia { mass: constant(g, m)?, moment: vector(g, &moment)?, about_origin: matrix(g, &about)? })
}

/// Every body's axes and origin in the world (the root's are the world's).
fn world(g: &mut Graph, bodies: &Bodies, local: &Local) -> (Vec<M3>, Vec<V3>) {
    let (zero, one) = (g.int(0), g.int(1));
    let identity: M3 = std::array::from_fn(|i| std::array::from_fn(|k| if i == k { one } else { zero }));
    let (mut rotation, mut origin) = (vec![identity], vec![[zero; 3]]);
    for (k, j) in bodies.joints.iter().enumerate() {
        let (rp, op) = (rotation[j.parent], origin[j.parent]);
        let along = apply(g, &rp, &local.offset[k]);
        origin.push(add3(g, &op, &along));
        rotation.push(matmul(g, &rp, &local.axes[k]));
    }
    (rotation, origin)
}

/// `S_k · W_k` per joint: the recursive Newton–Euler sums at speeds `u` and accelerations
/// `u_dot` (gravity as the root's acceleration), plus each joint's damping `d u`.
fn rnea(g: &mut Graph, bodies: &Bodies, local: &Local, u: &[NodeId], u_dot: &[NodeId]) -> Result<Vec<NodeId>> {
    let n = bodies.joints.len();
    let zero = g.int(0);
    let up = g.num(kane_codegen::Rational::new(981, 100).expect("a rational"));
    let mut velocity = vec![Spatial::zero(g)];
    let mut acceleration = vec![Spatial { angular: [zero; 3], linear: [zero, zero, up] }];
    let mut wrench = vec![Spatial::zero(g); n + 1];
    for (k, j) in bodies.joints.iter().enumerate() {
        let (m, r, s) = (&local.axes[k], &local.offset[k], local.subspace[k]);
        let su = s.scale(g, u[k]);
        let v = velocity[j.parent].to_child(g, m, r).add(g, &su);
        let su_dot = s.scale(g, u_dot[k]);
        let rate = v.cross_motion(g, &su);
        let a = acceleration[j.parent].to_child(g, m, r).add(g, &su_dot).add(g, &rate);
        if let Some(inertia) = &local.inertia[k + 1] {
            let ia = inertia.times(g, &a);
            let h = inertia.times(g, &v);
            let vh = v.cross_force(g, &h);
            wrench[k + 1] = ia.add(g, &vh);
        }
        velocity.push(v);
        acceleration.push(a);
    }
    let mut out = vec![zero; n];
    for (k, j) in bodies.joints.iter().enumerate().rev() {
        let mut tau = local.subspace[k].pair(g, &wrench[k + 1]);
        if let Some(d) = &j.damping {
            let d = constant(g, d)?;
            let du = g.mul([d, u[k]]);
            tau = g.add([tau, du]);
        }
        out[k] = tau;
        let up = wrench[k + 1].to_parent(g, &local.axes[k], &local.offset[k]);
        wrench[j.parent] = wrench[j.parent].add(g, &up);
    }
    Ok(out)
}

/// `M` row-major: `M_rs = S_r · (I^c_s S_s)`, the wrench carried from `s`'s axes up to `r`'s,
/// for `r` an ancestor of `s` or `s` itself.
fn mass_matrix(g: &mut Graph, bodies: &Bodies, local: &Local) -> Vec<NodeId> {
    let n = bodies.joints.len();
    let zero = g.int(0);
    let mut composite: Vec<Option<Inertia>> = local.inertia.clone();
    for (k, j) in bodies.joints.iter().enumerate().rev() {
        if let Some(c) = composite[k + 1] {
            let up = c.to_parent(g, &local.axes[k], &local.offset[k]);
            composite[j.parent] = Some(match composite[j.parent] {
                Some(p) => p.add(g, &up),
                None => up,
            });
        }
    }
    let mut m = vec![zero; n * n];
    for s in 0..n {
        let Some(ic) = composite[s + 1] else { continue };
        let mut f = ic.times(g, &local.subspace[s]);
        m[s * n + s] = local.subspace[s].pair(g, &f);
        let mut j = s;
        while let Some(parent) = bodies.joints[j].parent.checked_sub(1) {
            f = f.to_parent(g, &local.axes[j], &local.offset[j]);
            let entry = local.subspace[parent].pair(g, &f);
            m[parent * n + s] = entry;
            m[s * n + parent] = entry;
            j = parent;
        }
    }
    m
}

/// `[T, V]`: `T = Σ V_k · I_k V_k / 2` (in each body's axes), `V = Σ g m_k z_k` (the centres'
/// heights in the world).
fn energies(g: &mut Graph, bodies: &Bodies, local: &Local, u: &[NodeId]) -> [NodeId; 2] {
    let mut velocity = vec![Spatial::zero(g)];
    for (k, j) in bodies.joints.iter().enumerate() {
        let su = local.subspace[k].scale(g, u[k]);
        let v = velocity[j.parent].to_child(g, &local.axes[k], &local.offset[k]).add(g, &su);
        velocity.push(v);
    }
    let (rotation, origin) = world(g, bodies, local);
    let half = g.num(kane_codegen::Rational::new(1, 2).expect("a rational"));
    let gravity = g.num(kane_codegen::Rational::new(981, 100).expect("a rational"));
    let (mut kinetic, mut potential) = (vec![], vec![]);
    for (b, inertia) in local.inertia.iter().enumerate() {
        let Some(i) = inertia else { continue };
        let h = i.times(g, &velocity[b]);
        let vh = velocity[b].pair(g, &h);
        kinetic.push(g.mul([half, vh]));
        // The first moment's height in the world: m o_z + (R h)_z.
        let rh = dot(g, &rotation[b][2], &i.moment);
        let mo = g.mul([i.mass, origin[b][2]]);
        let height = g.add([mo, rh]);
        potential.push(g.mul([gravity, height]));
    }
    [g.add(kinetic), g.add(potential)]
}

/// Every link's pose: its origin, then its rotation to the world, row-major (12 nodes).
fn poses(g: &mut Graph, bodies: &Bodies, rotation: &[M3], origin: &[V3]) -> Result<Vec<NodeId>> {
    let mut poses = Vec::with_capacity(12 * bodies.links.len());
    for (_, body, r, p) in &bodies.links {
        let (rb, ob) = (rotation[*body], origin[*body]);
        let p = vector(g, p)?;
        let along = apply(g, &rb, &p);
        poses.extend(add3(g, &ob, &along));
        let r = matrix(g, r)?;
        poses.extend(matmul(g, &rb, &r).into_iter().flatten());
    }
    Ok(poses)
}
