//! Coefficients of an expression that is linear in a set of symbols, read off its terms.
//!
//! Partial velocities are the coefficients of the speeds in velocities that are linear in
//! them. Differentiating every component by every speed and simplifying the result costs
//! `3 n` derivatives and expansions per vector (each one an entry into Symbolica's workspace,
//! see [`arith`](crate::arith)); an expanded sum gives all `n` coefficients in one walk over
//! its terms. [`linear_coefficients`] does that walk and declines (returns `None`) whenever
//! the expression is not in that form, so callers fall back to differentiation.

use crate::arith::Arith;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomView, Symbol};

/// A monomial in the speeds: `(speed index, power)` pairs.
type Monomial = Vec<(usize, i64)>;

/// For `expr = sum_k c_k x_k + r`, with `index` numbering the symbols `x_k` from 0: the
/// coefficients `c_k` (one per entry of `index`) and the rest `r`.
///
/// Answers only when every term of `expr` (a sum, or a single term) holds at most one `x_k`,
/// as a factor of its own with exponent 1, and no `x_k` anywhere else; the coefficients are then
/// exactly what differentiating by `x_k` gives, and, when `expr` is expanded, already expanded.
/// Otherwise (an `x_k` squared, inside a function or a nested sum, two in one term) it returns
/// `None`.
pub(crate) fn linear_coefficients(
    ar: &Arith<'_>,
    expr: &Atom,
    index: &HashMap<Symbol, usize>,
) -> Option<(Vec<Atom>, Atom)> {
    let mut coefficients = vec![Atom::num(0); index.len()];
    let mut rest = Atom::num(0);
    for group in by_monomial(ar, expr, index)? {
        match group.key[..] {
            [] => rest = group.coefficient,
            [(k, 1)] => coefficients[k] = group.coefficient,
            _ => return None,
        }
    }
    Some((coefficients, rest))
}

/// `expr`, a polynomial in the symbols of `index` whose coefficients do not hold them, as
/// `sum over monomials m of m * c_m`: the pairs `(m, c_m)` in the order the monomials first
/// occur among `expr`'s terms, `c_m` the sum of the terms' cofactors.
///
/// Answers only when every term holds the symbols as factors `x` or `x^k` (`k` a positive
/// integer) and nowhere else (not inside a function, a nested sum or a denominator); `None`
/// otherwise.
pub(crate) fn monomial_coefficients(
    ar: &Arith<'_>,
    expr: &Atom,
    index: &HashMap<Symbol, usize>,
) -> Option<Vec<(Atom, Atom)>> {
    Some(by_monomial(ar, expr, index)?.into_iter().map(|g| (g.monomial, g.coefficient)).collect())
}

/// One monomial of [`by_monomial`]: `key` lists `(symbol number, exponent)` in increasing
/// symbol number.
struct Group {
    key: Vec<(usize, i64)>,
    monomial: Atom,
    coefficient: Atom,
}

/// The terms of `expr` grouped by their monomial in the symbols of `index` (see
/// [`monomial_coefficients`] for when it answers).
fn by_monomial(ar: &Arith<'_>, expr: &Atom, index: &HashMap<Symbol, usize>) -> Option<Vec<Group>> {
    let view = expr.as_view();
    let terms: Vec<AtomView<'_>> = match view {
        AtomView::Add(a) => a.iter().collect(),
        _ if expr.is_zero() => vec![],
        _ => vec![view],
    };
    // The exponent of a factor that is a power of one indexed symbol.
    let power_of = |factor: AtomView<'_>| -> Option<(usize, i64)> {
        match factor {
            AtomView::Var(v) => index.get(&v.get_symbol()).map(|k| (*k, 1)),
            AtomView::Pow(p) => match p.get_base_exp() {
                (AtomView::Var(v), e) => index.get(&v.get_symbol()).and_then(|k| positive_int(e).map(|e| (*k, e))),
                _ => None,
            },
            _ => None,
        }
    };
    let mut groups: Vec<(Monomial, Atom, Vec<Atom>)> = vec![];
    let mut position: HashMap<Monomial, usize> = HashMap::new();
    for term in terms {
        let factors: Vec<AtomView<'_>> = match term {
            AtomView::Mul(m) => m.iter().collect(),
            _ => vec![term],
        };
        let (mut key, mut monomial, mut cofactor) = (vec![], Atom::num(1), Atom::num(1));
        for factor in factors {
            match power_of(factor) {
                Some(p) => {
                    key.push(p);
                    monomial = ar.mul(&monomial, &factor.to_owned());
                }
                None if holds_any(factor, index) => return None,
                None => cofactor = ar.mul(&cofactor, &factor.to_owned()),
            }
        }
        key.sort_unstable();
        if key.windows(2).any(|w| w[0].0 == w[1].0) {
            return None;
        }
        let at = *position.entry(key.clone()).or_insert_with(|| {
            groups.push((key, monomial, vec![]));
            groups.len() - 1
        });
        groups[at].2.push(cofactor);
    }
    Some(
        groups
            .into_iter()
            .map(|(key, monomial, cofactors)| Group { key, monomial, coefficient: ar.sum(&cofactors) })
            .collect(),
    )
}

fn positive_int(v: AtomView<'_>) -> Option<i64> {
    match v {
        AtomView::Num(n) => match n.get_coeff_view() {
            symbolica::coefficient::CoefficientView::Natural(num, 1, 0, _) if num > 0 => Some(num),
            _ => None,
        },
        _ => None,
    }
}

/// Whether `v` holds any of the symbols in `index`.
fn holds_any(v: AtomView<'_>, index: &HashMap<Symbol, usize>) -> bool {
    match v {
        AtomView::Num(_) => false,
        AtomView::Var(x) => index.contains_key(&x.get_symbol()),
        AtomView::Fun(f) => f.iter().any(|a| holds_any(a, index)),
        AtomView::Pow(p) => {
            let (b, e) = p.get_base_exp();
            holds_any(b, index) || holds_any(e, index)
        }
        AtomView::Mul(m) => m.iter().any(|a| holds_any(a, index)),
        AtomView::Add(a) => a.iter().any(|t| holds_any(t, index)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arith::batch;
    use symbolica::atom::AtomCore;
    use symbolica::{parse, symbol};

    fn index() -> (HashMap<Symbol, usize>, [Symbol; 3]) {
        let s = symbol!("kane_coef_u1", "kane_coef_u2", "kane_coef_u3");
        let s = [s.0, s.1, s.2];
        (s.iter().enumerate().map(|(k, x)| (*x, k)).collect(), s)
    }

    /// Each coefficient is structurally the atom that differentiating and expanding gives
    /// (an exact comparison: both are normalized atoms).
    #[test]
    fn coefficients_equal_the_derivatives() {
        let (index, s) = index();
        let cases = [
            "2*l*kane_coef_u1*cos(q) - m*kane_coef_u2 + kane_coef_u2*sin(q)^2/3 + g*t + 7",
            "kane_coef_u3",
            "l*kane_coef_u1",
            "x + y",
            "0",
            "-kane_coef_u1 + kane_coef_u1*x*y*z*cos(q1 - q2)",
        ];
        for case in cases {
            let e = parse!(case).expand();
            let (c, rest) = batch(|ar| linear_coefficients(ar, &e, &index)).expect("linear form");
            for k in 0..3 {
                assert_eq!(c[k], e.derivative(s[k]).expand(), "{case}: coefficient {k}");
            }
            let zeros: HashMap<Symbol, Atom> = s.iter().map(|x| (*x, Atom::num(0))).collect();
            assert_eq!(rest, crate::substitute(&e, &zeros).expand(), "{case}: rest");
        }
    }

    /// The grouped form adds up to the expression (exactly, after expansion) and holds each
    /// monomial once.
    #[test]
    fn monomials_reassemble_the_expression() {
        let (index, _) = index();
        let cases = [
            "l1*l2*m2*kane_coef_u1*kane_coef_u2*sin(q1 - q2) + l1*l2*m3*kane_coef_u2*kane_coef_u1*sin(q1 - q2) - g*m2*l1*sin(q1) + kane_coef_u3^2*l2 + 3*kane_coef_u3^2",
            "kane_coef_u1",
            "x + y",
            "0",
        ];
        for case in cases {
            let e = parse!(case).expand();
            let groups = batch(|ar| monomial_coefficients(ar, &e, &index)).expect("polynomial form");
            let keys: std::collections::HashSet<String> = groups.iter().map(|(m, _)| m.to_string()).collect();
            assert_eq!(keys.len(), groups.len(), "{case}: a monomial twice");
            let rebuilt = Atom::add_many(groups.iter().map(|(m, c)| m * c).collect::<Vec<_>>().iter());
            assert_eq!(rebuilt.expand(), e, "{case}");
        }
        assert!(batch(|ar| monomial_coefficients(ar, &parse!("sin(kane_coef_u1)*x"), &index)).is_none());
        assert!(batch(|ar| monomial_coefficients(ar, &parse!("kane_coef_u1^(1/2)"), &index)).is_none());
    }

    /// Anything not visibly linear is declined, never mis-read.
    #[test]
    fn nonlinear_or_nested_forms_are_declined() {
        let (index, _) = index();
        for case in [
            "kane_coef_u1^2",
            "kane_coef_u1*kane_coef_u2",
            "sin(kane_coef_u1)",
            "x*(kane_coef_u1 + y)",
            "x/(1 + kane_coef_u3)",
        ] {
            assert!(batch(|ar| linear_coefficients(ar, &parse!(case), &index)).is_none(), "{case}");
        }
    }
}
