//! The paper's form on a tree held by a contact set: full order, no multipliers, the contact
//! forces explicit.
//!
//! The set's `m` constraints are `J u = 0` (`J` the contacts' rows of the frame Jacobians, in
//! world axes: a point contact's origin velocity, a rigid contact's origin velocity and
//! angular velocity), and at the acceleration level `J u' + J' u = 0` (`J' u` from the forward
//! pass, [`super::kinematics::frame_biases`]). With the set's dependent speeds `u_D`
//! ([`super::partition`]) and the others `u_I`, `J = [J_I J_D]` gives `u_D = A u_I` with
//! `A = -J_D^{-1} J_I` (`B = 0`: the ground does not move). The equations are Eq. (19) of the
//! paper with `Q = M` (the composite inertias) and `F - L = w - bias` (the subtree wrenches):
//!
//! ```text
//! [ -A   I ] u' = [ -J_D^{-1} J' u ]        (the constraints, `A' u_I + B'`)
//! [ A2 M   ]      [ A2 (w - bias)  ]        (Kane's equations for the independent speeds)
//! ```
//!
//! with `A2 = [I A^T]`, solved on the graph in closed form by its structure
//! ([`super::reduced`]: `u_D' = A u_I' + e`, and `C^T M C u_I' = C^T (f - M [0; e])` by the
//! tree's `L^T D L` over the independent speeds, refined once). `J_D^{-1}` is formed on the graph block by block
//! ([`super::inverse`]: each diagonal block by its adjugate, exact wherever the block is
//! regular), so a quadruped's block-diagonal `J_D` costs four 3 × 3 inverses.
//!
//! **Why this is the KKT solution** (Pinocchio's `constraintDynamics`, `M u' + bias = w +
//! J^T λ`, `J u' = -J' u`): the first rows are `J u' = -J' u` multiplied by `J_D^{-1}`. The
//! others say `A2 (M u' + bias - w) = 0`, and `A2 J^T = J_I^T + A^T J_D^T = 0`, so `J^T λ`
//! satisfies them for every `λ`; conversely `A2` has rank `p = n - m` and `J^T` rank `m`, so
//! the null space of `A2` is exactly the range of `J^T`: `M u' + bias - w = J^T λ` for one
//! `λ`. Both systems are square and nonsingular, so they have the same `u'`.
//!
//! **Contact forces.** The generalized constraint forces are Eq. 96, `F^c = -F + M u' + L`,
//! here `inverse_dynamics(q, u, u') - w`, and by the argument above `F^c = J^T λ`. `J` has
//! full row rank (the set was refused otherwise), so `λ` is unique: the dependent rows alone
//! give it (`F^c_D = J_D^T λ`), and all rows together better conditioned,
//! `λ = (J J^T)^{-1} J F^c` (`forces_from`, with `F^c = M u' - f` the reduced solve's own
//! residual, negated). `λ` is what holds each frame, on the
//! robot, in world axes (force, then moment about the frame's origin): Pinocchio's `lambda_c`
//! in `LOCAL_WORLD_ALIGNED`.

use super::contact::ContactSet;
use super::crba::mass_matrix;
use super::energy::energies;
use super::local::{base_sizes, local};
use super::model::Tree;
use super::quaternion::q_dot;
use super::recursive::declare;
use super::rnea::rnea;
use super::rnea_derivatives::rnea_derivatives;
use crate::error::{KaneError, Result};
use crate::generate::{Derived, Options};
use crate::inversion::Inversion;
use crate::progress::{Stage, stage};
use kane_codegen::{Accelerations, ContactForces, Corrected, Equations, Func, Graph, NodeId};

impl Tree {
    /// Derive the tree held by the contact set `set` (declared on this tree by
    /// [`Tree::contact_set`]): `u'` of the paper's form with the set's constraints, solved in
    /// the generated code (`T u' = rhs`, the reduced solve), and the contact forces
    /// (`contact_forces`, `friction_cone_ratios`, the generalized `constraint_forces` when
    /// `options.constraint_forces`), the constraint matrix and velocity residuals, `energy`
    /// and `u_dot_corrected` when asked for, and the position residuals a simulation projects
    /// onto (`residual_position`, `position_jacobian`): each loop closure's, and each ground
    /// contact's against where it is held, the module's parameters (`<frame>_x`, `_y`, `_z`,
    /// and for a rigid contact its axes as a quaternion `<frame>_qx` .. `_qw`: set them where
    /// the foot came down; nothing else reads them). The generated `u` is `[u_I; u_D]` (its
    /// `SPEEDS` say which), the module is named `<tree>_<set>`. Every contact set's module also
    /// has `impact(t, q, u, p, out)` (the speeds just after a plastic impact onto the set, the
    /// closest ones the set allows in the inertia metric: a touchdown) and `contact_impulses`
    /// (what each contact takes in it), and a set [`Tree::actuate`] drives has
    /// `actuator_efforts` (its actuated joints' inverse dynamics). With
    /// `options.manifold_derivatives` it has `manifold_derivatives`, the derivatives of `u'` and
    /// of the contact forces along the set's constraints (`tree/manifold.rs`). Options that do
    /// not apply here are refused by name: a scene, `Inversion::Symbolic`, the linearization,
    /// and the joint-space functions (the tree's own module has them, in the tree's order of
    /// speeds).
    ///
    /// ```
    /// use kane_sym::tree::{Contact, Inertial, JointType, Origin, Tree};
    /// let mut tree = Tree::new("arm", "ground").unwrap();
    /// let o = |x: f64| Origin::xyz([x, 0.0, 0.0]).unwrap();
    /// let mut link = tree.root();
    /// for (k, axis) in [[0, 0, 1], [0, 1, 0], [0, 1, 0], [0, 0, 1]].into_iter().enumerate() {
    ///     let at = if k == 0 { o(0.0) } else { o(0.5) };
    ///     link = tree.joint(&format!("j{k}"), JointType::Revolute, link, at, axis, &format!("l{k}")).unwrap();
    ///     tree.inertial(link, Inertial::point(1, o(0.25)).unwrap()).unwrap();
    /// }
    /// tree.frame("tip", link, o(0.5)).unwrap();
    /// // The tip pinned: three of the four joints' speeds follow from the fourth's.
    /// let set = tree.contact_set("pinned", &[Contact::point("tip")]).unwrap();
    /// assert_eq!(set.dependent_speeds().len(), 3);
    /// let options = kane_sym::generate::Options::default();
    /// let module = tree.derive_contacts(&set, &options).unwrap().emit(&options.codegen).unwrap();
    /// assert!(module.source.contains("pub fn contact_forces("));
    /// assert!(module.source.contains("pub const N_INDEPENDENT: usize = 1;"));
    /// ```
    pub fn derive_contacts(&self, set: &ContactSet, options: &Options) -> Result<Derived> {
        options.progress.scope(|| self.derive_set(set, options)).map(|d| d.observed(&options.progress))
    }

    /// [`Tree::derive_contacts`], its stages reported to the observer in scope.
    fn derive_set(&self, set: &ContactSet, options: &Options) -> Result<Derived> {
        let refuse = |what: &str| {
            Err(KaneError::Unsupported { what: format!("the contact set `{}` of `{}`: {what}", set.name, self.name) })
        };
        if set.tree != (self.name.clone(), self.links.len(), self.joints.len(), self.floating) {
            return refuse("it was declared on another tree (or on this one before it changed)");
        }
        if !options.scene.fixed.is_empty() || !options.scene.absent_inputs.is_empty() {
            return refuse("a scene is not supported (the tree's numbers are already folded in)");
        }
        if options.inversion == Inversion::Symbolic {
            return refuse("`Inversion::Symbolic`: u' is solved numerically by the reduced solve");
        }
        if options.linearization {
            return refuse("the linearization is not derived for contact sets yet");
        }
        if options.joint_space.any() {
            return refuse(
                "joint-space functions (the mass matrix, bias, inverse dynamics and frame functions do not depend on the contacts: the tree's own module has them; the derivatives along the set's constraints are `Options::manifold_derivatives`)",
            );
        }
        let t0 = std::time::Instant::now();
        stage(Stage::Checking);
        let equations = self.constrained(set, options)?;
        Ok(Derived::of(equations, t0.elapsed().as_secs_f64()))
    }

    /// The equations of the module documentation.
    fn constrained(&self, set: &ContactSet, options: &Options) -> Result<Equations> {
        let bodies = self.bodies();
        let n = base_sizes(&bodies).0 + bodies.joints.len();
        let m = set.rows();
        let dependent = &set.partition.dependent;
        let (independent, order, position) = speed_order(n, dependent);

        let mut g = Graph::new();
        let parameters = self.anchor_names(set)?;
        let vars = declare(&mut g, &bodies, &parameters, Some(&position));
        // The parameters are the anchors, not inertial ones: the inertias are the tree's numbers.
        stage(Stage::Kinematics);
        let kin = local(&mut g, &bodies, &vars.q, &[])?;
        let zero = vec![g.int(0); n];
        stage(Stage::Forces);
        let bias = rnea(&mut g, &bodies, &kin, &vars.u, &zero)?;
        stage(Stage::MassMatrix);
        let mass = mass_matrix(&mut g, &bodies, &kin);
        stage(Stage::Constraints);
        let (rows, rates) = kept_rows(&mut g, &bodies, set, &kin, &vars.u)?;
        let (a, e, jd_inverse) = constraint_matrix(&mut g, &rows, &rates, &independent, dependent);
        let force = difference(&mut g, &vars.w, &bias);

        let p = independent.len();
        let parents = super::ltdl::parents(&bodies);
        let reduction = super::reduced::Reduction {
            mass: &mass,
            force: &force,
            a: &a,
            independent: &independent,
            dependent,
            parents: &parents,
        };
        stage(Stage::Solving);
        let solution = reduction.accelerations(&mut g, &e);
        let u_dot = solution.u;
        let u_dot_corrected = options.stabilization.then(|| corrected(&mut g, &reduction, &e));
        // F^c (Eq. 96): inverse dynamics less w in the accelerations for `constraint_forces`
        // (which takes them); for the contact forces `M u' - f` at the closed-form u', the
        // solve's own residual (from the `M` and `f` u' was solved with), so one evaluation
        // shares everything with u'.
        let id = rnea(&mut g, &bodies, &kin, &vars.u, &vars.u_dot)?;
        let fc_tree = difference(&mut g, &id, &vars.w);
        let lambda = forces_from(&mut g, &rows, &solution.residual);
        let mut contacts = contact_forces(&mut g, set, lambda.clone());
        contacts.actuated = set.actuated_speeds().iter().map(|&k| vars.inputs[k].clone()).collect();
        let speeds: Vec<String> = order.iter().map(|&k| vars.speeds[k].clone()).collect();
        let mut outputs = impact_outputs(&mut g, &reduction, &rows, &vars.u, set, &speeds);
        if !set.actuated.is_empty() {
            let actuation = &set.actuated;
            outputs.push(super::actuation::output(&mut g, &reduction, &e, actuation, &vars, &position, &speeds));
        }
        let residual_velocity = velocity_residuals(&mut g, &a, &vars.u, &independent, dependent);
        let residual_position = position_residuals(&mut g, &bodies, &kin, set, &vars.parameters)?;
        let q_dot = q_dot(&mut g, &bodies, &kin, &vars.q, &vars.u);
        if options.manifold_derivatives {
            stage(Stage::Derivatives);
            let at_solution: Vec<NodeId> = position.iter().map(|&k| u_dot[k]).collect();
            let jacobians = rnea_derivatives(&mut g, &bodies, &kin, &vars.u, &at_solution)?;
            let manifold = super::manifold::Manifold {
                vars: &vars,
                q_dot: &q_dot,
                reduction: &reduction,
                rows: &rows,
                rates: &rates,
                jd_inverse: &jd_inverse,
                jacobians: &jacobians,
                inverse_dynamics: &id,
                u_dot: &u_dot,
                lambda: &lambda,
                position: &position,
            };
            let lay_out = |g: &mut Graph, kept: Vec<NodeId>| laid_out(g, set, kept);
            let names = force_names(set, "");
            outputs.push(super::manifold::output(&mut g, &manifold, &lay_out, &speeds, &names));
        }
        let undamped = bodies.joints.iter().all(|j| j.damping.is_none());
        let energy = if options.energy && undamped { Some(energies(&mut g, &bodies, &kin, &vars.u)?) } else { None };
        Ok(Equations {
            name: format!("{}_{}", self.name, set.name),
            title: self.title_for(Some(&format!("on the contact set `{}`", set.name))),
            coordinates: vars.coordinates,
            n_independent: p,
            speeds,
            parameters,
            inputs: vars.inputs,
            graph: g,
            q_dot,
            u_dot: Accelerations::Explicit(u_dot),
            u_dot_corrected,
            constraint_forces: options.constraint_forces.then(|| order.iter().map(|&k| fc_tree[k]).collect()),
            constraint_matrix: a.into_iter().flatten().collect(),
            constraint_offset: zero[..m].to_vec(),
            intermediates: vec![],
            patterns: vec![],
            residual_position,
            residual_velocity,
            linearization: None,
            energy,
            unit_norm: bodies.unit_norm(),
            frames: vec![],
            outputs,
            contacts: Some(contacts),
        })
    }
}

impl Tree {
    /// The parameters that say where the set's ground contacts are held: `<frame>_x`, `_y`,
    /// `_z` (the origin, world axes), and for a rigid or revolute contact `<frame>_qx` .. `_qw`
    /// (the frame's axes as a unit quaternion, frame to world), in the set's order; refused
    /// where one is a name the tree's symbols already have.
    fn anchor_names(&self, set: &ContactSet) -> Result<Vec<String>> {
        let mut names = vec![];
        for c in set.contacts.iter().filter(|c| c.other.is_none()) {
            let frame = super::model::coordinate_name(&c.frame);
            let mut suffixes = vec!["x", "y", "z"];
            if c.kind != super::contact::ContactKind::Point {
                suffixes.extend(["qx", "qy", "qz", "qw"]);
            }
            names.extend(suffixes.into_iter().map(|s| format!("{frame}_{s}")));
        }
        let taken = self.symbol_names();
        if let Some(clash) = names.iter().find(|n| taken.contains(n) || n.as_str() == "t") {
            let problem =
                format!("the parameter `{clash}` that says where a contact is held is a name the tree has already");
            return Err(self.error(format!("contact set `{}`", set.name), problem));
        }
        Ok(names)
    }
}

/// The set's position residuals for the rows it keeps: each loop closure's, and each ground
/// contact's against its anchor (the parameters of [`Tree::anchor_names`], in order), so a
/// simulation can project onto them.
fn position_residuals(
    g: &mut Graph,
    bodies: &super::bodies::Bodies,
    kin: &super::local::Local,
    set: &ContactSet,
    parameters: &[NodeId],
) -> Result<Vec<NodeId>> {
    let mut next = parameters.iter().copied();
    let anchors: Vec<Option<super::closure::Anchor>> = set
        .contacts
        .iter()
        .map(|c| {
            c.other.is_none().then(|| {
                let mut take = || next.next().expect("one parameter per anchor coordinate");
                let origin = [take(), take(), take()];
                let quaternion =
                    (c.kind != super::contact::ContactKind::Point).then(|| [take(), take(), take(), take()]);
                super::closure::Anchor { origin, quaternion }
            })
        })
        .collect();
    let (residual, rows) = super::closure::residuals(g, bodies, kin, &set.contacts, &set.links, &anchors)?;
    let offsets: Vec<usize> =
        set.contacts.iter().scan(0, |at, c| Some(std::mem::replace(at, *at + c.kind.rows()))).collect();
    let kept: Vec<usize> = set.partition.rows.iter().map(|&(k, r)| offsets[k] + r).collect();
    Ok(residual.into_iter().zip(rows).filter(|(_, row)| kept.contains(row)).map(|(r, _)| r).collect())
}

/// `A = -J_D^{-1} J_I` (`m × p`) and the constraints' right-hand side `e = -J_D^{-1} J' u`,
/// with `J_D^{-1}` block by block ([`super::inverse`]), and `J_D^{-1}` itself.
fn constraint_matrix(
    g: &mut Graph,
    rows: &[Vec<NodeId>],
    rates: &[NodeId],
    independent: &[usize],
    dependent: &[usize],
) -> (Vec<Vec<NodeId>>, Vec<NodeId>, Vec<Vec<NodeId>>) {
    let jd: Vec<Vec<NodeId>> = rows.iter().map(|row| dependent.iter().map(|&k| row[k]).collect()).collect();
    let inv = super::inverse::inverse(g, &jd);
    let column = |k: usize| rows.iter().map(|row| row[k]).collect::<Vec<_>>();
    let a = inv.iter().map(|inv_r| independent.iter().map(|&k| neg_dot(g, inv_r, &column(k))).collect()).collect();
    let e = inv.iter().map(|inv_r| neg_dot(g, inv_r, rates)).collect();
    (a, e, inv)
}

/// `u'` with the constraints' right-hand side shifted by `shift` (the correction variables):
/// what Baumgarte's stabilization integrates.
fn corrected(g: &mut Graph, reduction: &super::reduced::Reduction<'_>, e: &[NodeId]) -> Corrected {
    let shifted: Vec<NodeId> = (0..e.len())
        .map(|r| {
            let shift = g.var(kane_codegen::Var { kind: kane_codegen::VarKind::Correction, index: r });
            g.add_kept([e[r], shift])
        })
        .collect();
    Corrected::Explicit(reduction.accelerations(g, &shifted).u)
}

/// `x - y`, entry by entry.
fn difference(g: &mut Graph, x: &[NodeId], y: &[NodeId]) -> Vec<NodeId> {
    x.iter().zip(y).map(|(&a, &b)| super::contact::difference(g, a, b)).collect()
}

/// `u_D - A u_I` (`B = 0`), one per constraint row.
fn velocity_residuals(
    g: &mut Graph,
    a: &[Vec<NodeId>],
    u: &[NodeId],
    independent: &[usize],
    dependent: &[usize],
) -> Vec<NodeId> {
    (0..dependent.len())
        .map(|r| {
            let mut terms = vec![u[dependent[r]]];
            for (i, &k) in independent.iter().enumerate() {
                let au = g.mul([a[r][i], u[k]]);
                terms.push(g.neg(au));
            }
            g.add_kept(terms)
        })
        .collect()
}

/// The rows of `J` the set keeps ([`super::contact::constraint_rows`], those some joint moves)
/// and their `J' u`.
fn kept_rows(
    g: &mut Graph,
    bodies: &super::bodies::Bodies,
    set: &ContactSet,
    kin: &super::local::Local,
    u: &[NodeId],
) -> Result<(Vec<Vec<NodeId>>, Vec<NodeId>)> {
    let (rows, rates) = super::contact::constraint_rows(g, bodies, kin, &set.contacts, &set.links, u)?;
    let (mut kept, mut kept_rates) = (vec![], vec![]);
    for &(k, r) in &set.partition.rows {
        let at = set.contacts[..k].iter().map(|c| c.kind.rows()).sum::<usize>() + r;
        kept.push(rows[at].clone());
        kept_rates.push(rates[at]);
    }
    Ok((kept, kept_rates))
}

/// The contact forces by contact from `λ` of the kept rows (a row left out carries none), and
/// each ground point contact's `|f_t| / f_n` (normal: the world's `z`).
fn contact_forces(g: &mut Graph, set: &ContactSet, kept: Vec<NodeId>) -> ContactForces {
    let offsets: Vec<usize> =
        set.contacts.iter().scan(0, |at, c| Some(std::mem::replace(at, *at + c.kind.rows()))).collect();
    let lambda = laid_out(g, set, kept);
    let mut ratios = vec![];
    for (c, &at) in set.contacts.iter().zip(&offsets) {
        if c.kind == super::contact::ContactKind::Point && c.other.is_none() {
            let (fx, fy, fz) = (lambda[at], lambda[at + 1], lambda[at + 2]);
            let squares = [g.mul([fx, fx]), g.mul([fy, fy])];
            let tangential = g.add(squares);
            let magnitude = g.call(Func::Sqrt, tangential);
            ratios.push((c.name(), g.div(magnitude, fz)));
        }
    }
    ContactForces {
        contacts: set.contacts.iter().map(|c| (c.name(), c.kind.rows())).collect(),
        forces: lambda,
        friction_cone_ratios: ratios,
        actuated: vec![],
    }
}

/// `impact` (the speeds after a plastic impact onto the set, from those before) and
/// `contact_impulses` (what each contact took, `Λ` with `J^T Λ = M (u+ - u-)`, as the forces
/// are laid out).
fn impact_outputs(
    g: &mut Graph,
    reduction: &super::reduced::Reduction<'_>,
    rows: &[Vec<NodeId>],
    u: &[NodeId],
    set: &ContactSet,
    speeds: &[String],
) -> Vec<kane_codegen::Output> {
    // The solve's residual is `M (u- - u+)`: `J^T Λ = M (u+ - u-)` is formed from it as the
    // forces are.
    let solved = reduction.impact(g, u);
    let after = solved.u;
    let lambda = forces_from(g, rows, &solved.residual);
    let impulses = contact_forces(g, set, lambda).forces;
    let reads = kane_codegen::Reads { u: true, u_dot: false, w: false };
    vec![
        kane_codegen::Output {
            name: "impact".into(),
            doc: "The speeds just after a plastic impact onto this contact set (every contact frame brought to rest,\nrestitution 0), from the speeds `u` just before: the closest speeds the contacts allow in the\ninertia metric, `u+ = C (C^T M C)^{-1} C^T M u` with `C = [I; A]` (kinetic energy is lost,\nnever gained); in the order of [`SPEEDS`]. Pinocchio's `impulseDynamics` with `r_coeff = 0`.".into(),
            reads,
            len: "NU".into(),
            entries: after,
            entry_names: speeds.iter().map(|s| format!("{s}+")).collect(),
            arrays: vec![],
        },
        kane_codegen::Output {
            name: "contact_impulses".into(),
            doc: "What each contact takes in that impact: the impulse `Λ` with `J^T Λ = M (u+ - u)`, laid out as\n[`contact_forces`] (on the robot, world axes).".into(),
            reads,
            len: "N_CONTACT_FORCES".into(),
            entries: impulses,
            entry_names: force_names(set, "impulse_"),
            arrays: vec![],
        },
    ]
}

/// The independent speeds (of `n`, those not `dependent`), the module's order of the speeds
/// (the independent ones, then the dependent ones), and each speed's position in that order.
fn speed_order(n: usize, dependent: &[usize]) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
    let independent: Vec<usize> = (0..n).filter(|k| !dependent.contains(k)).collect();
    let order: Vec<usize> = independent.iter().chain(dependent).copied().collect();
    let mut position = vec![0; n];
    order.iter().enumerate().for_each(|(i, &k)| position[k] = i);
    (independent, order, position)
}

/// `λ` of the kept rows laid out contact by contact (a row left out carries none).
fn laid_out(g: &mut Graph, set: &ContactSet, kept: Vec<NodeId>) -> Vec<NodeId> {
    let offsets: Vec<usize> =
        set.contacts.iter().scan(0, |at, c| Some(std::mem::replace(at, *at + c.kind.rows()))).collect();
    let mut lambda = vec![g.int(0); set.contacts.iter().map(|c| c.kind.rows()).sum()];
    for (&(k, r), f) in set.partition.rows.iter().zip(kept) {
        lambda[offsets[k] + r] = f;
    }
    lambda
}

/// Each component of the set's forces (as `contact_forces` lays them out) by name: `fx_<contact>`
/// .. `mz_<contact>`, after `prefix`.
fn force_names(set: &ContactSet, prefix: &str) -> Vec<String> {
    set.contacts
        .iter()
        .flat_map(|c| c.kind.row_names().iter().map(move |r| format!("{prefix}{r}_{}", c.name())))
        .collect()
}

/// `λ` with `J^T λ = F^c`, from Kane's residual `r = f - M u' = -F^c` (Eq. 96): `F^c` is in
/// the range of `J^T` and `J` has full row rank, so this is `-(J J^T)^{-1} J r`, solved on the
/// graph by `L D L^T` (dense, symmetric positive definite: no pivoting needed). Every row of
/// `F^c` takes part: the dependent rows alone, `λ = J_D^{-T} F^c_D`, give the same `λ` in exact
/// arithmetic but multiply round-off by `J_D`'s condition near a toggle position of the
/// partition (a leg nearly folded).
pub(super) fn forces_from(g: &mut Graph, rows: &[Vec<NodeId>], residual: &[NodeId]) -> Vec<NodeId> {
    let m = rows.len();
    let mut gram = vec![g.int(0); m * m];
    for r in 0..m {
        for s in r..m {
            gram[r * m + s] = dot(g, &rows[r], &rows[s]);
            gram[s * m + r] = gram[r * m + s];
        }
    }
    let b: Vec<NodeId> = rows.iter().map(|row| neg_dot(g, row, residual)).collect();
    let chain: Vec<Option<usize>> = (0..m).map(|i| i.checked_sub(1)).collect();
    super::ltdl::tree_solve(g, &chain, &gram, &b)
}

/// `-(x · y)`, its products summed as kept terms, structural zeros dropped.
fn neg_dot(g: &mut Graph, x: &[NodeId], y: &[NodeId]) -> NodeId {
    let sum = dot(g, x, y);
    g.neg(sum)
}

/// `x · y`, its products summed as kept terms, structural zeros dropped.
pub(super) fn dot(g: &mut Graph, x: &[NodeId], y: &[NodeId]) -> NodeId {
    let mut terms = Vec::with_capacity(x.len());
    for (&a, &b) in x.iter().zip(y) {
        if !super::inverse::is_zero(g, a) && !super::inverse::is_zero(g, b) {
            terms.push(g.mul([a, b]));
        }
    }
    g.add_kept(terms)
}
