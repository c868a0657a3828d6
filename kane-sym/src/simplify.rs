//! Simplification tuned for mechanics: common denominators, cancellation, and
//! `sin^2 + cos^2 = 1`.
//!
//! Symbolica treats `sin(x)` and `cos(x)` as independent indeterminates, so this module reduces
//! every power `cos(x)^n` with `n >= 2` to `cos(x)^(n mod 2) (1 - sin(x)^2)^(n div 2)` in
//! numerator and denominator. For polynomials in sines and cosines that form is canonical
//! (cosine degree at most one), so identities that hold by Pythagoras become structural.

use std::cell::Cell;
use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};

/// How hard the derivation works on each intermediate expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Simplification {
    /// Common denominators, cancellation and `sin^2 + cos^2 = 1` at every stage: compact,
    /// canonical closed forms (the paper's equations come out as printed). Its cost grows
    /// quickly with the number of angles and bodies.
    #[default]
    Full,
    /// Only Symbolica's automatic normalization: expressions stay as built (factored, nested)
    /// and the code generator's shared graph finds the common subexpressions. For large
    /// three-dimensional models (the bicycle), where full simplification does not finish.
    Structural,
}

thread_local! {
    static LEVEL: Cell<Simplification> = const { Cell::new(Simplification::Full) };
}

/// Run `f` with `level` as the level [`simplify`] applies (derivation stages call it).
pub(crate) fn with_level<T>(level: Simplification, f: impl FnOnce() -> T) -> T {
    let old = LEVEL.with(|l| l.replace(level));
    let out = f();
    LEVEL.with(|l| l.set(old));
    out
}

/// The level in force.
pub(crate) fn level() -> Simplification {
    LEVEL.with(|l| l.get())
}

/// Reduce powers of cosines, then write over a common denominator and cancel (under
/// [`Simplification::Structural`], only inside [`is_zero`]).
pub fn simplify(expr: &Atom) -> Atom {
    if LEVEL.with(|l| l.get()) == Simplification::Structural {
        return expr.clone();
    }
    full(expr)
}

fn full(expr: &Atom) -> Atom {
    if !has_division(expr.as_view()) {
        // A polynomial in coordinates, speeds, parameters and sines and cosines: expanding is
        // canonical once cosine powers are reduced, and skips the multivariate GCDs of
        // `together`/`cancel` (most of a long chain's derivation time).
        let expanded = expr.expand();
        // Expanding again only matters where cosine powers were rewritten.
        return if has_cos_power(expanded.as_view()) {
            reduce_cos_powers(expanded.as_view()).expand()
        } else {
            expanded
        };
    }
    let t = expr.together();
    let reduced = reduce_cos_powers(t.as_view());
    reduced.expand_num().together().cancel()
}

/// Whether `expr` is identically zero, using [`simplify`] (sound for rational functions of
/// coordinates, speeds and the sines and cosines of coordinates).
pub fn is_zero(expr: &Atom) -> bool {
    full(&expr.expand()).is_zero()
}

fn reduce_cos_powers(v: AtomView<'_>) -> Atom {
    if !has_cos_power(v) {
        return v.to_owned();
    }
    match v {
        AtomView::Num(_) | AtomView::Var(_) => v.to_owned(),
        AtomView::Fun(f) => {
            let args: Vec<Atom> = f.iter().map(reduce_cos_powers).collect();
            f.get_symbol().call_args(args.iter())
        }
        AtomView::Pow(p) => {
            let (b, e) = p.get_base_exp();
            let base = reduce_cos_powers(b);
            if let (AtomView::Fun(f), Some(n)) = (base.as_view(), small_int(e))
                && f.get_symbol() == Symbol::COS
                && n.abs() >= 2
            {
                let s = Symbol::SIN.call_args([f.get(0)]);
                let one_minus = Atom::num(1) - &s.pow(Atom::num(2));
                let c = base.pow(Atom::num(n.signum() * (n.abs() % 2)));
                return c * one_minus.pow(Atom::num(n.signum() * (n.abs() / 2)));
            }
            base.pow(reduce_cos_powers(e))
        }
        // One n-way merge, not n re-normalizations of a growing sum.
        AtomView::Mul(m) => Atom::mul_many(m.iter().map(reduce_cos_powers).collect::<Vec<_>>().iter()),
        AtomView::Add(a) => Atom::add_many(a.iter().map(reduce_cos_powers).collect::<Vec<_>>().iter()),
    }
}

/// Whether `v` holds some `cos(x)^n` with `|n| >= 2` (most terms do not: leave them as built).
fn has_cos_power(v: AtomView<'_>) -> bool {
    match v {
        AtomView::Num(_) | AtomView::Var(_) => false,
        AtomView::Fun(f) => f.iter().any(has_cos_power),
        AtomView::Pow(p) => {
            let (b, e) = p.get_base_exp();
            let cos_base = matches!(b, AtomView::Fun(f) if f.get_symbol() == Symbol::COS);
            (cos_base && small_int(e).is_none_or(|n| n.abs() >= 2)) || has_cos_power(b) || has_cos_power(e)
        }
        AtomView::Mul(m) => m.iter().any(has_cos_power),
        AtomView::Add(a) => a.iter().any(has_cos_power),
    }
}

/// Whether `v` divides anywhere (a negative or non-integer power).
fn has_division(v: AtomView<'_>) -> bool {
    match v {
        AtomView::Num(_) | AtomView::Var(_) => false,
        AtomView::Fun(f) => f.iter().any(has_division),
        AtomView::Pow(p) => {
            let (b, e) = p.get_base_exp();
            small_int(e).is_none_or(|n| n < 0) || has_division(b)
        }
        AtomView::Mul(m) => m.iter().any(has_division),
        AtomView::Add(a) => a.iter().any(has_division),
    }
}

fn small_int(v: AtomView<'_>) -> Option<i64> {
    if let AtomView::Num(n) = v
        && let symbolica::coefficient::CoefficientView::Natural(num, 1, 0, _) = n.get_coeff_view()
    {
        return Some(num);
    }
    None
}

/// Test support: `ours` equals `by_hand` as an expression (their difference simplifies to 0).
#[cfg(test)]
pub(crate) fn assert_same(ours: &Atom, by_hand: &Atom, what: &str) {
    assert!(is_zero(&(ours - by_hand)), "{what}: kane {ours}, by hand {by_hand}");
}
