//! A contact set's derivatives along its constraint manifold: what a controller linearizes
//! about a stance (MPC on a standing quadruped, an estimator of a robot on its feet).
//!
//! On the set, the states that move freely are the independent ones: a position on the
//! manifold of configurations the contacts allow, and the independent speeds `u_I`, the
//! dependent ones following, `u_D = A(q) u_I` ([`super::constrained`]). So the derivatives a
//! controller needs are those of `u'` and of the contact forces `λ` along
//!
//! - **position direction `k`** (`k < p`, the independent speeds' count): the tangent
//!   direction `δ = C e_k`, `C = [I; A]` (the motion of unit independent speed `k`, the others
//!   at rest, the dependent ones as the constraints make them), so the contacts keep their
//!   places to first order (`J δ = 0`, `J` the contacts' velocity Jacobian, which is also the
//!   position constraints' in the tangent space); along it `q` moves at `q' = C(q) δ` (for a
//!   free base the local perturbation `q ⊕ δ`, `δ` in the base's axes, as for the tree's
//!   derivatives) and `u_I` stays, so `u_D` moves to keep `J u = 0`:
//!   `δu_D = -J_D^{-1} (δJ) u`;
//! - **speed direction `k`**: `u_I` by `e_k`, `u_D` by `A e_k`, `q` held;
//! - **input `j`**: `w_j` alone.
//!
//! **By the equations, not through their solution** (as the tree's derivatives are, and
//! Pinocchio's): the set's `u'` and `λ` satisfy `τ(q, u, u') = w + J^T λ` (the inverse
//! dynamics, Eq. 96) and `J u' + J' u = 0`. Along a direction `δx` (`w` by `δw`):
//!
//! ```text
//! M δu' - J^T δλ = f~ := δw + (δJ)^T λ - ∂τ/∂x δx      (u' held in ∂τ/∂x)
//! J δu'          = -(δJ) u' - δ(J' u)
//! ```
//!
//! the same system as `u'`'s with another right-hand side, so `δu'` is the set's own reduced
//! solve ([`super::reduced`], its factors shared) of `f~` and `e~ = -J_D^{-1} ((δJ) u' +
//! δ(J' u))`, and `δλ = (J J^T)^{-1} J (M δu' - f~)` as `λ` is formed, from the solve's
//! residual. `∂τ/∂x δx` is the inverse dynamics' Jacobians ([`super::rnea_derivatives`], all
//! columns in two passes, at the solution's `u'`) times the direction, or a pass over the
//! inverse dynamics' graph along the direction, whichever the graph counts fewer operations
//! for (the Jacobians pay off with many directions on a long or floating tree: solo12 on four
//! feet, talos on two soles; the passes with few on a short arm: the panda's held hand). The
//! contact rows and their rates are differentiated by a pass over their graphs along each
//! seeded direction ([`kane_codegen::Graph::directional`]), never through the solve.
//!
//! **Why these match Pinocchio's `computeConstraintDynamicsDerivatives`** (the KKT solution's
//! derivatives in `q` and `v`, off the manifold too): on the manifold the two accelerations
//! and forces are equal ([`super::constrained`]), so their derivatives along any curve in it
//! are equal: Pinocchio's `∂a/∂q δ + ∂a/∂v δv` with `δv` the speeds' change that keeps the
//! contacts at rest (`J δv + ∂(J v)/∂q δ = 0`, `δv_I = 0` for a position direction). Off the
//! manifold the functions differ (kane's reads `u_D` where the KKT solution projects), and so
//! do their derivatives across it, which a motion on the set never sees.

use super::constrained::dot;
use super::derivatives::{COMPARED_UP_TO, var_of};
use super::recursive::Vars;
use super::reduced::Reduction;
use super::rnea_derivatives::Jacobians;
use crate::derivatives::{array, pairs_by, row_major, several};
use kane_codegen::{Graph, NodeId, Output, Reads, Var, VarKind};

const DOC: &str = "The derivatives of `u'` and of the contact forces along the set's constraint manifold (what a\ncontroller linearizes about a stance), in its independent directions, each matrix row-major\n(row: the acceleration, in the order of [`SPEEDS`], or the force component, in the order of\n[`contact_forces`]; column: the direction):\n\n- `du_dq`, `dforce_dq` (`NU × N_INDEPENDENT`, `N_CONTACT_FORCES × N_INDEPENDENT`): along the\n  configurations the contacts allow, column `k` the tangent direction `δ = [e_k; A e_k]` (the\n  motion of unit independent speed `k`, [`constraint_matrix`]'s `A`; a free base's part in its\n  own axes, Pinocchio's `integrate` convention), the independent speeds held and the dependent\n  ones following (`u_D = A u_I` at every configuration);\n- `du_du`, `dforce_du`: by the independent speeds, the dependent ones following;\n- `du_dw`, `dforce_dw` (`NU × NW`, `N_CONTACT_FORCES × NW`): by the inputs.\n\nThey equal Pinocchio's `computeConstraintDynamicsDerivatives` along the same directions (the\nspeeds' change that keeps the contacts at rest added to a position direction). `q` and `u`\nmust lie on the constraints.";

/// What the derivatives are built from: the tree's variables and `q'` (linear in the speeds),
/// the set's reduction (`M`, `A`, the independent and dependent speeds), its kept contact rows
/// `J` (by tree speed) with their rates `J' u` and `J_D^{-1}`, the inverse dynamics `τ(q, u,
/// u')` in the acceleration variables and its Jacobians at the solution's `u'`
/// ([`super::rnea_derivatives`], every column in two passes), and the solution: `u'` (the module's order) and `λ` (the kept rows').
pub(super) struct Manifold<'a> {
    pub(super) vars: &'a Vars,
    pub(super) q_dot: &'a [NodeId],
    pub(super) reduction: &'a Reduction<'a>,
    pub(super) rows: &'a [Vec<NodeId>],
    pub(super) rates: &'a [NodeId],
    pub(super) jd_inverse: &'a [Vec<NodeId>],
    pub(super) jacobians: &'a Jacobians,
    pub(super) inverse_dynamics: &'a [NodeId],
    pub(super) u_dot: &'a [NodeId],
    pub(super) lambda: &'a [NodeId],
    /// Where the tree's speed `k` stands in the module's `u`.
    pub(super) position: &'a [usize],
}

/// One position or speed direction: the variables' rates along it (`seeds`), the contact rows'
/// change, the tangent direction by tree speed (a position direction's) and the speeds' change.
struct Direction {
    seeds: Vec<(Var, NodeId)>,
    rows: Vec<Vec<NodeId>>,
    tangent: Option<Vec<NodeId>>,
    rates: Vec<NodeId>,
}

/// `δu'` (the module's order) and `δλ` (the kept rows') along one direction.
struct Change {
    u_dot: Vec<NodeId>,
    lambda: Vec<NodeId>,
}

/// `manifold_derivatives`, the forces laid out by `lay_out` (kept rows to `contact_forces`'
/// layout) and named `force_names`, the module's speeds `speeds`.
pub(super) fn output(
    g: &mut Graph,
    x: &Manifold<'_>,
    lay_out: &dyn Fn(&mut Graph, Vec<NodeId>) -> Vec<NodeId>,
    speeds: &[String],
    force_names: &[String],
) -> Output {
    let p = x.reduction.independent.len();
    let nw = x.vars.w.len();
    let mut count = crate::progress::Count::of(2 * p + nw);
    let mut directions: Vec<Direction> = (0..p).map(|k| x.along_position(g, k)).collect();
    directions.extend((0..p).map(|k| x.along_speed(g, k)));
    let d_tau = x.tau_changes(g, &directions);
    let mut changes: Vec<Change> = directions
        .iter()
        .zip(&d_tau)
        .map(|(d, d_tau)| {
            count.next();
            x.change(g, &d.seeds, d_tau, &d.rows, None)
        })
        .collect();
    let (still, zero) = (x.still_rows(g), vec![g.int(0); x.vars.u.len()]);
    changes.extend((0..nw).map(|j| {
        count.next();
        x.change(g, &[], &zero, &still, Some(j))
    }));
    let accelerations: Vec<Vec<NodeId>> = changes.iter().map(|c| c.u_dot.clone()).collect();
    let forces: Vec<Vec<NodeId>> = changes.into_iter().map(|c| lay_out(g, c.lambda)).collect();
    let by = |m: &[Vec<NodeId>], from: usize, to: usize| m[from..to].to_vec();
    let (uq, uu, uw) = (by(&accelerations, 0, p), by(&accelerations, p, 2 * p), by(&accelerations, 2 * p, 2 * p + nw));
    let (fq, fu, fw) = (by(&forces, 0, p), by(&forces, p, 2 * p), by(&forces, 2 * p, 2 * p + nw));
    let (n, nf) = (x.u_dot.len(), force_names.len());
    let entries = [
        row_major(&uq, n),
        row_major(&uu, n),
        row_major(&uw, n),
        row_major(&fq, nf),
        row_major(&fu, nf),
        row_major(&fw, nf),
    ]
    .concat();
    let rows: Vec<String> = speeds.iter().map(|s| format!("{s}'")).collect();
    let (independent, inputs) = (&speeds[..p], &x.vars.inputs[..]);
    let names = [(&rows[..], independent, "q"), (&rows[..], independent, "u"), (&rows[..], inputs, "w")]
        .into_iter()
        .chain([(force_names, independent, "q"), (force_names, independent, "u"), (force_names, inputs, "w")])
        .flat_map(|(r, c, by)| pairs_by(r, c, by))
        .collect();
    let (ni, ncf) = ("N_INDEPENDENT", "N_CONTACT_FORCES");
    let arrays = vec![
        array("du_dq", &format!("NU * {ni}"), n * p, "`∂u'/∂q` along the manifold's position directions"),
        array("du_du", &format!("NU * {ni}"), n * p, "`∂u'/∂u_I`, the dependent speeds following"),
        array("du_dw", "NU * NW", n * nw, "`∂u'/∂w`"),
        array(
            "dforce_dq",
            &format!("{ncf} * {ni}"),
            nf * p,
            "the contact forces' derivatives along the position directions",
        ),
        array("dforce_du", &format!("{ncf} * {ni}"), nf * p, "the contact forces' derivatives by `u_I`"),
        array("dforce_dw", &format!("{ncf} * NW"), nf * nw, "the contact forces' derivatives by `w`"),
    ];
    several("manifold_derivatives", DOC, Reads { u: true, u_dot: false, w: true }, entries, names, arrays)
}

impl Manifold<'_> {
    /// Position direction `k`: `q` at `q' = C(q) δ`, `u_I` held, `δu_D = -J_D^{-1} (δJ) u`.
    fn along_position(&self, g: &mut Graph, k: usize) -> Direction {
        let delta = self.direction(g, k);
        let speed_vars: Vec<Var> = self.vars.u.iter().map(|&u| var_of(g, u)).collect();
        let rate = |v: Var| speed_vars.iter().position(|s| *s == v).map(|k| delta[k]);
        let q_rates = g.substitute(self.q_dot, &rate);
        let coordinates = self.vars.q.iter().map(|&q| var_of(g, q));
        let mut seeds: Vec<(Var, NodeId)> =
            coordinates.zip(q_rates).filter(|&(_, r)| !super::inverse::is_zero(g, r)).collect();
        // The rows read `q` only: their change along the coordinates' seeds is all of it.
        let rows = self.rows_along(g, &seeds);
        let moved: Vec<NodeId> = rows.iter().map(|row| dot(g, row, &self.vars.u)).collect();
        let followed = self.jd_solve(g, &moved);
        let mut rates = vec![g.int(0); self.vars.u.len()];
        for (&d, r) in self.reduction.dependent.iter().zip(followed) {
            rates[d] = g.neg(r);
        }
        seeds.extend(self.speed_seeds(g, &rates));
        Direction { seeds, rows, tangent: Some(delta), rates }
    }

    /// Speed direction `k`: `u_I` by `e_k`, `u_D` by `A e_k` (the rows do not change).
    fn along_speed(&self, g: &mut Graph, k: usize) -> Direction {
        let delta = self.direction(g, k);
        let seeds = self.speed_seeds(g, &delta);
        Direction { seeds, rows: self.still_rows(g), tangent: None, rates: delta }
    }

    /// `∂τ/∂x δx` at the solution's `u'` along each direction, whichever way costs fewer
    /// operations: the Jacobians' columns times the direction (the Jacobians once, then
    /// `n` products per moving speed), or a pass over the inverse dynamics' graph along each
    /// direction. Both are built for a tree of up to [`COMPARED_UP_TO`] speeds and counted
    /// (`Graph::cost`, beyond what `u'` and `λ` take anyway); a larger tree takes the
    /// Jacobians (module doc).
    fn tau_changes(&self, g: &mut Graph, directions: &[Direction]) -> Vec<Vec<NodeId>> {
        let by_jacobians: Vec<Vec<NodeId>> =
            directions.iter().map(|d| self.tau_along(g, d.tangent.as_deref(), &d.rates)).collect();
        if self.vars.u.len() > COMPARED_UP_TO {
            return by_jacobians;
        }
        let u_dot = self.u_dot;
        let at_solution = |v: Var| (v.kind == VarKind::Acceleration).then(|| u_dot[v.index]);
        let by_passes: Vec<Vec<NodeId>> = directions
            .iter()
            .map(|d| {
                let d_tau = g.directional(self.inverse_dynamics, &d.seeds);
                g.substitute(&d_tau, &at_solution)
            })
            .collect();
        let base: Vec<NodeId> = self.u_dot.iter().chain(self.lambda).copied().collect();
        let extra = |g: &Graph, ways: &[Vec<NodeId>]| {
            let with: Vec<NodeId> = base.iter().chain(ways.iter().flatten()).copied().collect();
            g.cost(&with)
        };
        if extra(g, &by_passes) < extra(g, &by_jacobians) { by_passes } else { by_jacobians }
    }

    /// `∂τ/∂x δx` at the solution's `u'` by the Jacobians' columns: along the tangent direction
    /// `delta` (none: `q` held) and the speeds' change `rates`, both by tree speed.
    fn tau_along(&self, g: &mut Graph, delta: Option<&[NodeId]>, rates: &[NodeId]) -> Vec<NodeId> {
        let n = self.vars.u.len();
        let mut moving: Vec<(&Vec<NodeId>, NodeId)> = vec![];
        for (columns, by) in [(&self.jacobians.dq, delta), (&self.jacobians.du, Some(rates))] {
            let Some(by) = by else { continue };
            moving.extend(columns.iter().zip(by.iter().copied()).filter(|&(_, r)| !super::inverse::is_zero(g, r)));
        }
        (0..n)
            .map(|i| {
                let terms: Vec<NodeId> = moving.iter().map(|&(column, r)| g.mul([column[i], r])).collect();
                g.add_kept(terms)
            })
            .collect()
    }

    /// `δu'` and `δλ` along the direction `seeds`, the inverse dynamics changing by `d_tau`
    /// (`∂τ/∂x δx`, `u'` held) and the contact rows by `d_rows` along it (and input `input` by
    /// one): the module doc's system, solved by the set's reduction.
    fn change(
        &self,
        g: &mut Graph,
        seeds: &[(Var, NodeId)],
        d_tau: &[NodeId],
        d_rows: &[Vec<NodeId>],
        input: Option<usize>,
    ) -> Change {
        let n = self.vars.u.len();
        let u_dot = &self.u_dot;
        // f~ = δw + (δJ)^T λ - ∂τ/∂x δx.
        let f: Vec<NodeId> = (0..n)
            .map(|i| {
                let mut terms = vec![g.neg(d_tau[i])];
                if input == Some(i) {
                    terms.push(g.int(1));
                }
                for (row, &l) in d_rows.iter().zip(self.lambda) {
                    if !super::inverse::is_zero(g, row[i]) {
                        terms.push(g.mul([row[i], l]));
                    }
                }
                g.add_kept(terms)
            })
            .collect();
        // e~ = -J_D^{-1} ((δJ) u' + δ(J' u)).
        let solved: Vec<NodeId> = (0..n).map(|k| u_dot[self.position[k]]).collect();
        let d_rates = g.directional(self.rates, seeds);
        let lack: Vec<NodeId> = d_rows
            .iter()
            .zip(d_rates)
            .map(|(row, r)| {
                let ju = dot(g, row, &solved);
                g.add_kept([ju, r])
            })
            .collect();
        let e: Vec<NodeId> = self.jd_solve(g, &lack).into_iter().map(|x| g.neg(x)).collect();
        let solved = self.reduction.solve(g, &f, &e);
        let lambda = super::constrained::forces_from(g, self.rows, &solved.residual);
        Change { u_dot: solved.u, lambda }
    }

    /// The contact rows' derivatives along `seeds` (the rows read `q` only).
    fn rows_along(&self, g: &mut Graph, seeds: &[(Var, NodeId)]) -> Vec<Vec<NodeId>> {
        let n = self.vars.u.len();
        let flat: Vec<NodeId> = self.rows.iter().flatten().copied().collect();
        let d = g.directional(&flat, seeds);
        d.chunks(n).map(<[NodeId]>::to_vec).collect()
    }

    /// The contact rows' change along a direction that holds `q`: none.
    fn still_rows(&self, g: &mut Graph) -> Vec<Vec<NodeId>> {
        let zero = g.int(0);
        self.rows.iter().map(|row| vec![zero; row.len()]).collect()
    }

    /// `J_D^{-1} x`.
    fn jd_solve(&self, g: &mut Graph, x: &[NodeId]) -> Vec<NodeId> {
        self.jd_inverse.iter().map(|row| dot(g, row, x)).collect()
    }

    /// The tangent direction of unit independent speed `k`, `δ = C e_k`, by tree speed.
    fn direction(&self, g: &mut Graph, k: usize) -> Vec<NodeId> {
        let mut delta = vec![g.int(0); self.vars.u.len()];
        delta[self.reduction.independent[k]] = g.int(1);
        for (r, &d) in self.reduction.dependent.iter().enumerate() {
            delta[d] = self.reduction.a[r][k];
        }
        delta
    }

    /// The speeds' variables moving at `rates` (by tree speed), zero rates left out.
    fn speed_seeds(&self, g: &Graph, rates: &[NodeId]) -> Vec<(Var, NodeId)> {
        let moving = |&(_, r): &(Var, NodeId)| !super::inverse::is_zero(g, r);
        self.vars.u.iter().map(|&u| var_of(g, u)).zip(rates.iter().copied()).filter(moving).collect()
    }
}
