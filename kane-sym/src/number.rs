//! Exact numbers from the ways engineers write them: integers, fractions, decimals, `f64`.
//!
//! Every value that enters a model is an exact rational, so the derivation can cancel and fold
//! it. A decimal string is exact as written (`"9.80665"` is 980665/100000). An `f64` is taken
//! as the decimal of its shortest round-trip representation (what `{}` prints: `0.1_f64`
//! is 1/10, not the binary fraction nearest to it), which is what the person who typed the
//! literal meant.

#[cfg(feature = "cas")]
use crate::error::{KaneError, Result};
#[cfg(feature = "cas")]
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
    /// The work is bounded on any text: a number of more than [`Number::MAX_TEXT`]
    /// characters is refused, and so is a nonzero value whose magnitude lies outside
    /// `1e-400 ..= 1e400` ([`Number::MAX_EXPONENT`]: an `f64` holds 4.9e-324 to 1.8e308, so
    /// such a value has no `f64` and no physical meaning in a model). More than
    /// [`Number::MAX_DIGITS`] significant digits are rounded to that many (half to even):
    /// still 23 digits beyond what an `f64` resolves, so the `f64` of the value is unchanged
    /// but for a tie within 1e-40 of it.
    ///
    /// ```
    /// use kane_sym::Number;
    /// assert_eq!(Number::parse("9.80665").unwrap(), Number::parse("980665e-5").unwrap());
    /// assert_eq!(Number::parse("-0.5").unwrap(), Number::from((-1, 2)));
    /// assert!(Number::parse("1.2.3").is_err() && Number::parse("").is_err() && Number::parse("NaN").is_err());
    /// assert!(Number::parse("1e-1000000").is_err() && Number::parse("1e-320").is_ok());
    /// ```
    pub fn parse(text: &str) -> std::result::Result<Number, &'static str> {
        let t = text.trim();
        if t.len() > Self::MAX_TEXT {
            return Err("longer than 1000 characters");
        }
        let (negative, t) = match t.as_bytes().first() {
            Some(b'-') => (true, &t[1..]),
            Some(b'+') => (false, &t[1..]),
            _ => (false, t),
        };
        let (mantissa, exp) = match t.find(['e', 'E']) {
            Some(k) => (&t[..k], exponent(&t[k + 1..])?),
            None => (t, 0),
        };
        let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
        if int.is_empty() && frac.is_empty() {
            return Err("no digits");
        }
        if !int.bytes().chain(frac.bytes()).all(|b| b.is_ascii_digit()) {
            return Err("not a decimal number (digits, one `.`, an optional exponent)");
        }
        // |frac| <= MAX_TEXT and |exp| is bounded by `exponent`, so this cannot overflow.
        let n = Number::decimal(negative, format!("{int}{frac}"), exp - frac.len() as i32);
        if n.digits != "0" {
            let magnitude = n.exponent + n.digits.len() as i32 - 1;
            if magnitude.abs() > Self::MAX_EXPONENT {
                return Err("the magnitude is outside 1e-400 ..= 1e400 (an f64 holds 4.9e-324 to 1.8e308)");
            }
        }
        Ok(n.rounded(Self::MAX_DIGITS))
    }

    /// The longest text [`Number::parse`] reads.
    pub const MAX_TEXT: usize = 1000;
    /// The largest power of ten of a nonzero value's leading digit that [`Number::parse`]
    /// accepts, either way.
    pub const MAX_EXPONENT: i32 = 400;
    /// The significant digits [`Number::parse`] keeps exactly; more are rounded.
    pub const MAX_DIGITS: usize = 40;

    /// The value rounded to `keep` significant digits, half to even.
    fn rounded(self, keep: usize) -> Number {
        if self.digits.len() <= keep {
            return self;
        }
        let (head, tail) = self.digits.split_at(keep);
        let mut digits: Vec<u8> = head.bytes().collect();
        let half = tail.as_bytes()[0].cmp(&b'5').then_with(|| {
            if tail[1..].bytes().any(|b| b != b'0') { std::cmp::Ordering::Greater } else { std::cmp::Ordering::Equal }
        });
        let odd = digits.last().is_some_and(|d| (d - b'0') % 2 == 1);
        if half.is_gt() || (half.is_eq() && odd) {
            let mut k = digits.len();
            loop {
                if k == 0 {
                    digits.insert(0, b'1');
                    break;
                }
                k -= 1;
                if digits[k] == b'9' {
                    digits[k] = b'0';
                } else {
                    digits[k] += 1;
                    break;
                }
            }
        }
        let exponent = self.exponent + tail.len() as i32;
        Number::decimal(self.negative, String::from_utf8(digits).expect("ascii digits"), exponent)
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

    /// The nearest `f64` (within an ulp or two: the decimal is read as `f64`, then divided by
    /// the denominator), for checks that need an order or a size.
    pub fn to_f64(&self) -> f64 {
        let sign = if self.negative { "-" } else { "" };
        let decimal: f64 = format!("{sign}{}e{}", self.digits, self.exponent).parse().unwrap_or(f64::NAN);
        decimal / self.denominator as f64
    }

    /// The exact rational.
    pub fn to_rational(&self) -> num_rational::BigRational {
        use num_bigint::BigInt;
        let digits: BigInt = self.digits.parse().expect("decimal digits");
        let scale = BigInt::from(10).pow(self.exponent.unsigned_abs());
        let (num, den) = if self.exponent >= 0 { (digits * scale, BigInt::from(1)) } else { (digits, scale) };
        let value = num_rational::BigRational::new(num, den * BigInt::from(self.denominator));
        if self.negative { -value } else { value }
    }

    /// The exact rational as a constant of a tree ([`crate::exact`]).
    pub(crate) fn to_exact(&self) -> crate::exact::Exact {
        crate::exact::Exact::rational(self.to_rational())
    }

    /// The exact rational as a symbolic constant. Symbolica's lock is taken first
    /// ([`crate::allowance`]); if it cannot be, the reason is said once on stderr.
    #[cfg(feature = "cas")]
    pub fn to_atom(&self) -> Atom {
        crate::allowance::acquire_or_warn();
        self.to_exact().to_atom()
    }
}

/// A decimal exponent's text, refused beyond what any accepted value needs (the digits may
/// shift it by at most [`Number::MAX_TEXT`]).
fn exponent(text: &str) -> std::result::Result<i32, &'static str> {
    let digits = text.trim_start_matches(['+', '-']);
    if digits.is_empty() || text.len() - digits.len() > 1 || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return Err("the exponent is not an integer");
    }
    let bound = (Number::MAX_EXPONENT as usize + Number::MAX_TEXT) as i32;
    match text.parse::<i32>() {
        Ok(e) if e.abs() <= bound => Ok(e),
        _ => Err("the exponent is beyond ±1400 (no number of up to 1000 characters within 1e-400 ..= 1e400 needs it)"),
    }
}

impl PartialEq for Number {
    fn eq(&self, other: &Number) -> bool {
        self.to_rational() == other.to_rational()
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
#[cfg(feature = "cas")]
pub fn number(value: impl IntoNumber) -> Result<Atom> {
    crate::allowance::acquire()?;
    let n = value.into_number().map_err(|(value, why)| KaneError::BadValue { name: String::new(), value, why })?;
    Ok(n.to_atom())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        use num_bigint::BigInt;
        use num_rational::BigRational;
        let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
        assert_eq!(Number::parse("9.80665").unwrap().to_rational(), q(196133, 20000));
        assert_eq!(0.0731f64.into_number().unwrap().to_rational(), q(731, 10000));
        assert_eq!(Number::parse("-1.5e3").unwrap().to_rational(), q(-1500, 1));
        assert_eq!(Number::parse("0.000").unwrap().to_rational(), q(0, 1));
        assert_eq!(Number::from((3, -6)).to_rational(), q(-1, 2));
        // More digits than an i64 holds.
        let big = Number::parse("123456789012345678901234567890").unwrap().to_rational();
        let expected = BigInt::from(123456789012345678i64) * BigInt::from(1_000_000_000_000i64) + 901234567890i64;
        assert_eq!(big, BigRational::from_integer(expected));
        assert_eq!(1e-30f64.into_number().unwrap().to_rational(), BigRational::new(1.into(), BigInt::from(10).pow(30)));
    }

    /// `10^k` built from i64 factors, independently of `Exact`.
    #[cfg(feature = "cas")]
    fn pow10(k: u32) -> Atom {
        let mut p = Atom::num(1);
        for _ in 0..k / 18 {
            p *= Atom::num(1_000_000_000_000_000_000i64);
        }
        p * Atom::num(10i64.pow(k % 18))
    }

    /// The symbolic constant is the same rational.
    #[cfg(feature = "cas")]
    #[test]
    fn atoms_are_the_rationals() {
        assert_eq!(Number::parse("9.80665").unwrap().to_atom(), Atom::num(196133) / Atom::num(20000));
        assert_eq!(Number::from((3, -6)).to_atom(), Atom::num(-1) / Atom::num(2));
        assert_eq!(1e-30f64.into_number().unwrap().to_atom(), Atom::num(1) / pow10(30));
    }

    #[test]
    fn bad_numbers_say_why() {
        assert!(f64::INFINITY.into_number().is_err());
        assert!((1, 0).into_number().is_err());
        assert!("1,5".into_number().is_err());
        assert!("e5".into_number().is_err());
    }

    #[test]
    fn parsing_is_bounded_and_says_what_it_refuses() {
        // The limits exactly: 1e400 and 1e-400 pass, one decade beyond does not.
        assert!(Number::parse("1e400").is_ok() && Number::parse("9.9e-401").is_err());
        assert!(Number::parse("1e-400").is_ok() && Number::parse("10e400").is_err());
        // The exponent text is bounded before any work is done with it.
        let why = Number::parse("1e-1000000").unwrap_err();
        assert!(why.contains("exponent"), "{why}");
        assert!(Number::parse("1e99999999999999999999").is_err());
        // A long text is refused by its length, whatever its digits.
        let long = format!("0.{}", "1".repeat(Number::MAX_TEXT));
        assert!(Number::parse(&long).unwrap_err().contains("1000 characters"));
        // Leading zeros count towards the magnitude, not towards the significant digits.
        let tiny = format!("0.{}1", "0".repeat(450));
        assert!(Number::parse(&tiny).is_err());
    }

    #[test]
    fn more_than_forty_significant_digits_round_half_to_even() {
        let forty = "1234567890123456789012345678901234567890";
        let n = |s: &str| Number::parse(s).unwrap();
        // Below half: truncated; above half: rounded up; a tie goes to the even digit.
        assert_eq!(n(&format!("{forty}4")), n(&format!("{forty}0")));
        assert_eq!(n(&format!("{forty}51")), n("1234567890123456789012345678901234567891e2"));
        assert_eq!(n(&format!("{forty}5")), n(&format!("{forty}0")));
        assert_eq!(n("1234567890123456789012345678901234567891.5"), n("1234567890123456789012345678901234567892"));
        // A carry through nines adds a digit.
        let nines = "9".repeat(41);
        assert_eq!(n(&nines), n("1e41"));
        // The f64 of a rounded value is the f64 of the text.
        let pi = "3.14159265358979323846264338327950288419716939937510";
        assert_eq!(n(pi).to_string().parse::<f64>().unwrap(), pi.parse::<f64>().unwrap());
    }
}
