//! The exact numbers of a model file: rationals of any size, and the square roots a unit axis
//! needs (`1 1 0` is `(1/√2, 1/√2, 0)`), in plain Rust, without the computer-algebra system.
//!
//! A tree's constants (offsets, rotations, inertias, unit axes) are folded into its equations
//! exactly, so zeros vanish and the generated code holds one literal per number. They need
//! only `+`, `−`, `×`, division by a mass or a norm, and the square root of a rational: an
//! [`Exact`] is a sum `Σ c_i √r_i` of rationals `c_i` times square roots of distinct,
//! square-free-reduced radicands `r_i` (`r = 1` is the rational part). A rotation times a unit
//! axis stays in one radicand, so a sum never holds more than two terms in practice.
//!
//! Invariants: no coefficient is zero; the radicands are positive integers, increasing, and
//! carry no square factor below [`SQUARE_SEARCH`]² (so `√8` is `2√2` and `√2 √2` is `2`), so
//! that two equal numbers built the same way compare equal and `x − x` is zero.

use crate::error::{KaneError, Result};
use kane_codegen::{Func, Graph, NodeId, Rational};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Square factors `p²` with `p` below this are divided out of every radicand: enough for any
/// axis a person writes (`1 1 0`, `1 2 2`), bounded work on any number.
pub(crate) const SQUARE_SEARCH: u32 = 1000;

/// An exact number `Σ c_i √r_i` (see the module's invariants).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Exact {
    /// `(r_i, c_i)`, by increasing radicand `r_i`.
    terms: Vec<(BigInt, BigRational)>,
}

impl Exact {
    /// Zero.
    pub fn zero() -> Exact {
        Exact::default()
    }

    /// The integer `n`.
    pub fn int(n: i64) -> Exact {
        Exact::rational(BigRational::from_integer(n.into()))
    }

    /// The rational `r`.
    pub fn rational(r: BigRational) -> Exact {
        let mut e = Exact::zero();
        e.push(BigInt::one(), r);
        e
    }

    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether this is exactly one.
    pub fn is_one(&self) -> bool {
        matches!(self.terms.as_slice(), [(r, c)] if r.is_one() && c.is_one())
    }

    /// The rational this is, if it has no square root.
    pub fn as_rational(&self) -> Option<BigRational> {
        match self.terms.as_slice() {
            [] => Some(BigRational::zero()),
            [(r, c)] if r.is_one() => Some(c.clone()),
            _ => None,
        }
    }

    /// `√self` of a rational `self >= 0` (`None` for a negative or irrational argument).
    pub fn sqrt(&self) -> Option<Exact> {
        let r = self.as_rational()?;
        if r.is_negative() {
            return None;
        }
        // √(a/b) = √(a b) / b.
        let (a, b) = (r.numer().clone(), r.denom().clone());
        let mut e = Exact::zero();
        e.push(a * &b, BigRational::new(BigInt::one(), b));
        Some(e)
    }

    /// Add `c √r` (any `r >= 0`), keeping the invariants.
    fn push(&mut self, r: BigInt, c: BigRational) {
        if c.is_zero() || r.is_zero() {
            return;
        }
        // The rational part, the common case, skips the reduction.
        let (r, c) = if r.is_one() {
            (r, c)
        } else {
            let (root, r) = square_free(r);
            (r, if root.is_one() { c } else { c * BigRational::from_integer(root) })
        };
        match self.terms.binary_search_by(|(s, _)| s.cmp(&r)) {
            Ok(k) => {
                self.terms[k].1 += c;
                if self.terms[k].1.is_zero() {
                    self.terms.remove(k);
                }
            }
            Err(k) => self.terms.insert(k, (r, c)),
        }
    }

    /// The nearest `f64` of each term's parts, summed: within a few ulps of the value (the
    /// checks that need an order use it; the generated code gets the exact terms).
    pub fn to_f64(&self) -> f64 {
        self.terms.iter().map(|(r, c)| rational_to_f64(c) * if r.is_one() { 1.0 } else { big_to_f64(r).sqrt() }).sum()
    }

    /// This number as a constant of the graph: each rational a literal (rounded to its nearest
    /// `f64` when its numerator or denominator is beyond 64 bits, where no literal holds it
    /// exactly), each radicand under a `sqrt`. Refused when a part is beyond `f64`'s range.
    pub fn node(&self, g: &mut Graph) -> Result<NodeId> {
        let mut parts = Vec::with_capacity(self.terms.len());
        for (r, c) in &self.terms {
            let c = rational_node(g, c)?;
            parts.push(if r.is_one() {
                c
            } else {
                let r = rational_node(g, &BigRational::from_integer(r.clone()))?;
                let root = g.call(Func::Sqrt, r);
                g.mul([c, root])
            });
        }
        Ok(g.add(parts))
    }

    /// `self / other` for a divisor of one term (a mass, a norm: what a model divides by);
    /// `None` for zero or a divisor of several terms.
    pub fn checked_div(&self, other: &Exact) -> Option<Exact> {
        let [(r, c)] = other.terms.as_slice() else { return None };
        // x / (c √r) = x √r / (c r).
        let mut inverse = Exact::zero();
        inverse.push(r.clone(), (c * BigRational::from_integer(r.clone())).recip());
        Some(self * &inverse)
    }
}

/// The same number as a symbolic constant, for the dense form (`Σ c_i r_i^(1/2)`).
#[cfg(feature = "cas")]
impl Exact {
    pub(crate) fn to_atom(&self) -> symbolica::atom::Atom {
        use symbolica::atom::{Atom, AtomCore};
        let int = |n: &BigInt| {
            // The digits in chunks of up to 18, each exact in an i64.
            let (negative, digits) = (n.is_negative(), n.magnitude().to_string());
            let mut value = Atom::num(0);
            for chunk in digits.as_bytes().chunks(18) {
                let c: i64 = std::str::from_utf8(chunk).expect("ascii digits").parse().expect("at most 18 digits");
                value = value * Atom::num(10i64.pow(chunk.len() as u32)) + Atom::num(c);
            }
            if negative { -value } else { value }
        };
        let mut sum = Atom::num(0);
        for (r, c) in &self.terms {
            let coefficient = int(c.numer()) / int(c.denom());
            let term = if r.is_one() { coefficient } else { coefficient * int(r).sqrt() };
            sum += term;
        }
        sum.expand()
    }
}

/// A vector as symbolic constants.
#[cfg(feature = "cas")]
pub(crate) fn atoms(v: &[Exact; 3]) -> [symbolica::atom::Atom; 3] {
    v.clone().map(|x| x.to_atom())
}

/// A matrix as symbolic constants.
#[cfg(feature = "cas")]
pub(crate) fn matrix_atoms(m: &[[Exact; 3]; 3]) -> [[symbolica::atom::Atom; 3]; 3] {
    m.clone().map(|row| row.map(|x| x.to_atom()))
}

/// `(s, f)` with `r = s² f` and `f` free of the square factors below [`SQUARE_SEARCH`]², the
/// largest square root `s` exactly when `r` is a perfect square.
fn square_free(mut r: BigInt) -> (BigInt, BigInt) {
    let whole = r.sqrt();
    if &whole * &whole == r {
        return (whole, BigInt::one());
    }
    let mut root = BigInt::one();
    for p in 2..SQUARE_SEARCH {
        let p2 = BigInt::from(p * p);
        if p2 > r {
            break;
        }
        while (&r % &p2).is_zero() {
            r /= &p2;
            root *= p;
        }
    }
    (root, r)
}

/// The graph constant of the rational `c` ([`Exact::node`]).
fn rational_node(g: &mut Graph, c: &BigRational) -> Result<NodeId> {
    if let (Some(n), Some(d)) = (c.numer().to_i64(), c.denom().to_i64()) {
        let r = Rational::new(i128::from(n), i128::from(d)).map_err(|e| KaneError::unsupported(e.to_string()))?;
        return Ok(g.num(r));
    }
    let x = rational_to_f64(c);
    if !x.is_finite() || x == 0.0 {
        return Err(KaneError::unsupported(format!("the number {c} is outside the range of f64")));
    }
    Ok(g.float(x))
}

/// The nearest `f64` (within two ulps) to `c`: infinite above `f64`'s range, zero below it.
pub(crate) fn rational_to_f64(c: &BigRational) -> f64 {
    big_rational_to_f64(&c.to_string()).unwrap_or_else(|| {
        let huge = c.numer().bits() > c.denom().bits();
        let magnitude = if huge { f64::INFINITY } else { 0.0 };
        if c.is_negative() { -magnitude } else { magnitude }
    })
}

fn big_to_f64(n: &BigInt) -> f64 {
    n.to_f64().unwrap_or(f64::INFINITY)
}

/// The nearest `f64` (within two ulps) to the rational written `[-]digits[/digits]`: each
/// integer's first 30 digits (a relative error below 1e-29) as a mantissa in `[1, 10)` and a
/// power of ten, the quotient of the mantissas, then the power applied by one correctly
/// rounded parse. `None` outside `f64`'s range or for text of another form.
pub(crate) fn big_rational_to_f64(text: &str) -> Option<f64> {
    let (negative, body) = match text.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, text),
    };
    let (num, den) = body.split_once('/').unwrap_or((body, "1"));
    let split = |digits: &str| -> Option<(f64, i64)> {
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        let head = &digits[..digits.len().min(30)];
        let mantissa: f64 = format!("{}.{}", &head[..1], &head[1..]).parse().ok()?;
        Some((mantissa, digits.len() as i64 - 1))
    };
    let ((mn, en), (md, ed)) = (split(num)?, split(den)?);
    if md == 0.0 {
        return None;
    }
    if mn == 0.0 {
        return Some(0.0);
    }
    let x: f64 = format!("{}e{}", mn / md, en - ed).parse().ok()?;
    if !x.is_finite() || x == 0.0 {
        return None;
    }
    Some(if negative { -x } else { x })
}

impl Add for &Exact {
    type Output = Exact;
    fn add(self, other: &Exact) -> Exact {
        let mut sum = self.clone();
        for (r, c) in &other.terms {
            sum.push(r.clone(), c.clone());
        }
        sum
    }
}

impl Neg for &Exact {
    type Output = Exact;
    fn neg(self) -> Exact {
        Exact { terms: self.terms.iter().map(|(r, c)| (r.clone(), -c)).collect() }
    }
}

impl Sub for &Exact {
    type Output = Exact;
    fn sub(self, other: &Exact) -> Exact {
        self + &-other
    }
}

impl Mul for &Exact {
    type Output = Exact;
    fn mul(self, other: &Exact) -> Exact {
        // A rotation's entries are mostly 0 and 1: those products cost no arithmetic.
        if self.is_one() || other.is_zero() {
            return other.clone();
        }
        if other.is_one() || self.is_zero() {
            return self.clone();
        }
        let mut product = Exact::zero();
        for (r1, c1) in &self.terms {
            for (r2, c2) in &other.terms {
                if r1 == r2 {
                    product.push(BigInt::one(), c1 * c2 * BigRational::from_integer(r1.clone()));
                } else {
                    product.push(r1 * r2, c1 * c2);
                }
            }
        }
        product
    }
}

/// Division by a divisor of one term ([`Exact::checked_div`]); a tree divides only by masses
/// and norms, which have one.
impl Div for &Exact {
    type Output = Exact;
    fn div(self, other: &Exact) -> Exact {
        self.checked_div(other).expect("a divisor of one nonzero term (a mass or a norm)")
    }
}

macro_rules! by_value {
    ($($op:ident $f:ident),*) => {$(
        impl $op for Exact {
            type Output = Exact;
            fn $f(self, other: Exact) -> Exact {
                (&self).$f(&other)
            }
        }
        impl $op<&Exact> for Exact {
            type Output = Exact;
            fn $f(self, other: &Exact) -> Exact {
                (&self).$f(other)
            }
        }
        impl $op<Exact> for &Exact {
            type Output = Exact;
            fn $f(self, other: Exact) -> Exact {
                self.$f(&other)
            }
        }
    )*};
}
by_value!(Add add, Sub sub, Mul mul, Div div);

impl Neg for Exact {
    type Output = Exact;
    fn neg(self) -> Exact {
        -&self
    }
}

impl std::fmt::Display for Exact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.terms.is_empty() {
            return write!(f, "0");
        }
        for (k, (r, c)) in self.terms.iter().enumerate() {
            if k > 0 {
                write!(f, " + ")?;
            }
            if r.is_one() { write!(f, "{c}")? } else { write!(f, "{c}*sqrt({r})")? }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> Exact {
        Exact::rational(BigRational::new(n.into(), d.into()))
    }

    #[test]
    fn square_roots_cancel_and_reduce() {
        let half = q(1, 2);
        let r = half.sqrt().unwrap();
        // (1/√2)² is exactly 1/2, and 1/√2 - √2/2 exactly zero.
        assert_eq!(&r * &r, half);
        let two_root = q(2, 1).sqrt().unwrap();
        assert!((&r - &(&two_root / &q(2, 1))).is_zero());
        // √8 = 2√2 and √(4/9) = 2/3: the radicands reduce.
        assert_eq!(q(8, 1).sqrt().unwrap(), &q(2, 1) * &two_root);
        assert_eq!(q(4, 9).sqrt().unwrap(), q(2, 3));
        assert!(q(-1, 1).sqrt().is_none());
        // The value, against f64's own: within one rounding of each part, 2 ulps.
        assert!((r.to_f64() - std::f64::consts::FRAC_1_SQRT_2).abs() <= 2.0 * f64::EPSILON);
    }

    #[test]
    fn a_unit_axis_divided_by_its_norm_has_unit_length() {
        // 1 2 2 has norm 3; 1 1 1 has norm √3.
        for axis in [[1, 2, 2], [1, 1, 1], [3, 0, 7]] {
            let k = axis.map(|a| q(a, 1));
            let n2 = &(&(&k[0] * &k[0]) + &(&k[1] * &k[1])) + &(&k[2] * &k[2]);
            let n = n2.sqrt().unwrap();
            let unit = k.map(|c| &c / &n);
            let length2 = unit.iter().fold(Exact::zero(), |s, c| &s + &(c * c));
            assert!(length2.is_one(), "{axis:?}: {length2}");
        }
    }

    #[test]
    fn constants_beyond_sixty_four_bits_round_and_beyond_f64_are_refused() {
        let mut g = Graph::new();
        let third = q(1, 3);
        let id = third.node(&mut g).unwrap();
        assert!(matches!(g.node(id), kane_codegen::Node::Num(_)));
        let big = Exact::rational(BigRational::new(BigInt::from(10).pow(30) + 1, BigInt::from(7)));
        let id = big.node(&mut g).unwrap();
        let x = g.eval(&[id], &|_| 0.0)[0];
        // 1e30 / 7 to within the two roundings of `big_rational_to_f64`.
        assert!((x - 1e30 / 7.0).abs() <= 4.0 * f64::EPSILON * x, "{x}");
        let huge = Exact::rational(BigRational::from_integer(BigInt::from(10).pow(400)));
        assert!(huge.node(&mut g).is_err());
    }
}
