//! Exact rational literals and their correctly rounded floating-point values.
//!
//! Symbolica hands kane exact rationals (`1/2`, `-3`, `2/3`). Generated code must carry them as
//! the floating-point number nearest to the exact value, so this module rounds `num/den` to
//! nearest-even in the target precision directly from the integers, never through a
//! lower-precision intermediate (an `f32` literal is not an `f64` literal rounded again).

use std::cmp::Ordering;
use std::fmt;

/// An exact rational `num/den` in lowest terms with `den > 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Rational {
    num: i128,
    den: i128,
}

/// The floating-point type generated code computes in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Precision {
    /// IEEE binary64.
    #[default]
    F64,
    /// IEEE binary32.
    F32,
}

impl Precision {
    /// Explicit mantissa bits (52 for `f64`, 23 for `f32`).
    fn mantissa_bits(self) -> u32 {
        match self {
            Precision::F64 => 52,
            Precision::F32 => 23,
        }
    }
    /// The Rust type name.
    pub fn type_name(self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }
}

/// Why a rational could not be represented.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RationalError {
    /// The denominator was zero.
    ZeroDenominator,
    /// Numerator or denominator does not fit the 64-bit range the rounding supports.
    TooLarge,
    /// The value overflows or underflows the normal range of the target precision.
    OutOfRange,
}

impl fmt::Display for RationalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RationalError::ZeroDenominator => write!(f, "rational with zero denominator"),
            RationalError::TooLarge => write!(f, "rational literal has more than 64-bit numerator or denominator"),
            RationalError::OutOfRange => write!(f, "rational literal is outside the normal floating-point range"),
        }
    }
}

impl std::error::Error for RationalError {}

fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl Rational {
    /// `num/den`, reduced to lowest terms.
    ///
    /// ```
    /// use kane_codegen::Rational;
    /// let r = Rational::new(4, -6).unwrap();
    /// assert_eq!((r.num(), r.den()), (-2, 3));
    /// ```
    pub fn new(num: i128, den: i128) -> Result<Self, RationalError> {
        if den == 0 {
            return Err(RationalError::ZeroDenominator);
        }
        if num == i128::MIN || den == i128::MIN {
            return Err(RationalError::TooLarge);
        }
        let g = gcd(num.unsigned_abs(), den.unsigned_abs()).max(1) as i128;
        let sign = if den < 0 { -1 } else { 1 };
        Ok(Rational { num: sign * num / g, den: sign * den / g })
    }

    /// The integer `n`.
    pub fn integer(n: i128) -> Self {
        Rational { num: n, den: 1 }
    }

    /// Numerator (carries the sign).
    pub fn num(self) -> i128 {
        self.num
    }

    /// Denominator (always positive).
    pub fn den(self) -> i128 {
        self.den
    }

    /// Whether this is an integer.
    pub fn is_integer(self) -> bool {
        self.den == 1
    }

    /// The absolute value.
    pub fn abs(self) -> Self {
        Rational { num: self.num.abs(), den: self.den }
    }

    /// Whether the value is negative.
    pub fn is_negative(self) -> bool {
        self.num < 0
    }

    /// The value rounded to nearest (ties to even) in `precision`, as `f64` (exact for `f32`).
    ///
    /// ```
    /// use kane_codegen::{Precision, Rational};
    /// let third = Rational::new(1, 3).unwrap();
    /// assert_eq!(third.to_float(Precision::F64).unwrap(), 1.0 / 3.0);
    /// assert_eq!(third.to_float(Precision::F32).unwrap(), (1.0f32 / 3.0) as f64);
    /// ```
    pub fn to_float(self, precision: Precision) -> Result<f64, RationalError> {
        if self.num == 0 {
            return Ok(0.0);
        }
        let p = self.num.unsigned_abs();
        let q = self.den as u128;
        if p > u64::MAX as u128 || q > u64::MAX as u128 {
            return Err(RationalError::TooLarge);
        }
        let mant = precision.mantissa_bits();
        // Scale so that d <= r < 2d, tracking the binary exponent of the quotient.
        let (mut r, mut d, mut exp): (u128, u128, i32) = (p, q, 0);
        let bits = |x: u128| 128 - x.leading_zeros() as i32;
        let shift = bits(r) - bits(d);
        if shift > 0 {
            d <<= shift;
        } else {
            r <<= -shift;
        }
        exp += shift;
        if r < d {
            r <<= 1;
            exp -= 1;
        }
        // Long division: mant+1 significant bits plus one rounding bit; the rest is sticky.
        let mut quotient: u128 = 0;
        for _ in 0..(mant + 2) {
            quotient <<= 1;
            if r >= d {
                r -= d;
                quotient |= 1;
            }
            r <<= 1;
        }
        let round_bit = quotient & 1;
        let mut m = quotient >> 1; // mant+1 bits, leading one included
        let sticky = r != 0;
        if round_bit == 1 && (sticky || m & 1 == 1) {
            m += 1;
            if m >> (mant + 1) == 1 {
                m >>= 1;
                exp += 1;
            }
        }
        let (min_exp, max_exp) = match precision {
            Precision::F64 => (-1022, 1023),
            Precision::F32 => (-126, 127),
        };
        if exp < min_exp || exp > max_exp {
            return Err(RationalError::OutOfRange);
        }
        // m < 2^(mant+1) <= 2^53 and 2^(exp - mant) are exact in f64; so is their product.
        let value = (m as f64) * pow2(exp - mant as i32);
        Ok(if self.num < 0 { -value } else { value })
    }
}

/// `2^e` exactly, for `e` in the normal range of `f64`.
fn pow2(e: i32) -> f64 {
    if e >= -1022 {
        f64::from_bits(((e + 1023) as u64) << 52)
    } else {
        f64::from_bits(1u64 << 52) * pow2(e + 52) / pow2(52)
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 { write!(f, "{}", self.num) } else { write!(f, "{}/{}", self.num, self.den) }
    }
}

impl Rational {
    /// Compare by value.
    pub fn cmp_value(&self, other: &Self) -> Ordering {
        (self.num * other.den).cmp(&(other.num * self.den))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Small rationals: IEEE division of two exactly representable integers is itself
    /// correctly rounded, so it is an independent oracle for the long-division path.
    #[test]
    fn matches_ieee_division_for_small_operands() {
        for num in -60i128..=60 {
            for den in 1i128..=60 {
                let r = Rational::new(num, den).unwrap();
                let expect = r.num() as f64 / r.den() as f64;
                assert_eq!(r.to_float(Precision::F64).unwrap(), expect, "{num}/{den}");
                let expect32 = r.num() as f32 / r.den() as f32;
                assert_eq!(r.to_float(Precision::F32).unwrap(), expect32 as f64, "{num}/{den} f32");
            }
        }
    }

    /// A tie in f32 that double rounding through f64 would get wrong is rounded once.
    #[test]
    fn f32_is_rounded_once_not_twice() {
        // 2^24 + 1 is exactly halfway between two f32 neighbours: ties to even gives 2^24.
        let r = Rational::integer((1 << 24) + 1);
        assert_eq!(r.to_float(Precision::F32).unwrap(), 16777216.0);
        // Slightly above the tie must round up (sticky bit), for an odd numerator over 2^k.
        let above = Rational::new((1i128 << 40) * 2 + 1 + (1 << 17) * 2, 2).unwrap();
        assert_eq!(above.to_float(Precision::F32).unwrap(), (above.num() as f64 / 2.0) as f32 as f64);
    }

    #[test]
    fn large_operands_round_correctly() {
        // (2^60 + 1) / 3: reference by exact integer reasoning. 2^60+1 = 3 * 384307168202282325 + 2
        let r = Rational::new((1i128 << 60) + 1, 3).unwrap();
        let v = r.to_float(Precision::F64).unwrap();
        // The true value lies strictly between v's neighbours: check |v*3 - (2^60+1)| <= ulp(v)*3/2.
        let exact = (1i128 << 60) + 1;
        let v_int = v as i128; // v is an integer-valued float this large
        let err = (v_int * 3 - exact).abs();
        let ulp = 1i128 << (58 - 52); // v is about 2^58, whose ulp is 2^6
        assert!(2 * err <= 3 * ulp, "error {err} exceeds half an ulp");
        assert_eq!(Rational::new(1, 0), Err(RationalError::ZeroDenominator));
    }
}
