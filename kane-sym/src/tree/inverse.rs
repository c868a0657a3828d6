//! The inverse of a small square matrix on the graph (a contact set's `J_D`), with no
//! branches: the generated code cannot choose pivots at run time.
//!
//! The matrix is split into its diagonal blocks (the connected components of its structural
//! nonzeros: a quadruped's `J_D` is one 3 × 3 block per stance leg, a humanoid's one 6 × 6 per
//! sole), and each block of up to [`ADJUGATE_MAX`] rows is inverted by its adjugate,
//! `B^{-1} = adj(B) / det(B)`, the minors summed by Laplace expansion over column subsets
//! (each minor once: `k² 2^k` products at most, 2304 for 6 × 6). That is exact wherever the
//! block is regular, at any configuration: Gaussian elimination in a fixed pivot order is not
//! (a standing leg with its hip's abduction at zero has a zero where a generic pose has a
//! pivot). A larger block is eliminated in the partition's pivot order (`gauss_jordan`).

use kane_codegen::{Graph, Node, NodeId};

/// The largest block inverted by its adjugate.
pub(crate) const ADJUGATE_MAX: usize = 6;

/// Whether `x` is the constant zero.
pub(crate) fn is_zero(g: &Graph, x: NodeId) -> bool {
    matches!(g.node(x), Node::Num(r) if r.num() == 0)
}

/// `a^{-1}`, block by block.
pub(crate) fn inverse(g: &mut Graph, a: &[Vec<NodeId>]) -> Vec<Vec<NodeId>> {
    let m = a.len();
    let mut out = vec![vec![g.int(0); m]; m];
    for block in blocks(g, a) {
        let sub: Vec<Vec<NodeId>> = block.iter().map(|&r| block.iter().map(|&c| a[r][c]).collect()).collect();
        let inv = if block.len() <= ADJUGATE_MAX { adjugate_inverse(g, &sub) } else { gauss_jordan(g, &sub) };
        for (i, &r) in block.iter().enumerate() {
            for (j, &c) in block.iter().enumerate() {
                out[r][c] = inv[i][j];
            }
        }
    }
    out
}

/// The diagonal blocks of `a` (row and column indices together: the partition puts each
/// row's pivot on the diagonal), each sorted, by union of rows and columns that share a
/// structural nonzero.
fn blocks(g: &Graph, a: &[Vec<NodeId>]) -> Vec<Vec<usize>> {
    let m = a.len();
    let mut root: Vec<usize> = (0..m).collect();
    fn find(root: &mut [usize], x: usize) -> usize {
        let mut x = x;
        while root[x] != x {
            root[x] = root[root[x]];
            x = root[x];
        }
        x
    }
    for r in 0..m {
        for c in 0..m {
            if !is_zero(g, a[r][c]) {
                let (x, y) = (find(&mut root, r), find(&mut root, c));
                root[x] = y;
            }
        }
    }
    let mut out: Vec<Vec<usize>> = vec![];
    let mut seen: Vec<Option<usize>> = vec![None; m];
    for i in 0..m {
        let r = find(&mut root, i);
        match seen[r] {
            Some(b) => out[b].push(i),
            None => {
                seen[r] = Some(out.len());
                out.push(vec![i]);
            }
        }
    }
    out
}

/// `b^{-1} = adj(b) / det(b)` for a `k × k` block: the cofactor of `(i, j)` is the minor of
/// the rows but `i` and the columns but `j`, and every minor of the rows but `i` on the first
/// `t` of them over any `t` columns comes from those on `t - 1` by expanding along the last row.
fn adjugate_inverse(g: &mut Graph, b: &[Vec<NodeId>]) -> Vec<Vec<NodeId>> {
    let k = b.len();
    let full = (1usize << k) - 1;
    let mut cofactor = vec![vec![g.int(0); k]; k];
    for i in 0..k {
        let rows: Vec<usize> = (0..k).filter(|&r| r != i).collect();
        // minor[s]: the determinant of the first |s| rows of `rows` on the columns of `s`.
        let mut minor = vec![g.int(0); 1 << k];
        minor[0] = g.int(1);
        for s in 1..=full {
            let size = s.count_ones() as usize;
            if size > rows.len() {
                continue;
            }
            let row = rows[size - 1];
            let mut terms = vec![];
            for (position, c) in (0..k).filter(|c| s & (1 << c) != 0).enumerate() {
                let (entry, rest) = (b[row][c], minor[s & !(1 << c)]);
                if is_zero(g, entry) || is_zero(g, rest) {
                    continue;
                }
                let product = g.mul([entry, rest]);
                // Expanding along the last of `size` rows: sign (-1)^(size - 1 + position).
                terms.push(if (size - 1 + position) % 2 == 1 { g.neg(product) } else { product });
            }
            minor[s] = g.add_kept(terms);
        }
        for j in 0..k {
            let m = minor[full & !(1 << j)];
            cofactor[i][j] = if (i + j) % 2 == 1 { g.neg(m) } else { m };
        }
    }
    let terms: Vec<NodeId> = (0..k).map(|j| g.mul([b[0][j], cofactor[0][j]])).collect();
    let det = g.add_kept(terms);
    let one = g.int(1);
    let reciprocal = g.div(one, det);
    (0..k).map(|r| (0..k).map(|c| g.mul([cofactor[c][r], reciprocal])).collect()).collect()
}

/// `a^{-1}` by Gauss–Jordan elimination with the pivots on the diagonal, in order (the
/// partition chose each row's pivot so at a generic configuration), skipping structural zeros.
fn gauss_jordan(g: &mut Graph, a: &[Vec<NodeId>]) -> Vec<Vec<NodeId>> {
    let m = a.len();
    let mut rows: Vec<Vec<NodeId>> = a
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let mut row = r.clone();
            row.extend((0..m).map(|j| g.int(i128::from(i == j))));
            row
        })
        .collect();
    for k in 0..m {
        let one = g.int(1);
        let reciprocal = g.div(one, rows[k][k]);
        rows[k] = rows[k].iter().map(|&x| g.mul([x, reciprocal])).collect();
        for i in (0..m).filter(|&i| i != k) {
            let factor = rows[i][k];
            if is_zero(g, factor) {
                continue;
            }
            for c in 0..2 * m {
                if is_zero(g, rows[k][c]) {
                    continue;
                }
                let product = g.mul([factor, rows[k][c]]);
                let minus = g.neg(product);
                rows[i][c] = g.add_kept([rows[i][c], minus]);
            }
        }
    }
    rows.into_iter().map(|r| r[m..].to_vec()).collect()
}
