//! The conversions at the nalgebra boundary: a vector is read as the array it stores, and an
//! output is computed into the storage of the value returned.

use crate::EvalError;
use nalgebra::{ArrayStorage, SMatrix, SVector, Scalar};

/// The array `v` stores (an `SVector`'s storage is one column), without a copy.
#[inline]
pub(super) fn array<R, const N: usize>(v: &SVector<R, N>) -> &[R; N] {
    &v.data.0[0]
}

/// A vector computed by `fill` into its storage.
#[inline]
pub(super) fn vector<R: Copy + Default, const N: usize>(
    fill: impl FnOnce(&mut [R; N]) -> Result<(), EvalError>,
) -> Result<SVector<R, N>, EvalError> {
    let mut out = [R::default(); N];
    fill(&mut out)?;
    Ok(SVector::from_data(ArrayStorage([out])))
}

/// The `ROWS × COLS` matrix whose rows `rows` holds (nalgebra stores columns: the rows are
/// the columns of the transpose, transposed once).
#[inline]
pub(super) fn matrix<R: Scalar, const ROWS: usize, const COLS: usize>(
    rows: [[R; COLS]; ROWS],
) -> SMatrix<R, ROWS, COLS> {
    SMatrix::<R, COLS, ROWS>::from_data(ArrayStorage(rows)).transpose()
}

/// Rows of default entries, for an output to be computed into.
#[inline]
pub(super) fn rows<R: Copy + Default, const ROWS: usize, const COLS: usize>() -> [[R; COLS]; ROWS] {
    [[R::default(); COLS]; ROWS]
}
