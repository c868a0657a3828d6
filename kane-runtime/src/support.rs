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

/// An array of `R` rows of `C` as the flat array of `N = R * C` entries, row after row,
/// that a generated function writes (`[[f64; NU]; NU]` as `[f64; NU * NU]`), without a copy;
/// `Err(Dimension)` if `N` is not `R * C`.
#[inline]
pub fn flat_mut<'a, T, const R: usize, const C: usize, const N: usize>(
    rows: &'a mut [[T; C]; R],
    argument: &'static str,
) -> Result<&'a mut [T; N], EvalError> {
    rows.as_flattened_mut().try_into().map_err(|_| EvalError::Dimension { argument, expected: N, found: R * C })
}

/// [`flat_mut`] for arrays of matrices (`[[[f64; NU]; 6]; NF]` as `[f64; 6 * NU * NF]`).
#[inline]
pub fn flat3_mut<'a, T, const K: usize, const R: usize, const C: usize, const N: usize>(
    blocks: &'a mut [[[T; C]; R]; K],
    argument: &'static str,
) -> Result<&'a mut [T; N], EvalError> {
    blocks.as_flattened_mut().as_flattened_mut().try_into().map_err(|_| EvalError::Dimension {
        argument,
        expected: N,
        found: K * R * C,
    })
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

    /// Rows are laid out one after another, and a size that is not the product is refused.
    #[test]
    fn flat_views_keep_row_order() {
        let mut m = [[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0]];
        let flat: &mut [f32; 6] = flat_mut(&mut m, "out").unwrap();
        flat[4] = 50.0;
        assert_eq!(m, [[1.0, 2.0, 3.0], [4.0, 50.0, 6.0]]);
        assert_eq!(
            flat_mut::<f32, 2, 3, 5>(&mut m, "out").unwrap_err(),
            EvalError::Dimension { argument: "out", expected: 5, found: 6 }
        );
        let mut blocks = [[[0u8; 2]; 3]; 2];
        let flat: &mut [u8; 12] = flat3_mut(&mut blocks, "out").unwrap();
        flat[7] = 1;
        assert_eq!(blocks[1][0][1], 1);
    }
}
