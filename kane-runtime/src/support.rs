//! Helpers that generated modules implementing [`Model`](crate::Model) call, so each module
//! does not repeat them. (Standalone generated modules carry their own copies.) Available
//! without `std`.

use crate::model::EvalError;

/// `Err(NonFinite)` naming the first value of `output` that is NaN or infinite.
#[inline]
pub fn check_finite(values: &[f64], output: &'static str) -> Result<(), EvalError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(EvalError::NonFinite { output, index }),
        None => Ok(()),
    }
}

/// A slice argument as a fixed-size array, or `Err(Dimension)` naming the argument.
#[inline]
pub fn fixed<'a, const N: usize>(s: &'a [f64], argument: &'static str) -> Result<&'a [f64; N], EvalError> {
    s.try_into().map_err(|_| EvalError::Dimension { argument, expected: N, found: s.len() })
}

/// A mutable slice argument as a fixed-size array, or `Err(Dimension)`.
#[inline]
pub fn fixed_mut<'a, const N: usize>(s: &'a mut [f64], argument: &'static str) -> Result<&'a mut [f64; N], EvalError> {
    let found = s.len();
    s.try_into().map_err(|_| EvalError::Dimension { argument, expected: N, found })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helpers_name_the_problem() {
        assert_eq!(check_finite(&[1.0, f64::NAN], "u_dot"), Err(EvalError::NonFinite { output: "u_dot", index: 1 }));
        assert_eq!(check_finite(&[1.0, 2.0], "u_dot"), Ok(()));
        let v = [1.0, 2.0, 3.0];
        assert!(fixed::<3>(&v, "q").is_ok());
        assert_eq!(fixed::<2>(&v, "q").unwrap_err(), EvalError::Dimension { argument: "q", expected: 2, found: 3 });
    }
}
