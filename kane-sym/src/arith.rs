//! Arithmetic on atoms in batches, through the thread's Symbolica workspace.
//!
//! Every entry into Symbolica's thread-local workspace costs a system call (observed with
//! `strace`: one `getpid` per `&a * &b`, per `Atom::add_many`, per `expand`, per `derivative`),
//! several times the multiplication itself (measured in BENCHMARKS.md, "Derivation and
//! emission"). The derivation makes tens of thousands of small products and sums, so it enters
//! the workspace once per batch with [`batch`] and uses Symbolica's `*_with_ws_into` forms
//! inside.
//!
//! This changes how often the workspace is entered, nothing else: the process still runs one
//! Symbolica thread (see [`allowance`](crate::allowance)), and the results are the same atoms
//! the operators give.

use symbolica::atom::Atom;
use symbolica::state::Workspace;

/// Arithmetic with the workspace held: see [`batch`].
pub(crate) struct Arith<'w> {
    ws: &'w Workspace,
}

/// Run `f` with the thread's workspace entered once for all of its arithmetic.
pub(crate) fn batch<T>(f: impl FnOnce(&Arith<'_>) -> T) -> T {
    Workspace::get_local().with(|ws| f(&Arith { ws }))
}

impl Arith<'_> {
    /// `a * b`; a factor 1 is skipped, a factor 0 gives 0.
    pub(crate) fn mul(&self, a: &Atom, b: &Atom) -> Atom {
        if a.is_zero() || b.is_zero() {
            return Atom::num(0);
        }
        if a.is_one() {
            return b.clone();
        }
        if b.is_one() {
            return a.clone();
        }
        let mut out = Atom::new();
        a.as_view().mul_with_ws_into(self.ws, b.as_view(), &mut out);
        out
    }

    /// `a + b`; a zero term is skipped.
    pub(crate) fn add(&self, a: &Atom, b: &Atom) -> Atom {
        if a.is_zero() {
            return b.clone();
        }
        if b.is_zero() {
            return a.clone();
        }
        let mut out = Atom::new();
        a.as_view().add_with_ws_into(self.ws, b.as_view(), &mut out);
        out
    }

    /// `-a`.
    pub(crate) fn neg(&self, a: &Atom) -> Atom {
        if a.is_zero() {
            return Atom::num(0);
        }
        let mut out = Atom::new();
        a.as_view().neg_with_ws_into(self.ws, &mut out);
        out
    }

    /// `a - b`.
    pub(crate) fn sub(&self, a: &Atom, b: &Atom) -> Atom {
        if b.is_zero() {
            return a.clone();
        }
        let mut out = Atom::new();
        a.as_view().sub_with_ws_into(self.ws, b.as_view(), &mut out);
        out
    }

    /// The sum of `terms`: a few terms pairwise in this batch, many by one n-way merge
    /// ([`Atom::add_many`], which enters the workspace itself once).
    pub(crate) fn sum(&self, terms: &[Atom]) -> Atom {
        match terms {
            [] => Atom::num(0),
            [a] => a.clone(),
            _ if terms.len() <= PAIRWISE_TERMS => terms[1..].iter().fold(terms[0].clone(), |acc, t| self.add(&acc, t)),
            _ => Atom::add_many(terms.iter()),
        }
    }
}

/// Up to this many terms a sum is built pairwise (each addition re-merges the sum built so far,
/// quadratic in the count but without the system call of a separate n-way merge).
const PAIRWISE_TERMS: usize = 4;

#[cfg(test)]
mod tests {
    use super::*;
    use symbolica::parse;

    /// The batched forms give exactly the atoms Symbolica's operators give (structural
    /// equality of normalized atoms, so no tolerance is involved).
    #[test]
    fn batched_arithmetic_equals_the_operators() {
        let a = parse!("x*y + sin(z)");
        let b = parse!("z + 3*w - x*y");
        let one = Atom::num(1);
        let zero = Atom::num(0);
        batch(|ar| {
            assert_eq!(ar.mul(&a, &b), &a * &b);
            assert_eq!(ar.mul(&a, &one), a);
            assert_eq!(ar.mul(&zero, &b), zero);
            assert_eq!(ar.add(&a, &b), &a + &b);
            assert_eq!(ar.add(&zero, &b), b);
            assert_eq!(ar.sub(&a, &b), &a - &b);
            assert_eq!(ar.neg(&a), -&a);
            // Symbolica 3.0.0 leaves `a - a` of a sum unreduced with the operator too; the
            // batched form must match it, not improve on it.
            assert_eq!(ar.sub(&a, &a), &a - &a);
            let terms: Vec<Atom> = (0..9).map(|k| parse!("x^2*y") * Atom::num(k) + &b).collect();
            for n in 0..terms.len() {
                assert_eq!(ar.sum(&terms[..n]), Atom::add_many(terms[..n].iter()), "{n} terms");
            }
        });
    }
}
