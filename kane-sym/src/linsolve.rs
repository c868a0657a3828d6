//! Symbolic solution of small linear systems `A X = B` by Gaussian elimination, simplifying
//! every entry as it goes so expressions stay compact.

use crate::simplify::simplify;
use symbolica::atom::Atom;

/// Solve `a x = b` for `x` (`b` may have several columns). `None` if `a` is singular
/// structurally (no nonzero pivot in some column).
pub fn solve(mut a: Vec<Vec<Atom>>, mut b: Vec<Vec<Atom>>) -> Option<Vec<Vec<Atom>>> {
    let n = a.len();
    let m = b.first().map_or(0, |r| r.len());
    for k in 0..n {
        // Prefer a numeric pivot, then the shortest expression: fewer fractions downstream.
        let piv = (k..n)
            .filter(|&i| !a[i][k].is_zero())
            .min_by_key(|&i| (!matches!(a[i][k].as_view(), symbolica::atom::AtomView::Num(_)), a[i][k].to_string().len()))?;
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
