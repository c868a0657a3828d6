//! The derivatives a controller calls, as functions of the generated module: their shapes
//! and names (shared by every form), and a `System`'s: `u_dot_derivatives` by exact forward
//! mode on its closed-form `u'`, `inverse_dynamics_derivatives` by forward mode on its inverse
//! dynamics, `mass_matrix_inverse` by a dense `L^T D L` of its mass matrix. A tree's recursive
//! forms build theirs from the recursions instead (`tree/derivatives.rs`).

#[cfg(feature = "cas")]
use crate::error::{KaneError, Result};
#[cfg(feature = "cas")]
use kane_codegen::{Accelerations, Equations, Var, VarKind};
use kane_codegen::{Graph, NodeId, OutArray, Output, Reads};

#[cfg(feature = "cas")]
const SYSTEM_U_DOT_DERIVATIVES_DOC: &str = "The forward dynamics' Jacobians at `(q, u, w)`: `∂u'/∂q` (`NU × NQ`), `∂u'/∂u` (`NU × NU`) and\n`∂u'/∂w` (`NU × NW`), row-major (row: the acceleration, in the order of [`SPEEDS`]; column: the\ncoordinate, the speed or the input): exact derivatives of the closed-form [`u_dot`].";

#[cfg(feature = "cas")]
/// `u_dot_derivatives` of a `System` whose `u'` is in closed form and free of constraints:
/// each column the exact derivative of `u'` by one variable (forward mode on the graph).
pub(crate) fn system_u_dot_derivatives(eqs: &mut Equations) -> Result<Output> {
    let Accelerations::Explicit(u_dot) = &eqs.u_dot else {
        return Err(KaneError::Unsupported {
            what: format!(
                "`u_dot_derivatives` of `{}`: its u' is solved numerically; they need its closed form (`Inversion::Symbolic`)",
                eqs.name
            ),
        });
    };
    let u_dot = u_dot.clone();
    let (nq, nu, nw) = (eqs.coordinates.len(), eqs.speeds.len(), eqs.inputs.len());
    let kinds = [(VarKind::Coordinate, nq), (VarKind::Speed, nu), (VarKind::Input, nw)];
    let [dq, du, dw] = columns_by(&mut eqs.graph, &u_dot, kinds);
    let entries = [dq, du, dw].iter().flat_map(|c| row_major(c, nu)).collect();
    let rows: Vec<String> = eqs.speeds.iter().map(|s| format!("{s}'")).collect();
    let names = [("q", &eqs.coordinates), ("u", &eqs.speeds), ("w", &eqs.inputs)]
        .iter()
        .flat_map(|(by, cols)| pairs_by(&rows, cols, by))
        .collect();
    let arrays = vec![
        array("du_dq", "NU * NQ", nu * nq, "`∂u'/∂q`"),
        array("du_du", "NU * NU", nu * nu, "`∂u'/∂u`"),
        array("du_dw", "NU * NW", nu * nw, "`∂u'/∂w`"),
    ];
    let reads = Reads { u: true, u_dot: false, w: true };
    Ok(several("u_dot_derivatives", SYSTEM_U_DOT_DERIVATIVES_DOC, reads, entries, names, arrays))
}

#[cfg(feature = "cas")]
const SYSTEM_MASS_MATRIX_INVERSE_DOC: &str = "The inverse of the mass matrix, `M(q)^{-1}`, row-major over [`SPEEDS`] (symmetric), by an\n`L^T D L` factorization of [`mass_matrix`] in the generated code.";
#[cfg(feature = "cas")]
const SYSTEM_INVERSE_DYNAMICS_DERIVATIVES_DOC: &str = "The inverse dynamics' Jacobians at `(q, u, u_dot)`: `∂τ/∂q` (`NU × NQ`), `∂τ/∂u` and\n`∂τ/∂u' = M` (`NU × NU`), row-major (row: the input, in the order of [`INPUTS`]; column: the\ncoordinate, the speed or the acceleration): exact derivatives of [`inverse_dynamics`].";

/// The entries of the output `name` of `eqs` (derived for the derivatives if not asked for).
#[cfg(feature = "cas")]
fn entries_of(eqs: &Equations, name: &str) -> Vec<NodeId> {
    let output = eqs.outputs.iter().find(|o| o.name == name);
    output.expect("derived for the derivatives").entries.clone()
}

/// `mass_matrix_inverse` of a `System` without constraints, by one `L^T D L` of its
/// [`mass_matrix`](crate::JointSpace::mass_matrix) (the tree's factorization with every speed
/// the child of the one before: a dense `M`). `M` is positive definite (the model passed the
/// regularity check), so no pivoting is needed.
#[cfg(feature = "cas")]
pub(crate) fn system_mass_matrix_inverse(eqs: &mut Equations) -> Output {
    let m = entries_of(eqs, "mass_matrix");
    let chain: Vec<Option<usize>> = (0..eqs.speeds.len()).map(|k| k.checked_sub(1)).collect();
    let inverse = inverse_columns(&mut eqs.graph, &chain, &m);
    mass_matrix_inverse(&inverse, &eqs.speeds, SYSTEM_MASS_MATRIX_INVERSE_DOC)
}

/// `M^{-1}`'s columns: unit vectors solved by the `L^T D L` factors of `m` over the tree of
/// speeds `parents` (a chain for a dense `M`), one factorization for every column.
pub(crate) fn inverse_columns(g: &mut Graph, parents: &[Option<usize>], m: &[NodeId]) -> Vec<Vec<NodeId>> {
    let n = parents.len();
    let (zero, one) = (g.int(0), g.int(1));
    let factors = crate::tree::tree_factor(g, parents, m);
    (0..n)
        .map(|k| {
            let unit: Vec<NodeId> = (0..n).map(|i| if i == k { one } else { zero }).collect();
            crate::tree::tree_solve_factored(g, parents, &factors, &unit)
        })
        .collect()
}

/// The `mass_matrix_inverse` function from `M^{-1}`'s columns: symmetric, so each entry is
/// taken from the upper triangle and the two halves share their nodes.
pub(crate) fn mass_matrix_inverse(inverse: &[Vec<NodeId>], speeds: &[String], doc: &str) -> Output {
    let n = speeds.len();
    let entries = (0..n * n).map(|k| (k / n, k % n)).map(|(r, c)| inverse[r.max(c)][r.min(c)]).collect();
    let names = speeds.iter().flat_map(|r| speeds.iter().map(move |c| format!("Minv[{r}][{c}]"))).collect();
    let (name, len) = ("mass_matrix_inverse".into(), "NU * NU".into());
    Output { name, doc: doc.into(), reads: Reads::default(), len, entries, entry_names: names, arrays: vec![] }
}

/// The derivatives of `f` by every variable of each `(kind, count)`, a column per variable
/// (forward mode on the graph), each variable one item of the stage's progress count.
#[cfg(feature = "cas")]
fn columns_by(g: &mut Graph, f: &[NodeId], kinds: [(VarKind, usize); 3]) -> [Vec<Vec<NodeId>>; 3] {
    let mut count = crate::progress::Count::of(kinds.iter().map(|(_, n)| n).sum());
    kinds.map(|(kind, n)| {
        let mut column = |index| {
            count.next();
            g.derivatives(f, Var { kind, index })
        };
        (0..n).map(&mut column).collect()
    })
}

/// `inverse_dynamics_derivatives` of a `System` whose inputs are its speeds' efforts: each
/// column the exact derivative of [`inverse_dynamics`](crate::JointSpace::inverse_dynamics) by
/// one coordinate, speed or acceleration (forward mode on the graph).
#[cfg(feature = "cas")]
pub(crate) fn system_inverse_dynamics_derivatives(eqs: &mut Equations) -> Output {
    let tau = entries_of(eqs, "inverse_dynamics");
    let (nq, nu) = (eqs.coordinates.len(), eqs.speeds.len());
    let kinds = [(VarKind::Coordinate, nq), (VarKind::Speed, nu), (VarKind::Acceleration, nu)];
    let [dq, du, da] = columns_by(&mut eqs.graph, &tau, kinds);
    let rows = tau.len();
    let entries = [dq, du, da].iter().flat_map(|c| row_major(c, rows)).collect();
    let accelerations: Vec<String> = eqs.speeds.iter().map(|s| format!("{s}'")).collect();
    let names = [("q", &eqs.coordinates), ("u", &eqs.speeds), ("u_dot", &accelerations)]
        .iter()
        .flat_map(|(by, cols)| pairs_by(&eqs.inputs, cols, by))
        .collect();
    let arrays = vec![
        array("dtau_dq", "NU * NQ", nu * nq, "`∂τ/∂q`"),
        array("dtau_du", "NU * NU", nu * nu, "`∂τ/∂u`"),
        array("dtau_da", "NU * NU", nu * nu, "`∂τ/∂u'`, the mass matrix"),
    ];
    let reads = Reads { u: true, u_dot: true, w: false };
    several("inverse_dynamics_derivatives", SYSTEM_INVERSE_DYNAMICS_DERIVATIVES_DOC, reads, entries, names, arrays)
}

/// Columns (each `rows` long) as one row-major matrix.
pub(crate) fn row_major(columns: &[Vec<NodeId>], rows: usize) -> Vec<NodeId> {
    (0..rows).flat_map(|r| columns.iter().map(move |c| c[r])).collect()
}

/// `d{r}/d{by}[{c}]` for every pair, row-major.
pub(crate) fn pairs_by(rows: &[String], cols: &[String], by: &str) -> Vec<String> {
    rows.iter().flat_map(|r| cols.iter().map(move |c| format!("d{r}/d{by}[{c}]"))).collect()
}

/// One output array: its argument's name, its length (a constant expression of the module
/// and its value) and what it holds.
pub(crate) fn array(name: &str, len: &str, count: usize, doc: &str) -> OutArray {
    OutArray { name: name.into(), len: len.into(), count, doc: format!("{doc}, row-major, `{len}`") }
}

/// One output array that is a vector: as [`array`], without a layout to state.
pub(crate) fn vector(name: &str, len: &str, count: usize, doc: &str) -> OutArray {
    OutArray { name: name.into(), len: len.into(), count, doc: doc.into() }
}

/// A function writing several arrays, `entries` holding them one after another.
pub(crate) fn several(
    name: &str,
    doc: &str,
    reads: Reads,
    entries: Vec<NodeId>,
    entry_names: Vec<String>,
    arrays: Vec<OutArray>,
) -> Output {
    let len = arrays.iter().map(|a| format!("({})", a.len)).collect::<Vec<_>>().join(" + ");
    Output { name: name.into(), doc: doc.into(), reads, len, entries, entry_names, arrays }
}
