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
pub fn solve(mut a: Vec<Vec<Atom>>, mut b: Vec<Vec<Atom>>, reference: &HashMap<Symbol, Atom>) -> Option<Vec<Vec<Atom>>> {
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
