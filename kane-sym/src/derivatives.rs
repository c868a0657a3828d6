//! The derivatives a controller calls, as functions of the generated module: their shapes
//! and names (shared by every form), and a `System`'s `u_dot_derivatives` by exact forward
//! mode on its closed-form `u'`. A tree's recursive forms build theirs from the inverse
//! dynamics instead (`tree/derivatives.rs`).

#[cfg(feature = "cas")]
use crate::error::{KaneError, Result};
#[cfg(feature = "cas")]
use kane_codegen::{Accelerations, Equations, Var, VarKind};
use kane_codegen::{NodeId, OutArray, Output, Reads};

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
    let mut columns = |kind: VarKind, count: usize| -> Vec<Vec<NodeId>> {
        (0..count).map(|index| eqs.graph.derivatives(&u_dot, Var { kind, index })).collect()
    };
    let (dq, du, dw) = (columns(VarKind::Coordinate, nq), columns(VarKind::Speed, nu), columns(VarKind::Input, nw));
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
