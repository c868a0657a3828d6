//! The tree's `L^T D L` factorization of the mass matrix and the solve by it (Featherstone's
//! LTDL): `M_ij` is zero unless one of `i`, `j` is an ancestor of the other, and the factors
//! keep that sparsity (no fill-in), so the work is the sum over speeds of their depth
//! squared, not `n^3 / 6`.

use super::bodies::Bodies;
use super::local::base_sizes;
use super::spatial::Ring;
use kane_codegen::{Graph, NodeId};

/// Each speed's parent speed in the tree (`None` at the root): the base speeds in a chain,
/// a joint's the last speed of the body it is mounted on.
pub(crate) fn parents(bodies: &Bodies) -> Vec<Option<usize>> {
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
pub(crate) fn tree_solve(g: &mut Graph, parent: &[Option<usize>], m: &[NodeId], b: &[NodeId]) -> Vec<NodeId> {
    let factors = tree_factor(g, parent, m);
    tree_solve_factored(g, parent, &factors, b)
}

/// [`tree_solve`] by factors [`tree_factor`] made already: many right-hand sides, one
/// factorization.
pub(crate) fn tree_solve_factored(
    g: &mut Graph,
    parent: &[Option<usize>],
    (h, inverse): &(Vec<NodeId>, Vec<NodeId>),
    b: &[NodeId],
) -> Vec<NodeId> {
    let n = b.len();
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
pub(crate) fn tree_factor<R: Ring>(g: &mut R, parent: &[Option<usize>], m: &[R::T]) -> (Vec<R::T>, Vec<R::T>) {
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
