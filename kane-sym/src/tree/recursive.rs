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
//! ([`tree_solve`](super::ltdl::tree_solve)), in closed form. A floating root adds the base's six speeds, its twist in
//! its own axes, first.

use super::Form;
use super::bodies::Bodies;
use super::crba::mass_matrix;
use super::derivatives::Parts;
use super::energy::energies;
use super::kinematics::{frame_biases, frame_jacobians, poses, world};
use super::local::{Local, about_origin, local, parameter_names};
use super::ltdl::{parents, tree_solve};
use super::model::Tree;
use super::quaternion::q_dot;
use super::rnea::rnea;
use super::spatial::{Real, Spatial};
use crate::error::Result;
use crate::joint_space::{Form as EntryForm, JointSpace, Quantity};
use kane_codegen::{Accelerations, Equations, Graph, NodeId, Output, Var, VarKind};

impl Tree {
    /// The values of the parameters [`Tree::name_inertial_parameters`] (or `_of`) names, in order, as
    /// the shortest `f64` of each exact value.
    pub fn inertial_parameters(&self) -> Result<Vec<(String, f64)>> {
        let bodies = self.bodies();
        let names = parameter_names(&bodies);
        let values = bodies.link_masses.iter().flat_map(|(_, props)| {
            let (m, moment, about) = about_origin(props);
            let [[xx, xy, xz], [_, yy, yz], [_, _, zz]] = about;
            [m, moment[0].clone(), moment[1].clone(), moment[2].clone(), xx, xy, xz, yy, yz, zz]
        });
        let (mut g, mut out) = (Graph::new(), Vec::with_capacity(names.len()));
        for (name, value) in names.into_iter().zip(values) {
            let id = value.node(&mut g)?;
            out.push((name, g.eval(&[id], &|_| 0.0)[0]));
        }
        Ok(out)
    }

    /// The tree's joint-space functions (those `wanted`), `u'` and, on request, the
    /// energies, by the recursion of the module's documentation; `u'` by the tree's `L^T D L`
    /// solve of `M u' = w - bias` ([`Form::Recursive`]) or by the articulated-body algorithm
    /// ([`Form::Articulated`], which builds `M` only if it is wanted).
    pub(crate) fn recursive(
        &self,
        form: Form,
        wanted: JointSpace,
        energy: bool,
        linearization: bool,
    ) -> Result<Equations> {
        use crate::progress::{Stage, stage};
        self.check()?;
        let bodies = self.bodies();
        let mut g = Graph::new();
        let parameters = if self.any_named() { parameter_names(&bodies) } else { vec![] };
        let vars = declare(&mut g, &bodies, &parameters, None);
        stage(Stage::Kinematics);
        let kin = local(&mut g, &bodies, &vars.q, &vars.parameters)?;
        let n = vars.u.len();
        let zero = vec![g.int(0); n];
        stage(Stage::Forces);
        let bias = rnea(&mut g, &bodies, &kin, &vars.u, &zero)?;
        let factored = form != Form::Articulated;
        let mass = (factored || wanted.any_derivative()).then(|| {
            stage(Stage::MassMatrix);
            mass_matrix(&mut g, &bodies, &kin)
        });
        let rhs: Vec<NodeId> = if factored {
            (0..n)
                .map(|k| {
                    let minus_bias = g.neg(bias[k]);
                    g.add([vars.w[k], minus_bias])
                })
                .collect()
        } else {
            vec![]
        };
        let dynamics = crate::joint_space::dynamics(wanted, &vars.speeds, &vars.inputs, |function| {
            Ok(match function {
                Quantity::MassMatrix => mass.clone().unwrap_or_else(|| mass_matrix(&mut g, &bodies, &kin)),
                Quantity::Bias => bias.clone(),
                Quantity::Gravity => rnea(&mut g, &bodies, &kin, &zero, &zero)?,
                Quantity::InverseDynamics => rnea(&mut g, &bodies, &kin, &vars.u, &vars.u_dot)?,
            })
        })?;
        let parents = parents(&bodies);
        stage(Stage::Solving);
        let u_dot = match &mass {
            Some(m) if factored => tree_solve(&mut g, &parents, m, &rhs),
            _ => self.articulated(&mut g, &bodies, &kin, &vars)?,
        };
        let q_dot = q_dot(&mut g, &bodies, &kin, &vars.q, &vars.u);
        let mut outputs: Vec<Output> =
            dynamics.iter().map(|e| crate::joint_space::output(&mut g, e, &q_dot, n)).collect();
        if let Some(mass) = mass.as_deref().filter(|_| wanted.any_derivative()) {
            stage(Stage::Derivatives);
            let parts = Parts {
                bodies: &bodies,
                kin: &kin,
                vars: &vars,
                parents: &parents,
                mass,
                u_dot: &u_dot,
                q_dot: &q_dot,
            };
            outputs.extend(super::derivatives::outputs(&mut g, wanted, &parts)?);
        }
        let frames: Vec<String> = bodies.links.iter().map(|l| l.0.clone()).collect();
        if wanted.kinematics() {
            let (rotation, origin) = world(&mut g, &bodies, &kin);
            let all: Vec<usize> = (0..bodies.links.len()).collect();
            let poses = poses(&mut g, &bodies, &all, &rotation, &origin)?;
            let root_velocity = super::rnea::root_motion(&mut g, &bodies, &kin, &vars.u, &zero)?.0;
            for mut e in crate::joint_space::kinematics(wanted, &frames, &vars.speeds, poses.clone()) {
                e.atoms = match e.form {
                    EntryForm::Direct => e.atoms,
                    EntryForm::Jacobians => frame_jacobians(&mut g, &bodies, &kin, &all, (&rotation, &origin), &poses),
                    EntryForm::JacobianRates => {
                        frame_biases(&mut g, &bodies, &kin, &all, &rotation, &vars.u, root_velocity)?
                    }
                };
                e.form = EntryForm::Direct;
                outputs.push(crate::joint_space::output(&mut g, &e, &q_dot, n));
            }
        }
        // As in the dense form, the energies are defined when every load but gravity vanishes
        // with the inputs: not with a joint's damping.
        let undamped = bodies.joints.iter().all(|j| j.damping.is_none());
        let energy = if energy && undamped { Some(energies(&mut g, &bodies, &kin, &vars.u)?) } else { None };
        Ok(Equations {
            name: self.name.clone(),
            title: self.title_for(Some(if factored { "recursive" } else { "articulated-body" })),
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
            unit_norm: bodies.unit_norm(),
            frames: if wanted.kinematics() { frames } else { vec![] },
            outputs,
            contacts: None,
        })
    }

    /// `u'` by the articulated-body algorithm ([`super::aba`]): each joint's effort less its
    /// damping `d u`, a free root's wrench from its six inputs.
    fn articulated(&self, g: &mut Graph, bodies: &Bodies, kin: &Local, vars: &Vars) -> Result<Vec<NodeId>> {
        let nb = super::local::base_sizes(bodies).0;
        let zero = vec![g.int(0); vars.u.len()];
        let (velocity, acceleration) = super::rnea::root_motion(g, bodies, kin, &vars.u, &zero)?;
        let w = &vars.w;
        let wrench = bodies.floating.then(|| Spatial { angular: [w[3], w[4], w[5]], linear: [w[0], w[1], w[2]] });
        let mut tau = Vec::with_capacity(bodies.joints.len());
        for (k, j) in bodies.joints.iter().enumerate() {
            tau.push(match &j.damping {
                Some(d) => {
                    let d = d.node(g)?;
                    let du = g.mul([d, vars.u[nb + k]]);
                    let minus = g.neg(du);
                    g.add([w[nb + k], minus])
                }
                None => w[nb + k],
            });
        }
        let root = super::aba::Root { velocity, acceleration, wrench };
        Ok(super::aba::accelerations(g, bodies, kin, &vars.u, &tau, root))
    }
}

/// The model's variables, named, in the tree's order (a free base's, then each joint's).
pub(super) struct Vars {
    pub(super) coordinates: Vec<String>,
    pub(super) speeds: Vec<String>,
    pub(super) inputs: Vec<String>,
    pub(super) q: Vec<NodeId>,
    pub(super) u: Vec<NodeId>,
    pub(super) u_dot: Vec<NodeId>,
    pub(super) w: Vec<NodeId>,
    pub(super) parameters: Vec<NodeId>,
}

/// The free base's coordinates, speeds and inputs (the dense form's names), then each joint's.
/// `order[k]`, when given, is where the tree's speed `k` (and its acceleration) stands in the
/// generated code's `u` (a contact set's `[u_I; u_D]`); without it, at `k`.
pub(super) fn declare(g: &mut Graph, bodies: &Bodies, parameters: &[String], order: Option<&[usize]>) -> Vars {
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
        coordinates.extend(super::local::BASE_COORDINATES.map(String::from));
        speeds.extend(
            super::local::BASE_SPEEDS
                .into_iter()
                .zip(super::local::BASE_INPUTS)
                .map(|(u, w)| (u.to_string(), w.to_string())),
        );
    }
    for j in &bodies.joints {
        coordinates.extend(j.coordinates.iter().cloned());
        speeds.push((format!("u_{}", j.speed), format!("tau_{}", j.speed)));
    }
    for (i, c) in coordinates.into_iter().enumerate() {
        vars.q.push(named(g, VarKind::Coordinate, i, &c));
        vars.coordinates.push(c);
    }
    for (i, p) in parameters.iter().enumerate() {
        vars.parameters.push(named(g, VarKind::Parameter, i, p));
    }
    for (k, (speed, input)) in speeds.into_iter().enumerate() {
        let at = order.map_or(k, |o| o[k]);
        vars.u.push(named(g, VarKind::Speed, at, &speed));
        vars.u_dot.push(named(g, VarKind::Acceleration, at, &format!("{speed}_dot")));
        vars.w.push(named(g, VarKind::Input, k, &input));
        vars.speeds.push(speed);
        vars.inputs.push(input);
    }
    vars
}

/// What [`Tree::check`] evaluates: the tree's local quantities on a graph of their own (work
/// by the number of bodies), and from them, at a state, the mass matrix and gravity's forces
/// in `f64` by the same algebra the generated code is built with ([`MassAndGravity::at`]:
/// work by the bodies times their depth in arithmetic, where their own graphs would cost a
/// node per operation).
pub(crate) fn mass_and_gravity(bodies: Bodies) -> Result<MassAndGravity> {
    let mut graph = Graph::new();
    let vars = declare(&mut graph, &bodies, &[], None);
    let local = local(&mut graph, &bodies, &vars.q, &vars.parameters)?;
    let n = vars.u.len();
    let nq = vars.q.len();
    Ok(MassAndGravity { graph, bodies, local, n, nq, speeds: vars.speeds })
}

/// The tree's quantities for [`Tree::check`] ([`mass_and_gravity`]).
pub(crate) struct MassAndGravity {
    graph: Graph,
    bodies: Bodies,
    local: Local,
    /// The number of speeds.
    pub(crate) n: usize,
    /// The number of coordinates.
    pub(crate) nq: usize,
    /// The speeds' names, in order.
    pub(crate) speeds: Vec<String>,
}

impl MassAndGravity {
    /// `M` (its entries the tree's structure does not make zero), and gravity's generalized
    /// forces, with the variables' values from `value`.
    pub(crate) fn at(&self, value: &dyn Fn(Var) -> f64) -> Result<(super::ltdl::TreeMatrix<f64>, Vec<f64>)> {
        let mut nodes = vec![];
        self.local.map(&mut |id| {
            nodes.push(id);
            0.0
        });
        let values = self.graph.eval(&nodes, value);
        let mut it = values.into_iter();
        let local = self.local.map(&mut |_| it.next().expect("one value per node"));
        let mass = super::crba::mass_matrix_on_tree(&mut Real, &self.bodies, &local);
        let rest = vec![0.0; self.n];
        Ok((mass, rnea(&mut Real, &self.bodies, &local, &rest, &rest)?))
    }
}
