//! Symbolic solution of small linear systems `A X = B` by Gaussian elimination, simplifying
//! every entry as it goes so expressions stay compact.

use crate::simplify::simplify;
use crate::substitute::substitute;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore, Symbol};

/// Solve `a x = b` for `x` (`b` may have several columns). `None` if `a` is singular
/// structurally (no nonzero pivot in some column).
///
/// Pivots are chosen symbolically, so a pivot that vanishes at some configuration makes the
/// solution singular there even when another choice would not be. The rule: a numeric pivot
/// first; then one that does not vanish at the `reference` configuration (the substitution
/// given, typically every coordinate zero: the upright, hanging or straight-ahead states
/// models are built around and linearized about); then the shortest expression.
pub fn solve(
    mut a: Vec<Vec<Atom>>,
    mut b: Vec<Vec<Atom>>,
    reference: &HashMap<Symbol, Atom>,
) -> Option<Vec<Vec<Atom>>> {
    let n = a.len();
    let m = b.first().map_or(0, |r| r.len());
    for k in 0..n {
        let piv = (k..n).filter(|&i| !a[i][k].is_zero()).min_by_key(|&i| {
            let numeric = matches!(a[i][k].as_view(), symbolica::atom::AtomView::Num(_));
            let vanishes = !numeric && substitute(&a[i][k], reference).expand().is_zero();
            (!numeric, vanishes, a[i][k].to_string().len())
        })?;
        a.swap(k, piv);
        b.swap(k, piv);
        let p = a[k][k].clone();
        for i in 0..n {
            if i == k || a[i][k].is_zero() {
                continue;
            }
            let f = simplify(&(&a[i][k] / &p));
            for j in k..n {
                let v = &a[i][j] - &(&f * &a[k][j]);
                a[i][j] = simplify(&v);
            }
            for j in 0..m {
                let v = &b[i][j] - &(&f * &b[k][j]);
                b[i][j] = simplify(&v);
            }
        }
    }
    let mut x = b;
    for i in 0..n {
        for j in 0..m {
            x[i][j] = simplify(&(&x[i][j] / &a[i][i]));
        }
    }
    Some(x)
}

/// The largest coupled block the closed form inverts by its [`adjugate`]; larger ones are
/// eliminated. For `2 × 2` blocks the adjugate is faster (one division off the critical path)
/// and at least as accurate; from `3 × 3` on, Cramer's rule (not backward stable) loses digits
/// at extreme mass ratios that elimination keeps (measured in BENCHMARKS.md, "One
/// denominator").
pub const ADJUGATE_MAX: usize = 2;

/// The coupled blocks of a square matrix: indices joined (transitively) by a nonzero
/// off-diagonal entry, each block ascending, blocks ordered by their first index. A block
/// diagonal system is solved block by block; a diagonal one index by index.
pub fn coupled_blocks(m: &[Vec<Atom>]) -> Vec<Vec<usize>> {
    let n = m.len();
    let mut block: Vec<usize> = (0..n).collect();
    fn root(block: &mut [usize], mut i: usize) -> usize {
        while block[i] != i {
            block[i] = block[block[i]];
            i = block[i];
        }
        i
    }
    for i in 0..n {
        for j in 0..n {
            if i != j && !m[i][j].is_zero() {
                let (a, b) = (root(&mut block, i), root(&mut block, j));
                block[a.max(b)] = a.min(b);
            }
        }
    }
    let mut out: Vec<Vec<usize>> = Vec::new();
    let mut first: HashMap<usize, usize> = HashMap::new();
    for i in 0..n {
        let r = root(&mut block, i);
        match first.get(&r) {
            Some(&k) => out[k].push(i),
            None => {
                first.insert(r, out.len());
                out.push(vec![i]);
            }
        }
    }
    out
}

/// The adjugate and the determinant of a square matrix of at most three rows, so
/// that `m^{-1} = adj / det`: `adj[i][j]` is the cofactor of entry `(j, i)`. Entries that
/// are zero are skipped in the products, so zero structure stays zero.
pub fn adjugate(m: &[Vec<Atom>]) -> (Vec<Vec<Atom>>, Atom) {
    let n = m.len();
    assert!((1..=3).contains(&n), "adjugate of a {n} x {n} matrix");
    let mut adj = vec![vec![Atom::num(0); n]; n];
    for i in 0..n {
        for j in 0..n {
            // The minor without row j and column i, signed.
            let rows: Vec<usize> = (0..n).filter(|&r| r != j).collect();
            let cols: Vec<usize> = (0..n).filter(|&c| c != i).collect();
            let minor = match rows.len() {
                0 => Atom::num(1),
                1 => m[rows[0]][cols[0]].clone(),
                _ => {
                    product(&m[rows[0]][cols[0]], &m[rows[1]][cols[1]])
                        - product(&m[rows[0]][cols[1]], &m[rows[1]][cols[0]])
                }
            };
            adj[i][j] = if (i + j) % 2 == 0 { minor } else { -minor };
        }
    }
    let det = laplace_first_row(m, &adj);
    (adj, det)
}

/// `det(m)` by expansion along the first row, over given cofactors `adj` (`adj[j][0]` the
/// cofactor of entry `(0, j)`, as [`adjugate`] returns them, or names standing for them).
pub fn laplace_first_row(m: &[Vec<Atom>], adj: &[Vec<Atom>]) -> Atom {
    (0..m.len()).fold(Atom::num(0), |acc, j| acc + product(&m[0][j], &adj[j][0]))
}

/// The symmetric `n × n` matrix whose upper triangle is `entry(a, b)` (`a <= b`, called in
/// row order), mirrored below the diagonal.
pub fn mirrored(n: usize, mut entry: impl FnMut(usize, usize) -> Atom) -> Vec<Vec<Atom>> {
    let mut m = vec![vec![Atom::num(0); n]; n];
    for a in 0..n {
        for b in a..n {
            let e = entry(a, b);
            m[b][a] = e.clone();
            m[a][b] = e;
        }
    }
    m
}

/// `a * b`, an exact zero when either is zero.
fn product(a: &Atom, b: &Atom) -> Atom {
    if a.is_zero() || b.is_zero() { Atom::num(0) } else { a * b }
}

#[cfg(test)]
mod tests {
    use super::*;
    use symbolica::parse;

    fn matrix(rows: &[&[&str]]) -> Vec<Vec<Atom>> {
        rows.iter().map(|r| r.iter().map(|e| parse!(*e)).collect()).collect()
    }

    /// `adj · m = det · I` exactly (after expansion), for symbolic matrices of each size, a
    /// symmetric one with a zero entry among them; and `det` is the textbook determinant.
    #[test]
    fn the_adjugate_inverts_over_the_determinant() {
        let cases = [
            (matrix(&[&["a"]]), "a"),
            (matrix(&[&["a", "b"], &["c", "d"]]), "a*d - b*c"),
            (
                matrix(&[&["a", "b", "c"], &["d", "e", "f"], &["g", "h", "k"]]),
                "a*e*k - a*f*h - b*d*k + b*f*g + c*d*h - c*e*g",
            ),
            (
                matrix(&[&["a", "b", "0"], &["b", "d", "e*sin(x)"], &["0", "e*sin(x)", "k"]]),
                "a*d*k - a*e^2*sin(x)^2 - b^2*k",
            ),
        ];
        for (m, expected) in cases {
            let n = m.len();
            let (adj, det) = adjugate(&m);
            assert_eq!((&det - &parse!(expected)).expand(), Atom::num(0), "det of {n} x {n}: {det}");
            for i in 0..n {
                for j in 0..n {
                    let entry = (0..n).fold(Atom::num(0), |acc, k| acc + &adj[i][k] * &m[k][j]);
                    let want = if i == j { det.clone() } else { Atom::num(0) };
                    assert_eq!((&entry - &want).expand(), Atom::num(0), "(adj m)[{i}][{j}] of {n} x {n}");
                }
            }
        }
    }

    /// Blocks join through nonzero off-diagonal entries, transitively, in index order.
    #[test]
    fn coupled_blocks_follow_the_nonzero_entries() {
        let diagonal = matrix(&[&["a", "0", "0"], &["0", "b", "0"], &["0", "0", "c"]]);
        assert_eq!(coupled_blocks(&diagonal), vec![vec![0], vec![1], vec![2]]);
        let outer = matrix(&[&["a", "0", "x"], &["0", "b", "0"], &["x", "0", "c"]]);
        assert_eq!(coupled_blocks(&outer), vec![vec![0, 2], vec![1]]);
        let chain =
            matrix(&[&["a", "0", "0", "0"], &["0", "b", "y", "0"], &["0", "y", "c", "z"], &["0", "0", "z", "d"]]);
        assert_eq!(coupled_blocks(&chain), vec![vec![0], vec![1, 2, 3]]);
    }
}
