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
    let zero = g.int(0);
    let mut h = TreeMatrix::from_dense(parent, m, zero);
    let inverse = factor(g, &mut h);
    (h.dense(zero), inverse)
}

/// [`tree_factor`] in place on the kept entries: `D_k` on `h`'s diagonal, `L` below it, and
/// the reciprocals `1 / D_k` returned.
pub(crate) fn factor<R: Ring>(g: &mut R, h: &mut TreeMatrix<R::T>) -> Vec<R::T> {
    let n = h.parent.len();
    let one = g.int(1);
    let mut inverse = vec![one; n];
    for k in (0..n).rev() {
        inverse[k] = g.quotient(one, h.get(k, k));
        let mut i = h.parent[k];
        while let Some(ii) = i {
            let a = g.product(h.get(k, ii), inverse[k]);
            let mut j = Some(ii);
            while let Some(jj) = j {
                let product = g.product(a, h.get(k, jj));
                let minus = g.negative(product);
                let updated = g.sum(&[h.get(ii, jj), minus]);
                h.set(ii, jj, updated);
                j = h.parent[jj];
            }
            h.set(k, ii, a);
            i = h.parent[ii];
        }
    }
    inverse
}

/// A symmetric matrix with the tree's sparsity, only its entries `(i, j)` with `j` on the path
/// from `i` to the root kept (row by row, by `j`'s depth): `n` times the depth, not `n²`, so
/// the checks before a derivation hold a tree of thousands of speeds (a fan of a thousand
/// ball joints) in a few hundred kilobytes, where the dense matrix takes tens of megabytes
/// per sample. Speeds are in an order where a parent comes before its children.
#[derive(Clone, Debug)]
pub(crate) struct TreeMatrix<T> {
    parent: Vec<Option<usize>>,
    /// Where each row's entries start, and each speed's depth (the root's 0).
    start: Vec<usize>,
    depth: Vec<usize>,
    entries: Vec<T>,
}

impl<T: Copy> TreeMatrix<T> {
    /// Every kept entry `zero`.
    pub(crate) fn new(parent: &[Option<usize>], zero: T) -> TreeMatrix<T> {
        let mut depth = vec![0; parent.len()];
        let mut start = Vec::with_capacity(parent.len());
        let mut at = 0;
        for (k, p) in parent.iter().enumerate() {
            depth[k] = p.map_or(0, |p| depth[p] + 1);
            start.push(at);
            at += depth[k] + 1;
        }
        TreeMatrix { parent: parent.to_vec(), start, depth, entries: vec![zero; at] }
    }

    /// The kept entries of the dense row-major `m` (`zero` only fills the storage).
    pub(crate) fn from_dense(parent: &[Option<usize>], m: &[T], zero: T) -> TreeMatrix<T> {
        let n = parent.len();
        let mut h = TreeMatrix::new(parent, zero);
        for i in 0..n {
            let mut j = Some(i);
            while let Some(jj) = j {
                h.set(i, jj, m[i * n + jj]);
                j = parent[jj];
            }
        }
        h
    }

    /// Row-major, `n × n`, `zero` where one speed is no ancestor of the other.
    pub(crate) fn dense(&self, zero: T) -> Vec<T> {
        let n = self.parent.len();
        let mut m = vec![zero; n * n];
        for i in 0..n {
            let mut j = Some(i);
            while let Some(jj) = j {
                m[i * n + jj] = self.get(i, jj);
                m[jj * n + i] = self.get(i, jj);
                j = self.parent[jj];
            }
        }
        m
    }

    /// The entry `(i, j)` (or `(j, i)`): one of the two is an ancestor of the other (or the
    /// same speed).
    pub(crate) fn get(&self, i: usize, j: usize) -> T {
        self.entries[self.at(i, j)]
    }

    pub(crate) fn set(&mut self, i: usize, j: usize, value: T) {
        let at = self.at(i, j);
        self.entries[at] = value;
    }

    /// Speed `k`'s parent.
    pub(crate) fn parent(&self, k: usize) -> Option<usize> {
        self.parent[k]
    }

    /// The number of speeds.
    pub(crate) fn len(&self) -> usize {
        self.parent.len()
    }

    /// Every kept entry, row by row.
    pub(crate) fn kept(&self) -> &[T] {
        &self.entries
    }

    fn at(&self, i: usize, j: usize) -> usize {
        let (row, ancestor) = if i >= j { (i, j) } else { (j, i) };
        debug_assert!(std::iter::successors(Some(row), |&k| self.parent[k]).any(|k| k == ancestor));
        self.start[row] + self.depth[ancestor]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tree::spatial::Real;

    /// A branched tree of speeds (a root, a chain of three, two branches of two), `M = B^T B`
    /// with `B` lower-triangular over each speed's ancestors, so `M` is symmetric positive
    /// definite with exactly the tree's sparsity.
    fn branched() -> (Vec<Option<usize>>, Vec<f64>) {
        let parent = vec![None, Some(0), Some(1), Some(2), Some(2), Some(4), Some(1), Some(6)];
        let n = parent.len();
        let mut b = vec![0.0; n * n];
        for i in 0..n {
            let mut j = Some(i);
            while let Some(jj) = j {
                b[i * n + jj] = if jj == i { 1.5 + i as f64 * 0.25 } else { 0.3 - 0.07 * (i + jj) as f64 };
                j = parent[jj];
            }
        }
        let m = (0..n * n).map(|k| (0..n).map(|r| b[r * n + k / n] * b[r * n + k % n]).sum()).collect();
        (parent, m)
    }

    /// The kept entries are the matrix: back to dense, it is `m` again, zeros included.
    #[test]
    fn a_tree_matrix_keeps_what_the_tree_does_not_make_zero() {
        let (parent, m) = branched();
        let h = TreeMatrix::from_dense(&parent, &m, 0.0);
        assert_eq!(h.dense(0.0), m);
        // Each row its ancestors and itself: depths 0, 1, 2, 3, 3, 4, 2, 3.
        assert_eq!(h.kept().len(), 1 + 2 + 3 + 4 + 4 + 5 + 3 + 4);
    }

    /// `L^T D L` multiplied out from the factors is `M` again, to a few ε of its largest entry
    /// (each entry is a sum of at most depth + 1 products of factors of size O(1)).
    #[test]
    fn the_factors_multiply_back_to_the_matrix() {
        let (parent, m) = branched();
        let n = parent.len();
        let mut h = TreeMatrix::from_dense(&parent, &m, 0.0);
        let inverse = factor(&mut Real, &mut h);
        let l = |i: usize, j: usize| -> f64 {
            if i == j {
                1.0
            } else if std::iter::successors(parent[i], |&k| parent[k]).any(|k| k == j) {
                h.get(i, j)
            } else {
                0.0
            }
        };
        let largest = m.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        for i in 0..n {
            assert!((inverse[i] * h.get(i, i) - 1.0).abs() < 1e-15);
            for j in 0..n {
                let back: f64 = (0..n).map(|k| l(k, i) * h.get(k, k) * l(k, j)).sum();
                assert!((back - m[i * n + j]).abs() <= 8.0 * f64::EPSILON * largest, "({i}, {j})");
            }
        }
    }
}
