//! Exact numbers from the ways engineers write them: integers, fractions, decimals, `f64`.
//!
//! Every value that enters a model is an exact rational, so the derivation can cancel and fold
//! it. A decimal string is exact as written (`"9.80665"` is 980665/100000). An `f64` is taken
//! as the decimal of its shortest round-trip representation (what `{}` prints: `0.1_f64`
//! is 1/10, not the binary fraction nearest to it), which is what the person who typed the
//! literal meant.

use crate::error::{KaneError, Result};
use symbolica::atom::Atom;

/// An exact rational `± digits × 10^exponent` or `numerator / denominator`; equal when their
/// values are.
#[derive(Clone, Debug)]
pub struct Number {
    negative: bool,
    /// Decimal digits of the numerator's magnitude (no sign, no leading zeros but `"0"`).
    digits: String,
    /// Power of ten the digits are scaled by.
    exponent: i32,
    /// A denominator besides the power of ten (1 for decimals).
    denominator: i64,
}

impl Number {
    /// Parse a decimal: `[+-]digits[.digits][(e|E)[+-]digits]`.
    ///
    /// ```
    /// use kane_sym::Number;
    /// assert_eq!(Number::parse("9.80665").unwrap(), Number::parse("980665e-5").unwrap());
    /// assert_eq!(Number::parse("-0.5").unwrap(), Number::from((-1, 2)));
    /// assert!(Number::parse("1.2.3").is_err() && Number::parse("").is_err() && Number::parse("NaN").is_err());
    /// ```
    pub fn parse(text: &str) -> std::result::Result<Number, &'static str> {
        let t = text.trim();
        let (negative, t) = match t.as_bytes().first() {
            Some(b'-') => (true, &t[1..]),
            Some(b'+') => (false, &t[1..]),
            _ => (false, t),
        };
        let (mantissa, exp) = match t.find(['e', 'E']) {
            Some(k) => (&t[..k], t[k + 1..].parse::<i32>().map_err(|_| "the exponent is not an integer")?),
            None => (t, 0),
        };
        let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
        if int.is_empty() && frac.is_empty() {
            return Err("no digits");
        }
        if !int.bytes().chain(frac.bytes()).all(|b| b.is_ascii_digit()) {
            return Err("not a decimal number (digits, one `.`, an optional exponent)");
        }
        let frac_len = i32::try_from(frac.len()).map_err(|_| "too many digits")?;
        let exponent = exp.checked_sub(frac_len).ok_or("the exponent is out of range")?;
        Ok(Number::decimal(negative, format!("{int}{frac}"), exponent))
    }

    fn decimal(negative: bool, digits: String, exponent: i32) -> Number {
        let trimmed = digits.trim_start_matches('0');
        let digits = if trimmed.is_empty() { "0".to_string() } else { trimmed.to_string() };
        // Normal form: no trailing zeros in the digits, so equal values compare equal.
        let zeros = if digits == "0" { 0 } else { digits.len() - digits.trim_end_matches('0').len() };
        let exponent = if digits == "0" { 0 } else { exponent + zeros as i32 };
        let digits = digits[..digits.len() - zeros].to_string();
        Number { negative: negative && digits != "0", digits, exponent, denominator: 1 }
    }

    /// The exact rational as a symbolic constant.
    pub fn to_atom(&self) -> Atom {
        // The digits in chunks of up to 18, each exact in an i64.
        let mut value = Atom::num(0);
        for chunk in self.digits.as_bytes().chunks(18) {
            let c: i64 = std::str::from_utf8(chunk).expect("ascii digits").parse().expect("at most 18 digits");
            value = value * pow10(chunk.len() as u32) + Atom::num(c);
        }
        let scale = pow10(self.exponent.unsigned_abs());
        let value = if self.exponent >= 0 { value * scale } else { value / scale };
        let value = value / Atom::num(self.denominator);
        if self.negative { -value } else { value }
    }
}

fn pow10(k: u32) -> Atom {
    let mut p = Atom::num(1);
    for _ in 0..k / 18 {
        p *= Atom::num(1_000_000_000_000_000_000i64);
    }
    p * Atom::num(10i64.pow(k % 18))
}

impl PartialEq for Number {
    fn eq(&self, other: &Number) -> bool {
        self.to_atom() == other.to_atom()
    }
}

impl std::fmt::Display for Number {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let sign = if self.negative { "-" } else { "" };
        write!(f, "{sign}{}", self.digits)?;
        if self.exponent != 0 {
            write!(f, "e{}", self.exponent)?;
        }
        if self.denominator != 1 {
            write!(f, "/{}", self.denominator)?;
        }
        Ok(())
    }
}

impl From<i64> for Number {
    fn from(n: i64) -> Number {
        Number::decimal(n < 0, n.unsigned_abs().to_string(), 0)
    }
}

impl From<i32> for Number {
    fn from(n: i32) -> Number {
        Number::from(i64::from(n))
    }
}

/// `(numerator, denominator)`; the denominator must not be zero ([`IntoNumber`] checks).
impl From<(i64, i64)> for Number {
    fn from((num, den): (i64, i64)) -> Number {
        let mut n = Number::from(num);
        n.negative ^= den < 0 && num != 0;
        n.denominator = den.checked_abs().unwrap_or(i64::MAX);
        n
    }
}

/// Anything a parameter's value may be given as: an integer, `(numerator, denominator)`, a
/// decimal string, an `f64` (the exact decimal it prints as) or a [`Number`].
pub trait IntoNumber {
    /// The exact number, or the value as given and why it has no exact number.
    fn into_number(self) -> std::result::Result<Number, (String, &'static str)>;
}

type Refused = (String, &'static str);

impl IntoNumber for Number {
    fn into_number(self) -> std::result::Result<Number, Refused> {
        Ok(self)
    }
}

impl IntoNumber for i64 {
    fn into_number(self) -> std::result::Result<Number, Refused> {
        Ok(Number::from(self))
    }
}

impl IntoNumber for i32 {
    fn into_number(self) -> std::result::Result<Number, Refused> {
        Ok(Number::from(self))
    }
}

impl IntoNumber for (i64, i64) {
    fn into_number(self) -> std::result::Result<Number, Refused> {
        if self.1 == 0 { Err((format!("{}/0", self.0), "the denominator is zero")) } else { Ok(Number::from(self)) }
    }
}

impl IntoNumber for f64 {
    fn into_number(self) -> std::result::Result<Number, Refused> {
        if !self.is_finite() {
            return Err((self.to_string(), "not a finite number"));
        }
        // `{:e}` prints the shortest digits that read back as the same f64.
        Number::parse(&format!("{self:e}")).map_err(|why| (self.to_string(), why))
    }
}

impl IntoNumber for &str {
    fn into_number(self) -> std::result::Result<Number, Refused> {
        Number::parse(self).map_err(|why| (self.to_string(), why))
    }
}

impl IntoNumber for &String {
    fn into_number(self) -> std::result::Result<Number, Refused> {
        self.as_str().into_number()
    }
}

/// An exact constant for a model's expressions: `kane_sym::number(0.0731)?`,
/// `kane_sym::number("9.80665")?`, `kane_sym::number((1, 3))?`.
///
/// ```
/// let g = kane_sym::number(9.80665).unwrap();
/// assert_eq!(g, kane_sym::number("9.80665").unwrap());
/// assert_eq!(kane_sym::number(0.1).unwrap(), kane_sym::number((1, 10)).unwrap());
/// assert!(kane_sym::number(f64::NAN).is_err());
/// ```
pub fn number(value: impl IntoNumber) -> Result<Atom> {
    let n = value.into_number().map_err(|(value, why)| KaneError::BadValue { name: String::new(), value, why })?;
    Ok(n.to_atom())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        assert_eq!(Number::parse("9.80665").unwrap().to_atom(), Atom::num(196133) / Atom::num(20000));
        assert_eq!(0.0731f64.into_number().unwrap().to_atom(), Atom::num(731) / Atom::num(10000));
        assert_eq!(Number::parse("-1.5e3").unwrap().to_atom(), Atom::num(-1500));
        assert_eq!(Number::parse("0.000").unwrap().to_atom(), Atom::num(0));
        assert_eq!(Number::from((3, -6)).to_atom(), Atom::num(-1) / Atom::num(2));
        // More digits than an i64 holds.
        let big = Number::parse("123456789012345678901234567890").unwrap().to_atom();
        assert_eq!(
            big,
            Atom::num(123456789012345678i64) * Atom::num(1_000_000_000_000i64) + Atom::num(901234567890i64)
        );
        assert_eq!(1e-30f64.into_number().unwrap().to_atom(), Atom::num(1) / pow10(30));
    }

    #[test]
    fn bad_numbers_say_why() {
        assert!(f64::INFINITY.into_number().is_err());
        assert!((1, 0).into_number().is_err());
        assert!("1,5".into_number().is_err());
        assert!("e5".into_number().is_err());
    }
}
