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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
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
    match v {
        AtomView::Num(_) | AtomView::Var(_) => v.to_owned(),
        AtomView::Fun(f) => {
            let args: Vec<Atom> = f.iter().map(reduce_cos_powers).collect();
            f.get_symbol().call_args(args.iter())
        }
        AtomView::Pow(p) => {
            let (b, e) = p.get_base_exp();
            let base = reduce_cos_powers(b);
            if let (AtomView::Fun(f), Some(n)) = (base.as_view(), small_int(e)) {
                if f.get_symbol() == Symbol::COS && n.abs() >= 2 {
                    let s = Symbol::SIN.call_args([f.get(0)].into_iter());
                    let one_minus = Atom::num(1) - &s.pow(Atom::num(2));
                    let c = base.pow(Atom::num(n.signum() * (n.abs() % 2)));
                    return c * one_minus.pow(Atom::num(n.signum() * (n.abs() / 2)));
                }
            }
            base.pow(reduce_cos_powers(e))
        }
        AtomView::Mul(m) => {
            let mut out = Atom::num(1);
            for f in m.iter() {
                out = out * reduce_cos_powers(f);
            }
            out
        }
        AtomView::Add(a) => {
            let mut out = Atom::num(0);
            for t in a.iter() {
                out = out + reduce_cos_powers(t);
            }
            out
        }
    }
}

fn small_int(v: AtomView<'_>) -> Option<i64> {
    if let AtomView::Num(n) = v {
        if let symbolica::coefficient::CoefficientView::Natural(num, 1, 0, _) = n.get_coeff_view() {
            return Some(num);
        }
    }
    None
}
