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
//! `u'` is `M u' = w - bias` solved on the graph by the tree's `L^T D L` factorization
//! ([`tree_solve`]), in closed form. A floating root adds the base's six speeds, its twist in
//! its own axes, first.

use super::mass::{MassProperties, Matrix, apply as apply_atoms, rpy_matrix};
use super::parse::JointKind;
use super::spatial::{Inertia, M3, Real, Ring, Spatial, V3, add3, apply, dot, matmul, scale3};
use super::{BASE_COORDINATES, BASE_INPUTS, BASE_SPEEDS, Builder, valid_name};
use crate::error::Result;
use crate::frame::{identity, matmul as matmul_atoms};
use crate::joint_space::{JointSpace, Quantity};
use crate::lower::constant;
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

/// The tree as bodies: movable joint `k` carries body `k + 1`; body 0 is the root link (the
/// ground, or the free base).
pub(super) struct Bodies {
    /// The root floats free: six base speeds come first.
    floating: bool,
    joints: Vec<Joint>,
    pub(super) mass: Vec<MassProperties>,
    /// Every link in the frames' order (root, then depth-first): its body and its pose in it.
    pub(super) links: Vec<(String, usize, Matrix, [Atom; 3])>,
    /// Every massive link that moves, its own mass properties (in its axes), by index into
    /// `links`: the unmerged inertial elements, for named inertial parameters.
    link_masses: Vec<(usize, MassProperties)>,
}

/// What the recursion knows of each joint and body, in the bodies' own axes: graph nodes, or
/// their numbers at a state ([`Local::map`]).
pub(super) struct Local<T = NodeId> {
    /// Joint `k`'s child axes in its parent body's (`M_pj Rot(q)`) and the child's origin there.
    axes: Vec<M3<T>>,
    offset: Vec<V3<T>>,
    /// `S_k` of joint `k` in its child's axes: `(a, 0)` for a revolute joint, `(0, a)` for a
    /// prismatic one.
    subspace: Vec<Spatial<T>>,
    /// Body `b`'s inertia about its origin in its axes (none for a massless body or the ground).
    inertia: Vec<Option<Inertia<T>>>,
    /// A free base's axes and origin in the world, from its coordinates.
    root: Option<(M3<T>, V3<T>)>,
}

impl<T: Copy> Local<T> {
    /// The same quantities with every scalar replaced by `f` of it, in one fixed order (so a
    /// first pass can collect the nodes and a second hand out their values).
    fn map<U: Copy>(&self, f: &mut impl FnMut(T) -> U) -> Local<U> {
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
                i.map(|i| Inertia {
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

impl Builder<'_> {
    /// The robot's bodies, joints and links, welded links merged into their bodies.
    pub(super) fn bodies(&self, floating: bool) -> Result<Bodies> {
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
        let (mut placed, mut link_masses) = (Vec::new(), Vec::new());
        for l in links {
            let (body, r, p) = at[l].clone().expect("every link is placed");
            if let Some(inertial) = &d.links[l].inertial {
                let own = MassProperties::of(inertial);
                mass[body] = mass[body].merged(&own.moved(&r, &p));
                // The ground's links do not move: their parameters would change nothing.
                if !own.mass.is_zero() && (body > 0 || floating) {
                    link_masses.push((placed.len(), own));
                }
            }
            placed.push((d.links[l].name.clone(), body, r, p));
        }
        Ok(Bodies { floating, joints, mass, links: placed, link_masses })
    }

    /// The file's values of [`parameter_names`], in order.
    pub(super) fn inertial_parameters(&self, floating: bool) -> Result<Vec<(String, f64)>> {
        let bodies = self.bodies(floating)?;
        let names = parameter_names(&bodies);
        let values = bodies.link_masses.iter().flat_map(|(_, props)| {
            let (m, moment, about) = about_origin(props);
            let [[xx, xy, xz], [_, yy, yz], [_, _, zz]] = about;
            [m, moment[0].clone(), moment[1].clone(), moment[2].clone(), xx, xy, xz, yy, yz, zz]
        });
        let (mut g, mut out) = (Graph::new(), Vec::with_capacity(names.len()));
        for (name, value) in names.into_iter().zip(values) {
            let id = constant(&mut g, &value)?;
            out.push((name, g.eval(&[id], &|_| 0.0)[0]));
        }
        Ok(out)
    }

    /// The robot's joint-space functions (those `wanted`), `u'` and, on request, the
    /// energies, by the recursion of the module's documentation.
    pub(super) fn recursive(
        &self,
        name: &str,
        wanted: JointSpace,
        energy: bool,
        linearization: bool,
        floating: bool,
        symbolic_inertia: bool,
    ) -> Result<Equations> {
        self.verdict(floating)?;
        let bodies = self.bodies(floating)?;
        let mut g = Graph::new();
        let parameters = if symbolic_inertia { parameter_names(&bodies) } else { vec![] };
        let vars = declare(&mut g, &bodies, &parameters);
        let kin = local(&mut g, &bodies, &vars)?;
        let n = vars.u.len();
        let zero = vec![g.int(0); n];
        let bias = rnea(&mut g, &bodies, &kin, &vars.u, &zero)?;
        let mass_matrix = mass_matrix(&mut g, &bodies, &kin);
        let rhs: Vec<NodeId> = (0..n)
            .map(|k| {
                let minus_bias = g.neg(bias[k]);
                g.add([vars.w[k], minus_bias])
            })
            .collect();
        let dynamics = crate::joint_space::dynamics(wanted, &vars.speeds, &vars.inputs, |function| {
            Ok(match function {
                Quantity::MassMatrix => mass_matrix.clone(),
                Quantity::Bias => bias.clone(),
                Quantity::Gravity => rnea(&mut g, &bodies, &kin, &zero, &zero)?,
                Quantity::InverseDynamics => rnea(&mut g, &bodies, &kin, &vars.u, &vars.u_dot)?,
            })
        })?;
        let u_dot = tree_solve(&mut g, &parents(&bodies), &mass_matrix, &rhs);
        let q_dot = q_dot(&mut g, &kin, &vars);
        let mut outputs: Vec<Output> = dynamics.iter().map(|e| crate::lower::output(&mut g, e, &q_dot, n)).collect();
        let frames: Vec<String> = bodies.links.iter().map(|l| l.0.clone()).collect();
        if wanted.kinematics() {
            let (rotation, origin) = world(&mut g, &bodies, &kin);
            let poses = poses(&mut g, &bodies, &rotation, &origin)?;
            for e in crate::joint_space::kinematics(wanted, &frames, &vars.speeds, poses) {
                outputs.push(crate::lower::output(&mut g, &e, &q_dot, n));
            }
        }
        let energy = if energy { Some(energies(&mut g, &bodies, &kin, &vars.u)) } else { None };
        let base = if floating { "floating base, recursive" } else { "recursive" };
        Ok(Equations {
            name: name.into(),
            title: format!("{} (from URDF, {base})", self.description.name),
            coordinates: vars.coordinates,
            n_independent: n,
            speeds: vars.speeds,
            parameters,
            inputs: vars.inputs,
            graph: g,
            q_dot,
            u_dot: Accelerations::Explicit(u_dot),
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
            unit_norm: if floating { vec![vec![3, 4, 5, 6]] } else { vec![] },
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
    parameters: Vec<NodeId>,
}

/// The free base's coordinates, speeds and inputs (the dense form's names), then each joint's.
fn declare(g: &mut Graph, bodies: &Bodies, parameters: &[String]) -> Vars {
    g.name_var(Var { kind: VarKind::Time, index: 0 }, "t");
    let mut vars = Vars {
        coordinates: vec![],
        speeds: vec![],
        inputs: vec![],
        q: vec![],
        u: vec![],
        u_dot: vec![],
        w: vec![],
        parameters: vec![],
    };
    let named = |g: &mut Graph, kind: VarKind, index: usize, name: &str| {
        let v = Var { kind, index };
        g.name_var(v, name);
        g.var(v)
    };
    let mut coordinates: Vec<String> = vec![];
    let mut speeds: Vec<(String, String)> = vec![];
    if bodies.floating {
        coordinates.extend(BASE_COORDINATES.map(String::from));
        speeds.extend(BASE_SPEEDS.into_iter().zip(BASE_INPUTS).map(|(u, w)| (u.to_string(), w.to_string())));
    }
    for j in &bodies.joints {
        coordinates.push(j.name.clone());
        speeds.push((format!("u_{}", j.name), format!("tau_{}", j.name)));
    }
    for (i, c) in coordinates.into_iter().enumerate() {
        vars.q.push(named(g, VarKind::Coordinate, i, &c));
        vars.coordinates.push(c);
    }
    for (i, p) in parameters.iter().enumerate() {
        vars.parameters.push(named(g, VarKind::Parameter, i, p));
    }
    for (k, (speed, input)) in speeds.into_iter().enumerate() {
        vars.u.push(named(g, VarKind::Speed, k, &speed));
        vars.u_dot.push(named(g, VarKind::Acceleration, k, &format!("{speed}_dot")));
        vars.w.push(named(g, VarKind::Input, k, &input));
        vars.speeds.push(speed);
        vars.inputs.push(input);
    }
    vars
}

/// What [`Builder::verdict`] evaluates: the tree's local quantities and gravity's forces on a
/// graph of their own (work by the number of bodies), and from them, at a state, the mass
/// matrix in `f64` by the same algebra the generated code is built with
/// ([`MassAndGravity::at`]: work by the bodies times their depth in arithmetic, where the
/// mass matrix's own graph would cost a node per operation).
pub(super) fn mass_and_gravity(bodies: Bodies) -> Result<MassAndGravity> {
    let mut graph = Graph::new();
    let vars = declare(&mut graph, &bodies, &[]);
    let local = local(&mut graph, &bodies, &vars)?;
    let n = vars.u.len();
    let zero = vec![graph.int(0); n];
    let gravity = rnea(&mut graph, &bodies, &local, &zero, &zero)?;
    let parents = parents(&bodies);
    Ok(MassAndGravity { graph, bodies, local, gravity, n, speeds: vars.speeds, parents })
}

/// The tree's quantities for [`Builder::verdict`] ([`mass_and_gravity`]).
pub(super) struct MassAndGravity {
    graph: Graph,
    bodies: Bodies,
    local: Local,
    gravity: Vec<NodeId>,
    /// The number of speeds.
    pub(super) n: usize,
    /// The speeds' names, in order.
    pub(super) speeds: Vec<String>,
    /// Each speed's parent in the tree.
    pub(super) parents: Vec<Option<usize>>,
}

impl MassAndGravity {
    /// `M` (row-major, `n × n`), then gravity's generalized forces, with the variables'
    /// values from `value`.
    pub(super) fn at(&self, value: &dyn Fn(Var) -> f64) -> Vec<f64> {
        let mut nodes = vec![];
        self.local.map(&mut |id| {
            nodes.push(id);
            0.0
        });
        nodes.extend(&self.gravity);
        let values = self.graph.eval(&nodes, value);
        let mut it = values.into_iter();
        let local = self.local.map(&mut |_| it.next().expect("one value per node"));
        let mut out = mass_matrix(&mut Real, &self.bodies, &local);
        out.extend(it);
        out
    }
}

/// The number of base speeds (six for a free base) and base coordinates (seven).
fn base_sizes(bodies: &Bodies) -> (usize, usize) {
    if bodies.floating { (6, 7) } else { (0, 0) }
}

/// The free base's rotation from its unit quaternion `(x, y, z, w)`.
fn quaternion_rotation(g: &mut Graph, q: &[NodeId]) -> M3 {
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
/// the quaternion's norm (the dense form's kinematics, "Floating base" in `mod.rs`).
fn q_dot(g: &mut Graph, local: &Local, vars: &Vars) -> Vec<NodeId> {
    let Some((r, _)) = &local.root else { return vars.u.clone() };
    let (u, q) = (&vars.u, &vars.q);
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
fn local(g: &mut Graph, bodies: &Bodies, vars: &Vars) -> Result<Local> {
    let zero = g.int(0);
    let (_, nq_base) = base_sizes(bodies);
    let root = bodies.floating.then(|| {
        let (p, quaternion) = (&vars.q[..3], &vars.q[3..7]);
        (quaternion_rotation(g, quaternion), [p[0], p[1], p[2]])
    });
    let q = &vars.q[nq_base..];
    let mut local = Local { axes: vec![], offset: vec![], subspace: vec![], inertia: vec![], root };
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
    if vars.parameters.is_empty() {
        for (b, props) in bodies.mass.iter().enumerate() {
            let moving = (b > 0 || bodies.floating) && !props.mass.is_zero();
            local.inertia.push(if moving { Some(body_inertia(g, props)?) } else { None });
        }
    } else {
        local.inertia = named_inertias(g, bodies, &vars.parameters)?;
        if !bodies.floating {
            local.inertia[0] = None;
        }
    }
    Ok(local)
}

/// Mass, first moment `h = m c` and the inertia about the origin `I_O = I_c + m (|c|^2 1 -
/// c c^T)` of `props`, exactly.
fn about_origin(props: &MassProperties) -> (Atom, [Atom; 3], Matrix) {
    let (m, c) = (&props.mass, &props.center);
    let c2 = (&c[0] * &c[0] + &c[1] * &c[1] + &c[2] * &c[2]).expand();
    let about: Matrix = std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let shift = if i == k { &c2 - &c[i] * &c[k] } else { -(&c[i] * &c[k]) };
            (&props.inertia[i][k] + m * &shift).expand()
        })
    });
    (m.clone(), c.clone().map(|x| (m * &x).expand()), about)
}

/// A body's inertia about its origin in its axes, the file's numbers folded in.
fn body_inertia(g: &mut Graph, props: &MassProperties) -> Result<Inertia> {
    let (m, moment, about) = about_origin(props);
    Ok(Inertia { mass: constant(g, &m)?, moment: vector(g, &moment)?, about_origin: matrix(g, &about)? })
}

/// The ten inertial parameters of every massive link that moves, in the frames' order.
fn parameter_names(bodies: &Bodies) -> Vec<String> {
    let suffixes = ["m", "mcx", "mcy", "mcz", "ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
    let links = bodies.link_masses.iter().map(|(l, _)| valid_name(&bodies.links[*l].0));
    links.flat_map(|link| suffixes.map(|x| format!("{link}_{x}"))).collect()
}

/// Every body's inertia over the named parameters: each massive link's ten, carried from its
/// axes into its body's and summed.
fn named_inertias(g: &mut Graph, bodies: &Bodies, parameters: &[NodeId]) -> Result<Vec<Option<Inertia>>> {
    let mut out: Vec<Option<Inertia>> = vec![None; bodies.mass.len()];
    for (k, (l, _)) in bodies.link_masses.iter().enumerate() {
        let p = &parameters[10 * k..10 * k + 10];
        let about = [[p[4], p[5], p[6]], [p[5], p[7], p[8]], [p[6], p[8], p[9]]];
        let own = Inertia { mass: p[0], moment: [p[1], p[2], p[3]], about_origin: about };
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

/// Every body's axes and origin in the world (the root's are the world's).
fn world(g: &mut Graph, bodies: &Bodies, local: &Local) -> (Vec<M3>, Vec<V3>) {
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

/// `S_k · W_k` per joint: the recursive Newton–Euler sums at speeds `u` and accelerations
/// `u_dot` (gravity as the root's acceleration), plus each joint's damping `d u`.
fn rnea(g: &mut Graph, bodies: &Bodies, local: &Local, u: &[NodeId], u_dot: &[NodeId]) -> Result<Vec<NodeId>> {
    let (nb, nj) = (base_sizes(bodies).0, bodies.joints.len());
    let (root_velocity, root_acceleration) = root_motion(g, local, u, u_dot);
    let (ju, jud) = (&u[nb..], &u_dot[nb..]);
    let mut velocity = vec![root_velocity];
    let mut acceleration = vec![root_acceleration];
    let mut wrench = vec![Spatial::zero(g); nj + 1];
    if let Some(inertia) = &local.inertia[0] {
        wrench[0] = momentum_rate(g, inertia, &root_velocity, &root_acceleration);
    }
    for (k, j) in bodies.joints.iter().enumerate() {
        let (m, r, s) = (&local.axes[k], &local.offset[k], local.subspace[k]);
        let su = s.scale(g, ju[k]);
        let v = velocity[j.parent].to_child(g, m, r).add(g, &su);
        let su_dot = s.scale(g, jud[k]);
        let rate = v.cross_motion(g, &su);
        let a = acceleration[j.parent].to_child(g, m, r).add(g, &su_dot).add(g, &rate);
        if let Some(inertia) = &local.inertia[k + 1] {
            wrench[k + 1] = momentum_rate(g, inertia, &v, &a);
        }
        velocity.push(v);
        acceleration.push(a);
    }
    let zero = g.int(0);
    let mut out = vec![zero; nb + nj];
    for (k, j) in bodies.joints.iter().enumerate().rev() {
        let mut tau = local.subspace[k].pair(g, &wrench[k + 1]);
        if let Some(d) = &j.damping {
            let d = constant(g, d)?;
            let du = g.mul([d, ju[k]]);
            tau = g.add([tau, du]);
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
fn momentum_rate(g: &mut Graph, inertia: &Inertia, v: &Spatial, a: &Spatial) -> Spatial {
    let ia = inertia.times(g, a);
    let h = inertia.times(g, v);
    let vh = v.cross_force(g, &h);
    ia.add(g, &vh)
}

/// The root's twist and acceleration in its axes: at rest on a fixed base (gravity as the
/// upward acceleration `-g`); the base speeds `(v, ω)` and their rates for a free one, with
/// `-g` in its axes, `R^T (0, 0, 9.81)`.
fn root_motion(g: &mut Graph, local: &Local, u: &[NodeId], u_dot: &[NodeId]) -> (Spatial, Spatial) {
    let zero = g.int(0);
    let up = g.num(kane_codegen::Rational::new(981, 100).expect("a rational"));
    let Some((r, _)) = &local.root else {
        return (Spatial::zero(g), Spatial { angular: [zero; 3], linear: [zero, zero, up] });
    };
    let velocity = Spatial { angular: [u[3], u[4], u[5]], linear: [u[0], u[1], u[2]] };
    let gravity = super::spatial::scale3(g, up, &r[2]);
    let linear = add3(g, &[u_dot[0], u_dot[1], u_dot[2]], &gravity);
    (velocity, Spatial { angular: [u_dot[3], u_dot[4], u_dot[5]], linear })
}

/// Each speed's parent speed in the tree (`None` at the root): the base speeds in a chain,
/// a joint's the last speed of the body it is mounted on.
fn parents(bodies: &Bodies) -> Vec<Option<usize>> {
    let nb = base_sizes(bodies).0;
    let mut out: Vec<Option<usize>> = (0..nb).map(|i| i.checked_sub(1)).collect();
    for j in &bodies.joints {
        out.push(match j.parent.checked_sub(1) {
            Some(k) => Some(nb + k),
            None => nb.checked_sub(1),
        });
    }
    out
}

/// `M x = b` solved on the graph by the tree's `L^T D L` factorization (Featherstone's LTDL):
/// `M_ij` is zero unless one of `i`, `j` is an ancestor of the other, and the factors keep
/// that sparsity (no fill-in), so the work is the sum over speeds of their depth squared, not
/// `n^3 / 6`. One division per speed; a singular `M` shows as a non-finite `u'`.
fn tree_solve(g: &mut Graph, parent: &[Option<usize>], m: &[NodeId], b: &[NodeId]) -> Vec<NodeId> {
    let n = b.len();
    let (h, inverse) = tree_factor(g, parent, m);
    let mut x = b.to_vec();
    let subtract = |g: &mut Graph, x: &mut [NodeId], target: usize, l: NodeId, by: usize| {
        let product = g.mul([l, x[by]]);
        let minus = g.neg(product);
        x[target] = g.add([x[target], minus]);
    };
    for i in (0..n).rev() {
        let mut j = parent[i];
        while let Some(jj) = j {
            subtract(g, &mut x, jj, h[i * n + jj], i);
            j = parent[jj];
        }
    }
    for i in 0..n {
        x[i] = g.mul([x[i], inverse[i]]);
    }
    for i in 0..n {
        let mut j = parent[i];
        while let Some(jj) = j {
            subtract(g, &mut x, i, h[i * n + jj], jj);
            j = parent[jj];
        }
    }
    x
}

/// The tree's `L^T D L` factorization of `m` (`n × n`, row-major, `parent` giving each
/// speed's): `D_k` on the diagonal of the first matrix returned, `L`'s entries below it (each
/// row's ancestors), the reciprocals `1 / D_k` second. On the graph for the generated solve
/// ([`tree_solve`]); in `f64` for the regularity check before a derivation, where a vanishing
/// `D_k` is a speed that moves no mass (its reciprocal, and what follows, not finite).
pub(super) fn tree_factor<R: Ring>(g: &mut R, parent: &[Option<usize>], m: &[R::T]) -> (Vec<R::T>, Vec<R::T>) {
    let n = parent.len();
    let mut h = m.to_vec();
    let one = g.int(1);
    let mut inverse = vec![one; n];
    for k in (0..n).rev() {
        inverse[k] = g.quotient(one, h[k * n + k]);
        let mut i = parent[k];
        while let Some(ii) = i {
            let a = g.product(h[k * n + ii], inverse[k]);
            let mut j = Some(ii);
            while let Some(jj) = j {
                let product = g.product(a, h[k * n + jj]);
                let minus = g.negative(product);
                h[ii * n + jj] = g.sum(&[h[ii * n + jj], minus]);
                j = parent[jj];
            }
            h[k * n + ii] = a;
            i = parent[ii];
        }
    }
    (h, inverse)
}

/// The free base's six unit twists, in the order of its speeds: `v_x, v_y, v_z, ω_x, ω_y, ω_z`.
fn base_columns<R: Ring>(g: &mut R) -> [Spatial<R::T>; 6] {
    let (zero, one) = (g.int(0), g.int(1));
    let unit = |i: usize| std::array::from_fn(|k| if k == i { one } else { zero });
    std::array::from_fn(|c| {
        if c < 3 {
            Spatial { angular: [zero; 3], linear: unit(c) }
        } else {
            Spatial { angular: unit(c - 3), linear: [zero; 3] }
        }
    })
}

/// `M` row-major: `M_rs = S_r · (I^c_s S_s)`, the wrench carried from `s`'s axes up to `r`'s,
/// for `r` an ancestor of `s` or `s` itself.
fn mass_matrix<R: Ring>(g: &mut R, bodies: &Bodies, local: &Local<R::T>) -> Vec<R::T> {
    let (nb, nj) = (base_sizes(bodies).0, bodies.joints.len());
    let n = nb + nj;
    let zero = g.int(0);
    let mut composite: Vec<Option<Inertia<R::T>>> = local.inertia.clone();
    for (k, j) in bodies.joints.iter().enumerate().rev() {
        if let Some(c) = composite[k + 1] {
            let up = c.to_parent(g, &local.axes[k], &local.offset[k]);
            composite[j.parent] = Some(match composite[j.parent] {
                Some(p) => p.add(g, &up),
                None => up,
            });
        }
    }
    let base = base_columns(g);
    let mut m = vec![zero; n * n];
    let mut set = |row: usize, col: usize, entry: R::T| {
        m[row * n + col] = entry;
        m[col * n + row] = entry;
    };
    for s in 0..nj {
        let Some(ic) = composite[s + 1] else { continue };
        let mut f = ic.times(g, &local.subspace[s]);
        set(nb + s, nb + s, local.subspace[s].pair(g, &f));
        let mut j = s;
        while let Some(parent) = bodies.joints[j].parent.checked_sub(1) {
            f = f.to_parent(g, &local.axes[j], &local.offset[j]);
            set(nb + parent, nb + s, local.subspace[parent].pair(g, &f));
            j = parent;
        }
        if bodies.floating {
            f = f.to_parent(g, &local.axes[j], &local.offset[j]);
            for (r, column) in base.iter().enumerate() {
                set(r, nb + s, column.pair(g, &f));
            }
        }
    }
    if let (true, Some(ic)) = (bodies.floating, composite[0]) {
        for c in 0..6 {
            let f = ic.times(g, &base[c]);
            for r in 0..=c {
                set(r, c, base[r].pair(g, &f));
            }
        }
    }
    m
}

/// `[T, V]`: `T = Σ V_k · I_k V_k / 2` (in each body's axes), `V = Σ g m_k z_k` (the centres'
/// heights in the world).
fn energies(g: &mut Graph, bodies: &Bodies, local: &Local, u: &[NodeId]) -> [NodeId; 2] {
    let nb = base_sizes(bodies).0;
    let zero = vec![g.int(0); u.len()];
    let mut velocity = vec![root_motion(g, local, u, &zero).0];
    for (k, j) in bodies.joints.iter().enumerate() {
        let su = local.subspace[k].scale(g, u[nb + k]);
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
