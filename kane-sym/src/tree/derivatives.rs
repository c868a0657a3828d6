//! The dynamics' derivatives a controller calls (iLQR, MPC, estimators): the inverse
//! dynamics' Jacobians, the forward dynamics' and `M^{-1}`, on the graph of the tree's other
//! functions.
//!
//! - **Inverse dynamics** `τ(q, u, u')` (the recursive Newton–Euler sums, `rnea.rs`):
//!   `∂τ/∂q` and `∂τ/∂u` by the analytic recursions, every column in one forward and one
//!   backward pass (`rnea_derivatives.rs`); `∂τ/∂u' = M` (the
//!   composite inertias); `∂τ/∂q` in the **tangent space**: column `k` is the derivative
//!   along `q' = C(q) u` with `u = e_k`, `Σ_i ∂τ/∂q_i C_ik`. For joints `C = I`; for a free
//!   base it is the base's local perturbation `q ⊕ δ` (`p + R δ_v`, `Q ⊗ (1, δ_ω / 2)`, `δ`
//!   in the base's axes), Pinocchio's convention for its free flyer (`integrate(q, v)`), so
//!   `∂τ/∂q` is `NU × NU` like Pinocchio's `computeRNEADerivatives`.
//! - **Forward dynamics** `u'(q, u, w)`: `τ(q, u, u'(q, u, w)) = w` holds at every state, so
//!   differentiating it, `∂τ/∂x + M ∂u'/∂x = ∂w/∂x`: `∂u'/∂q = -M^{-1} ∂τ/∂q`,
//!   `∂u'/∂u = -M^{-1} ∂τ/∂u` (both at `u' = u'(q, u, w)`), and `∂u'/∂w = M^{-1}` (each input
//!   is its speed's generalized force). This is how Pinocchio's `computeABADerivatives` is
//!   built too; each column is one more solve by the tree's `L^T D L` factors, which `u'`
//!   already has on the graph.
//!
//! The analytic recursions are the form for every tree; a tree of up to [`COMPARED_UP_TO`]
//! speeds is also derived by forward mode over `rnea`'s graph (a pass per column over the
//! bodies beyond its joint and their ancestors), and each function keeps the form of fewer
//! operations: forward mode's passes are short on a small tree. The recursions took `∂τ` to
//! 37-61 % fewer operations on the floating robots and the long arms (panda 15,340 to 8,567,
//! talos_reduced floating 98,792 to 41,274); forward mode stays on the UR5's and the fixed
//! solo12's `u_dot_derivatives` (BENCHMARKS.md).

use super::bodies::Bodies;
use super::local::Local;
use super::ltdl::{tree_factor, tree_solve_factored};
use super::recursive::Vars;
use super::rnea::rnea;
use super::rnea_derivatives::rnea_derivatives;
use crate::derivatives::{array, inverse_columns, mass_matrix_inverse, pairs_by, row_major, several};
use crate::error::Result;
use crate::joint_space::JointSpace;
use crate::progress::Count;
use kane_codegen::{Graph, Node, NodeId, Output, Reads, Var};

const MASS_MATRIX_INVERSE_DOC: &str = "The inverse of the mass matrix, `M(q)^{-1}`, row-major over [`SPEEDS`] (symmetric): `∂u'/∂w`\nfor joint efforts, by the tree's `L^T D L` factors (Pinocchio's `computeMinverse`).";
const INVERSE_DYNAMICS_DERIVATIVES_DOC: &str = "The inverse dynamics' Jacobians at `(q, u, u_dot)`: `∂τ/∂q`, `∂τ/∂u` and `∂τ/∂u' = M`, each\n`NU × NU`, row-major (row: the input, in the order of [`INPUTS`]; column: the speed, in the\norder of [`SPEEDS`]). `∂τ/∂q` is in the tangent space: column `k` is the derivative along\n`q' = C(q) u` with `u` the `k`-th unit speed (for a free base the local perturbation\n`q ⊕ δ`, `δ` in the base's axes, as Pinocchio's `computeRNEADerivatives`).";
const U_DOT_DERIVATIVES_DOC: &str = "The forward dynamics' Jacobians at `(q, u, w)`: `∂u'/∂q` and `∂u'/∂u` (`NU × NU`) and `∂u'/∂w`\n(`NU × NW`), row-major (row: the acceleration, in the order of [`SPEEDS`]; column: the speed or the\ninput). From `τ(q, u, u') = w`: `∂u'/∂q = -M^{-1} ∂τ/∂q`, `∂u'/∂u = -M^{-1} ∂τ/∂u`,\n`∂u'/∂w = M^{-1}`. `∂u'/∂q` is in the tangent space, as in [`inverse_dynamics_derivatives`]\n(Pinocchio's `computeABADerivatives`).";

/// What the derivatives are built from: the tree's variables and local quantities, and the
/// mass matrix, `u'` and `q'` already on the graph.
pub(super) struct Parts<'a> {
    pub(super) bodies: &'a Bodies,
    pub(super) kin: &'a Local,
    pub(super) vars: &'a Vars,
    pub(super) parents: &'a [Option<usize>],
    pub(super) mass: &'a [NodeId],
    pub(super) u_dot: &'a [NodeId],
    pub(super) q_dot: &'a [NodeId],
}

/// The derivative functions `wanted` asks for, in the order `mass_matrix_inverse`,
/// `inverse_dynamics_derivatives`, `u_dot_derivatives`.
pub(super) fn outputs(g: &mut Graph, wanted: JointSpace, x: &Parts) -> Result<Vec<Output>> {
    let mut out = vec![];
    if !wanted.any_derivative() {
        return Ok(out);
    }
    let n = x.vars.u.len();
    let inverse = inverse_columns(g, x.parents, x.mass);
    if wanted.mass_matrix_inverse {
        out.push(mass_matrix_inverse(&inverse, &x.vars.speeds, MASS_MATRIX_INVERSE_DOC));
    }
    // The candidates: the analytic recursions, and forward mode where the tree is small
    // enough for both (`COMPARED_UP_TO`); each function keeps the one of fewer operations.
    let mut candidates = vec![columns(g, x, Method::Analytic)?];
    if n <= COMPARED_UP_TO {
        candidates.push(columns(g, x, Method::Forward)?);
    }
    if wanted.inverse_dynamics_derivatives {
        let built: Vec<Output> = candidates.iter().map(|c| inverse_dynamics_derivatives(x, c)).collect();
        out.push(cheapest(g, built));
    }
    if wanted.u_dot_derivatives {
        let built: Vec<Output> = candidates.iter().map(|c| u_dot_derivatives(g, x, c, &inverse)).collect();
        out.push(cheapest(g, built));
    }
    Ok(out)
}

/// The output of `built` whose entries cost the fewest operations (`Graph::cost`).
fn cheapest(g: &Graph, built: Vec<Output>) -> Output {
    built.into_iter().min_by_key(|o| g.cost(&o.entries)).expect("at least one candidate")
}

/// `inverse_dynamics_derivatives` from `columns`: `∂τ/∂q`, `∂τ/∂u` and `M`.
fn inverse_dynamics_derivatives(x: &Parts, columns: &Columns) -> Output {
    let n = x.vars.u.len();
    let arrays = [&columns.dq, &columns.du].map(|cols| row_major(cols, n));
    let mut entries: Vec<NodeId> = arrays.iter().flatten().copied().collect();
    entries.extend_from_slice(x.mass);
    let rows = &x.vars.inputs;
    let names = ["q", "u", "u_dot"].iter().flat_map(|by| pairs_by(rows, &x.vars.speeds, by)).collect();
    let arrays = vec![
        array("dtau_dq", "NU * NU", n * n, "`∂τ/∂q` (tangent space)"),
        array("dtau_du", "NU * NU", n * n, "`∂τ/∂u`"),
        array("dtau_da", "NU * NU", n * n, "`∂τ/∂u'`, the mass matrix"),
    ];
    let reads = Reads { u: true, u_dot: true, w: false };
    several("inverse_dynamics_derivatives", INVERSE_DYNAMICS_DERIVATIVES_DOC, reads, entries, names, arrays)
}

/// `u_dot_derivatives`: `-M^{-1}` times the inverse dynamics' columns at `u' = u'(q, u, w)`,
/// and `M^{-1}` for the inputs.
fn u_dot_derivatives(g: &mut Graph, x: &Parts, columns: &Columns, inverse: &[Vec<NodeId>]) -> Output {
    let n = x.vars.u.len();
    let accelerations: Vec<(Var, NodeId)> =
        x.vars.u_dot.iter().map(|a| var_of(g, *a)).zip(x.u_dot.iter().copied()).collect();
    let at = |v: Var| accelerations.iter().find(|(a, _)| *a == v).map(|(_, id)| *id);
    let zero = g.int(0);
    let factors = tree_factor(g, x.parents, x.mass);
    // A column `M [shift; 0]` solves to `[shift; 0]` itself.
    let solved = |g: &mut Graph, cols: &[Vec<NodeId>], shifts: &[Option<[NodeId; 3]>]| -> Vec<Vec<NodeId>> {
        // One pass over the graph for every column.
        let flat: Vec<NodeId> = cols.iter().flatten().copied().collect();
        let at_u_dot = g.substitute(&flat, &at);
        at_u_dot
            .chunks(n)
            .zip(shifts)
            .map(|(c, shift)| {
                if let Some(shift) = shift {
                    return (0..n).map(|r| if r < 3 { g.neg(shift[r]) } else { zero }).collect();
                }
                let minus: Vec<NodeId> = c.iter().map(|e| g.neg(*e)).collect();
                tree_solve_factored(g, x.parents, &factors, &minus)
            })
            .collect()
    };
    let (by_q, by_u) = (solved(g, &columns.dq, &columns.shift_q), solved(g, &columns.du, &columns.shift_u));
    let mut entries = row_major(&by_q, n);
    entries.extend(row_major(&by_u, n));
    // ∂u'/∂w = M^{-1} (n × NW with NW = n: one input per speed).
    let nw = x.vars.inputs.len();
    entries.extend((0..n * nw).map(|k| (k / nw, k % nw)).map(|(r, c)| inverse[r.max(c)][r.min(c)]));
    let rows: Vec<String> = x.vars.speeds.iter().map(|s| format!("{s}'")).collect();
    let names = [("q", &x.vars.speeds), ("u", &x.vars.speeds), ("w", &x.vars.inputs)]
        .iter()
        .flat_map(|(by, cols)| pairs_by(&rows, cols, by))
        .collect();
    let arrays = vec![
        array("du_dq", "NU * NU", n * n, "`∂u'/∂q` (tangent space)"),
        array("du_du", "NU * NU", n * n, "`∂u'/∂u`"),
        array("du_dw", "NU * NW", n * nw, "`∂u'/∂w`"),
    ];
    let reads = Reads { u: true, u_dot: false, w: true };
    several("u_dot_derivatives", U_DOT_DERIVATIVES_DOC, reads, entries, names, arrays)
}

/// The largest tree whose derivatives are built both ways, the analytic recursions and
/// forward mode, each function keeping the cheaper: forward mode's pass per column is short on
/// a small tree (the UR5's `u_dot_derivatives` 6,265 operations against 6,526, 1,561 against
/// 1,760 ns; the fixed solo12's 6,485 against 8,058), and building it costs such a tree little
/// (0.1 s); above, the recursions won on every robot measured (BENCHMARKS.md, "Derivatives:
/// operations per call"), by 37-61 % on the floating ones, where forward mode's passes are
/// long. A contact set's `manifold_derivatives` compares its two ways up to the same size.
pub(crate) const COMPARED_UP_TO: usize = 20;

/// How `∂τ/∂q` and `∂τ/∂u` are formed.
#[derive(Clone, Copy)]
enum Method {
    /// The analytic recursions ([`super::rnea_derivatives`]): two passes for every column.
    Analytic,
    /// Forward mode on `rnea`'s graph: a pass per column over the bodies it reaches.
    Forward,
}

/// `∂τ/∂q` (tangent space) and `∂τ/∂u` by `method`, but for a free base's orientation and
/// linear velocity, whose columns are `M [shift; 0]` ([`base_columns`]) and cheaper so.
fn columns(g: &mut Graph, x: &Parts, method: Method) -> Result<Columns> {
    let n = x.vars.u.len();
    let (dq, du) = match method {
        Method::Analytic => {
            let jacobians = rnea_derivatives(g, x.bodies, x.kin, &x.vars.u, &x.vars.u_dot)?;
            (jacobians.dq, jacobians.du)
        }
        Method::Forward => {
            let tau = rnea(g, x.bodies, x.kin, &x.vars.u, &x.vars.u_dot)?;
            let base = super::quaternion::BASE_QUATERNION;
            let quaternion = |i: usize| x.bodies.floating && (base..base + 4).contains(&i);
            let mut count = Count::of(x.vars.q.len() + n);
            let dq = tangent_columns(g, &tau, x, &quaternion, &mut count);
            (dq, speed_columns(g, &tau, &x.vars.u, x.bodies.floating, &mut count))
        }
    };
    let mut out = Columns { dq, du, shift_q: vec![None; n], shift_u: vec![None; n] };
    if x.bodies.floating {
        let zero = vec![g.int(0); n];
        let (velocity, acceleration) = super::rnea::root_motion(g, x.bodies, x.kin, &x.vars.u, &zero)?;
        let gamma = acceleration.linear; // R^T (-g), at zero acceleration
        for (i, (column, shift)) in base_columns(g, x.mass, gamma).into_iter().enumerate() {
            (out.dq[3 + i], out.shift_q[3 + i]) = (column, Some(shift));
        }
        for (i, (column, shift)) in base_columns(g, x.mass, velocity.angular).into_iter().enumerate() {
            (out.du[i], out.shift_u[i]) = (column, Some(shift));
        }
    }
    Ok(out)
}

/// `∂τ/∂q` (tangent space) and `∂τ/∂u` by columns; where a column is `M [shift; 0]` (a free
/// base's, [`base_columns`]), its `shift`, which is all `-M^{-1}` of it takes.
struct Columns {
    dq: Vec<Vec<NodeId>>,
    du: Vec<Vec<NodeId>>,
    shift_q: Vec<Option<[NodeId; 3]>>,
    shift_u: Vec<Option<[NodeId; 3]>>,
}

/// A free base's columns of `∂τ/∂q` (orientation) or `∂τ/∂u` (linear velocity), from `M`
/// alone. `τ` reads the base's orientation only through gravity in its axes, `γ = R^T (-g)`,
/// which is added to the base's linear acceleration; rotating the base by `δθ` (in its axes)
/// turns `γ` into `γ + γ × δθ`. And `τ` reads the base's linear velocity `v` (holding `u'`)
/// only through the classical acceleration of every point, `v' + ω × v` for the base's origin,
/// which a change `δv` shifts by `ω × δv` for every point alike (a Galilean boost changes no
/// force). Either is a change of the base's linear acceleration by `c × e_i` (`c = γ` or `ω`),
/// so column `i` is `Σ_l M[:, l] (c × e_i)_l` over the three linear speeds: `3 n` products
/// where forward mode would pass over the whole tree. Each column with its shift `c × e_i`.
fn base_columns(g: &mut Graph, mass: &[NodeId], c: [NodeId; 3]) -> [(Vec<NodeId>, [NodeId; 3]); 3] {
    let n = (mass.len() as f64).sqrt() as usize;
    let zero = g.int(0);
    let minus: [NodeId; 3] = c.map(|x| g.neg(x));
    // c × e_x = (0, c_z, -c_y), c × e_y = (-c_z, 0, c_x), c × e_z = (c_y, -c_x, 0).
    let shifts = [[zero, c[2], minus[1]], [minus[2], zero, c[0]], [c[1], minus[0], zero]];
    shifts.map(|shift| {
        let column = (0..n)
            .map(|r| {
                let terms: Vec<NodeId> = (0..3).map(|l| g.mul([mass[r * n + l], shift[l]])).collect();
                g.add(terms)
            })
            .collect();
        (column, shift)
    })
}

/// `∂f/∂q` along each speed's tangent direction (forward mode): column `k` is
/// `Σ_i ∂f/∂q_i C_ik` with `C_ik = ∂q'_i/∂u_k` (the kinematic equations are linear in the
/// speeds). Coordinates `skip` names are left out (their columns are made otherwise:
/// [`columns`]). Each coordinate is one item of `count`.
fn tangent_columns(
    g: &mut Graph,
    f: &[NodeId],
    x: &Parts,
    skip: &dyn Fn(usize) -> bool,
    count: &mut Count,
) -> Vec<Vec<NodeId>> {
    let coordinates: Vec<Var> = x.vars.q.iter().map(|q| var_of(g, *q)).collect();
    let zero = vec![g.int(0); f.len()];
    let by_coordinate: Vec<Vec<NodeId>> = coordinates
        .into_iter()
        .enumerate()
        .map(|(i, v)| {
            count.next();
            if skip(i) { zero.clone() } else { g.derivatives(f, v) }
        })
        .collect();
    let mut columns = vec![];
    for u in &x.vars.u {
        let c = g.derivatives(x.q_dot, var_of(g, *u));
        let column = (0..f.len())
            .map(|r| {
                let terms: Vec<NodeId> = (0..c.len()).map(|i| g.mul([by_coordinate[i][r], c[i]])).collect();
                g.add(terms)
            })
            .collect();
        columns.push(column);
    }
    columns
}

/// `∂f/∂u`, one column per speed (forward mode; a free base's linear speeds left empty when
/// `skip_base`: [`columns`] makes them). Each speed is one item of `count`.
fn speed_columns(g: &mut Graph, f: &[NodeId], u: &[NodeId], skip_base: bool, count: &mut Count) -> Vec<Vec<NodeId>> {
    let speeds: Vec<Var> = u.iter().map(|u| var_of(g, *u)).collect();
    let column = |(k, v): (usize, Var)| {
        count.next();
        if skip_base && k < 3 { vec![] } else { g.derivatives(f, v) }
    };
    speeds.into_iter().enumerate().map(column).collect()
}

/// The variable a node of [`Vars`] is.
pub(super) fn var_of(g: &Graph, id: NodeId) -> Var {
    match g.node(id) {
        Node::Var(v) => *v,
        other => unreachable!("a declared variable is a variable node, not {other:?}"),
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Form, Inertial, JointType, Origin, Tree};
    use crate::generate::Options;
    use crate::joint_space::JointSpace;
    use kane_codegen::{Var, VarKind};

    /// A pendulum on a cart: `∂u'/∂q` and `∂u'/∂u` against central differences of `u'` on
    /// the graph, and `∂u'/∂w` times `M` against the identity.
    #[test]
    fn the_forward_dynamics_derivatives_are_those_of_u_dot() {
        let mut tree = Tree::new("cart_pole", "ground").unwrap();
        let cart =
            tree.joint("slide", JointType::Prismatic, tree.root(), Origin::identity(), [1, 0, 0], "cart").unwrap();
        tree.inertial(cart, Inertial::point(2, Origin::identity()).unwrap()).unwrap();
        let pole = tree.joint("swing", JointType::Revolute, cart, Origin::identity(), [0, 1, 0], "pole").unwrap();
        tree.inertial(pole, Inertial::point(1, Origin::xyz([0.0, 0.0, -0.5]).unwrap()).unwrap()).unwrap();
        let joint_space = JointSpace { u_dot_derivatives: true, mass_matrix: true, ..JointSpace::default() };
        let options = Options { joint_space, ..Options::default() };
        let eqs = tree.derive(Form::Recursive, &options).unwrap().equations().clone();
        let kane_codegen::Accelerations::Explicit(u_dot) = &eqs.u_dot else { panic!("closed form") };
        let d = eqs.outputs.iter().find(|o| o.name == "u_dot_derivatives").unwrap();
        let state = [0.3, 1.1, -0.7, 0.4, 2.0, -1.5];
        let at = |s: [f64; 6]| {
            move |v: Var| match v.kind {
                VarKind::Coordinate => s[v.index],
                VarKind::Speed => s[2 + v.index],
                VarKind::Input => s[4 + v.index],
                _ => 0.0,
            }
        };
        let exact = eqs.graph.eval(&d.entries, &at(state));
        // Central differences: error h^2 |u'''| / 6 ≈ 1e-11 at h = 1e-5, plus rounding
        // ε |u'| / h ≈ 1e-11; 1e-8 leaves two orders of margin.
        let h = 1e-5;
        for (block, offset) in [(0, 0), (1, 2), (2, 4)] {
            for c in 0..2 {
                let (mut plus, mut minus) = (state, state);
                plus[offset + c] += h;
                minus[offset + c] -= h;
                let (up, down) = (eqs.graph.eval(u_dot, &at(plus)), eqs.graph.eval(u_dot, &at(minus)));
                for r in 0..2 {
                    let numeric = (up[r] - down[r]) / (2.0 * h);
                    let e = exact[block * 4 + r * 2 + c];
                    assert!((e - numeric).abs() < 1e-8, "block {block} ({r}, {c}): {e} vs {numeric}");
                }
            }
        }
    }

    /// The analytic recursions against forward mode, two formulations of the same Jacobians,
    /// on a tree with every kind of speed: a free base, a damped revolute joint placed off the
    /// base's axes, a prismatic one, a ball joint and a revolute joint beyond it, at a state
    /// with every coordinate, speed and acceleration nonzero (the quaternions of unit norm).
    /// A free base's orientation and linear-velocity columns are `base_columns`' in both, so
    /// they are not compared here (`tests/derivatives.rs` checks them against Pinocchio).
    /// Both are exact derivatives evaluated in `f64` over a few thousand operations: rounding
    /// is about `1e-14` of the largest entry; `1e-11` of it is the bound, three orders above
    /// that and far below any wrong term (dropping one term of the recursions, the subtree
    /// wrench carried by a column's axis, misses by 18 on an entry of 0.2).
    #[test]
    fn the_analytic_recursions_equal_forward_mode() {
        use super::super::bodies::Bodies;
        use super::super::crba::mass_matrix;
        use super::super::local::local;
        use super::super::quaternion::q_dot;
        use super::super::recursive::declare;
        use super::{Method, Parts, columns};
        let mut tree = Tree::new("mixed", "torso").unwrap();
        tree.float_root(true);
        let o = |x: f64, z: f64| Origin::xyz_rpy([x, 0.1, z], [0.3, -0.2, 0.5]).unwrap();
        let inertial = |m: i64| Inertial::new(m, o(0.05, -0.1), [0.3, 0.01, 0.02, 0.25, -0.03, 0.2]).unwrap();
        let torso = tree.root();
        tree.inertial(torso, inertial(4)).unwrap();
        let arm = tree.joint("shoulder", JointType::Revolute, torso, o(0.2, 0.1), [0, 1, 0], "arm").unwrap();
        tree.inertial(arm, inertial(2)).unwrap().damping(arm, 0.5).unwrap();
        let slide = tree.joint("slide", JointType::Prismatic, arm, o(0.0, -0.4), [1, 0, 0], "sleeve").unwrap();
        tree.inertial(slide, inertial(1)).unwrap();
        let ball = tree.spherical("hip", torso, o(-0.1, -0.3), "thigh").unwrap();
        tree.inertial(ball, inertial(3)).unwrap();
        let knee = tree.joint("knee", JointType::Revolute, ball, o(0.0, -0.5), [0, 1, 1], "shin").unwrap();
        tree.inertial(knee, inertial(2)).unwrap();
        let bodies: Bodies = tree.bodies();
        let mut g = kane_codegen::Graph::new();
        let vars = declare(&mut g, &bodies, &[], None);
        let kin = local(&mut g, &bodies, &vars.q, &vars.parameters).unwrap();
        let mass = mass_matrix(&mut g, &bodies, &kin);
        let q_dot = q_dot(&mut g, &bodies, &kin, &vars.q, &vars.u);
        let parents = super::super::ltdl::parents(&bodies);
        let parts = Parts {
            bodies: &bodies,
            kin: &kin,
            vars: &vars,
            parents: &parents,
            mass: &mass,
            u_dot: &[],
            q_dot: &q_dot,
        };
        let (analytic, forward) =
            (columns(&mut g, &parts, Method::Analytic).unwrap(), columns(&mut g, &parts, Method::Forward).unwrap());
        let (nq, nu) = (vars.q.len(), vars.u.len());
        // The base's quaternion and the ball's (each four coordinates, `x y z w`), unit norm.
        let quaternions: Vec<usize> = (0..nq).filter(|&i| vars.coordinates[i].ends_with("_qx")).collect();
        let value = move |v: Var| {
            let k = v.index as f64;
            match v.kind {
                VarKind::Coordinate => {
                    let at = quaternions.iter().find(|&&s| (s..s + 4).contains(&v.index));
                    at.map_or(0.3 + 0.17 * k, |&s| [0.1, -0.5, 0.7, 0.5][v.index - s])
                }
                VarKind::Speed => 0.9 - 0.23 * k,
                VarKind::Acceleration => -0.4 + 0.31 * k,
                _ => 0.0,
            }
        };
        for (name, a, f) in [("dq", &analytic.dq, &forward.dq), ("du", &analytic.du, &forward.du)] {
            let (a, f): (Vec<_>, Vec<_>) =
                (a.iter().flatten().copied().collect(), f.iter().flatten().copied().collect());
            let (a, f) = (g.eval(&a, &value), g.eval(&f, &value));
            let scale = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(scale > 1.0, "{name}: the state exercises the terms (largest entry {scale})");
            for (k, (x, y)) in a.iter().zip(&f).enumerate() {
                assert!((x - y).abs() <= 1e-11 * scale, "{name}[{}][{}]: {x} vs {y}", k / nu, k % nu);
            }
        }
    }
}
