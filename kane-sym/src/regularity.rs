//! Whether a derived model can be solved for `u'` at all, decided at derivation.
//!
//! `u_I'` comes from the `p × p` matrix `A2 Q A2ᵀ` (Eq. 19 reduced by `A1 = [-A I]`), which is
//! positive semi-definite: a Gram matrix of the partial velocities weighted by mass and
//! inertia. It is singular at *every* configuration when some combination of the independent
//! speeds moves no mass (a speed too many for the body's freedoms, a massless carrier). Such a
//! model derives and emits without complaint, then fails at every call; a symbolic inversion
//! of it divides by zero. So it is found here, numerically: the matrix is evaluated at a few
//! pseudo-random states (coordinates, time, parameters in generic ranges; the same states in
//! every run) and its rank is read off a symmetric pivoted elimination. Singular at every
//! sample means singular for all states, up to the chance that all samples hit a special
//! configuration, which generic values make negligible.

#[cfg(feature = "cas")]
use crate::error::{KaneError, Result};
#[cfg(feature = "cas")]
use crate::kane::KaneEquations;
use kane_codegen::{Var, VarKind};

/// Samples of the state; the matrix must be singular at every one to be refused.
#[cfg(feature = "cas")]
const SAMPLES: usize = 3;

/// A pivot of the unit-diagonal scaled matrix below this counts as zero. Rank-deficient
/// matrices leave pivots at rounding level (~1e-16); a regular one would need speeds whose
/// partial velocities are parallel to within 1e-5 radians at every sample to fall below it.
pub(crate) const RELATIVE_PIVOT: f64 = 1e-10;

/// Refuse a model whose `A2 Q A2ᵀ` is singular at every sampled state, naming a combination
/// of independent speeds that carries no mass.
#[cfg(feature = "cas")]
pub(crate) fn check(eqs: &KaneEquations, unit_norm: &[Vec<usize>]) -> Result<()> {
    let (n, p) = (eqs.n_speeds(), eqs.n_independent);
    if p == 0 {
        return Ok(());
    }
    let mut atoms: Vec<_> = eqs.q_matrix.iter().flatten().cloned().collect();
    atoms.extend(eqs.a.iter().flatten().cloned());
    let (graph, roots) = crate::lower::lower_atoms(eqs, &atoms)?;
    let mut null = None;
    for sample in 0..SAMPLES {
        let value = |v: Var| generic_value_on(v, sample, unit_norm);
        let x = graph.eval(&roots, &value);
        if x.iter().any(|v| !v.is_finite()) {
            return Ok(()); // a special configuration after all: nothing is claimed
        }
        let (q, a) = x.split_at(n * n);
        let m = reduced(q, a, n, p);
        match null_vector(&m, p) {
            Some(v) if sample == 0 => null = Some(v),
            Some(_) => {}
            None => return Ok(()),
        }
    }
    let names = eqs.speed_names();
    Err(KaneError::StructurallySingular {
        matrix: if n == p { "the mass matrix Q" } else { "the reduced mass matrix A2 Q A2^T" },
        null_combination: combination(&null.expect("set at sample 0"), &names[..p]),
    })
}

/// [`generic_value`], with each group of coordinates of unit norm (`groups`: a quaternion's
/// four, as coordinate indices) divided by its norm, so the sample is a configuration the
/// model can be in.
#[cfg(feature = "cas")]
pub(crate) fn generic_value_on(v: Var, k: usize, groups: &[Vec<usize>]) -> f64 {
    let group = groups.iter().find(|g| v.kind == VarKind::Coordinate && g.contains(&v.index));
    match group {
        Some(g) => {
            let norm = g.iter().map(|&i| generic_value(Var { kind: VarKind::Coordinate, index: i }, k).powi(2));
            generic_value(v, k) / norm.sum::<f64>().sqrt()
        }
        None => generic_value(v, k),
    }
}

/// A value for variable `v` at sample `k`: coordinates and time in ±1.5, parameters and
/// inputs in [0.5, 1.5], from a fixed hash so every run checks the same states.
pub(crate) fn generic_value(v: Var, k: usize) -> f64 {
    let kind = match v.kind {
        VarKind::Time => 0,
        VarKind::Coordinate => 1,
        VarKind::Speed => 2,
        VarKind::Acceleration => 3,
        VarKind::Parameter => 4,
        VarKind::Input => 5,
        VarKind::Correction => 6,
    };
    let mut h = (kind as u64) << 48 ^ (v.index as u64) << 16 ^ k as u64;
    // splitmix64
    h = h.wrapping_add(0x9e37_79b9_7f4a_7c15);
    h = (h ^ (h >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    h = (h ^ (h >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    h ^= h >> 31;
    let unit = (h >> 11) as f64 / (1u64 << 53) as f64;
    match v.kind {
        VarKind::Parameter | VarKind::Input => 0.5 + unit,
        _ => 3.0 * unit - 1.5,
    }
}

#[cfg(feature = "cas")]
/// `A2 Q A2ᵀ` from `Q` (`n × n`, row-major) and `A` (`(n - p) × p`, row-major), `A2 = [I Aᵀ]`.
fn reduced(q: &[f64], a: &[f64], n: usize, p: usize) -> Vec<f64> {
    // A2[r][j]: 1 for j = r < p, A[j - p][r] for j >= p.
    let a2 = |r: usize, j: usize| if j < p { f64::from(u8::from(j == r)) } else { a[(j - p) * p + r] };
    let mut a2q = vec![0.0; p * n];
    for r in 0..p {
        for j in 0..n {
            a2q[r * n + j] = (0..n).map(|k| a2(r, k) * q[k * n + j]).sum();
        }
    }
    let mut m = vec![0.0; p * p];
    for r in 0..p {
        for s in 0..p {
            m[r * p + s] = (0..n).map(|j| a2q[r * n + j] * a2(s, j)).sum();
        }
    }
    m
}

/// A vector `x` with `m x ≈ 0` when the symmetric positive semi-definite `m` (`p × p`) is
/// numerically singular; `None` when it is regular. The matrix is first scaled to a unit
/// diagonal (`D^-1/2 m D^-1/2`), so speeds of very different scales (a heavy base, a light
/// finger) do not look singular; then symmetric elimination pivots on the largest remaining
/// diagonal entry (pivoted Cholesky's order).
#[cfg(feature = "cas")]
pub(crate) fn null_vector(m: &[f64], p: usize) -> Option<Vec<f64>> {
    let d: Vec<f64> = (0..p).map(|i| m[i * p + i]).collect();
    if let Some(k) = d.iter().position(|&v| v <= 0.0) {
        let mut x = vec![0.0; p];
        x[k] = 1.0;
        return Some(x);
    }
    // sqrt(d_i) sqrt(d_j), not sqrt(d_i d_j): the product of two large diagonals overflows.
    let scaled: Vec<f64> = (0..p * p).map(|k| m[k] / (d[k / p].sqrt() * d[k % p].sqrt())).collect();
    let mut s = scaled.clone();
    let mut pivots = Vec::new();
    let mut free: Vec<usize> = (0..p).collect();
    while !free.is_empty() {
        let (k, &j) = free.iter().enumerate().max_by(|a, b| s[a.1 * p + a.1].total_cmp(&s[b.1 * p + b.1]))?;
        if s[j * p + j] <= RELATIVE_PIVOT {
            // Singular: x[j] = 1, the other free entries 0, the pivots from m[piv, piv] x = -m[piv, j].
            let y = back_solve(&scaled, p, &pivots, j);
            let x: Vec<f64> = y.iter().zip(&d).map(|(y, d)| y / d.sqrt()).collect();
            let norm = x.iter().map(|v| v.abs()).fold(0.0, f64::max);
            return Some(x.iter().map(|v| v / norm).collect());
        }
        free.remove(k);
        for &r in &free {
            let f = s[r * p + j] / s[j * p + j];
            for &c in &free {
                s[r * p + c] -= f * s[j * p + c];
            }
        }
        pivots.push(j);
    }
    None
}

/// The null vector with `x[j] = 1` and the pivot entries solving `m[piv][piv] x = -m[piv][j]`.
#[cfg(feature = "cas")]
fn back_solve(m: &[f64], p: usize, pivots: &[usize], j: usize) -> Vec<f64> {
    let r = pivots.len();
    // Dense Gaussian elimination with partial pivoting on the small r × r system.
    let mut a: Vec<Vec<f64>> =
        pivots.iter().map(|&i| pivots.iter().map(|&c| m[i * p + c]).chain([-m[i * p + j]]).collect()).collect();
    for col in 0..r {
        let best = (col..r).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs())).expect("non-empty");
        a.swap(col, best);
        for row in col + 1..r {
            let f = a[row][col] / a[col][col];
            for c in col..=r {
                a[row][c] -= f * a[col][c];
            }
        }
    }
    let mut y = vec![0.0; r];
    for row in (0..r).rev() {
        let tail: f64 = (row + 1..r).map(|c| a[row][c] * y[c]).sum();
        y[row] = (a[row][r] - tail) / a[row][row];
    }
    let mut x = vec![0.0; p];
    x[j] = 1.0;
    for (&i, v) in pivots.iter().zip(y) {
        x[i] = v;
    }
    x
}

/// `u3 - u4`, `u1 + 0.5*u2`: the combination with its largest coefficient 1 in magnitude,
/// negligible coefficients left out.
pub(crate) fn combination(x: &[f64], names: &[String]) -> String {
    let lead = x.iter().copied().find(|v| v.abs() > 1e-6).unwrap_or(1.0).signum();
    let mut out = String::new();
    for (c, name) in x.iter().map(|v| v * lead).zip(names) {
        if c.abs() < 1e-6 {
            continue;
        }
        let sign = if c < 0.0 { "-" } else { "+" };
        if !out.is_empty() {
            out.push_str(&format!(" {sign} "));
        } else if c < 0.0 {
            out.push('-');
        }
        let mag = c.abs();
        if (mag - 1.0).abs() < 1e-9 {
            out.push_str(name);
        } else {
            let digits = format!("{mag:.4}");
            out.push_str(&format!("{}*{name}", digits.trim_end_matches('0').trim_end_matches('.')));
        }
    }
    out
}

#[cfg(all(test, feature = "cas"))]
mod tests {
    use super::*;

    #[test]
    fn a_rank_deficient_matrix_has_its_null_vector_named() {
        // Rows (1, 1, 0), (1, 1, 0), (0, 0, 2): u1 - u2 carries nothing.
        let m = [1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 2.0];
        let x = null_vector(&m, 3).expect("singular");
        let names: Vec<String> = ["u1", "u2", "u3"].map(String::from).into();
        assert_eq!(combination(&x, &names), "u1 - u2");
        // Regular: a diagonal spread over twelve orders of magnitude, and a coupled pair.
        assert!(null_vector(&[1e6, 0.0, 0.0, 1e-6], 2).is_none());
        assert!(null_vector(&[1e6, 0.9, 0.9, 1e-6], 2).is_none());
        // Singular across scales: rows (1e6, 1e3), (1e3, 1): 1e-3*u1 - u2... as a unit lead.
        let x = null_vector(&[1e6, 1e3, 1e3, 1.0], 2).expect("singular");
        assert_eq!(combination(&x, &names[..2]), "0.001*u1 - u2");
    }

    #[test]
    fn the_reduction_follows_a2() {
        // n = 2, p = 1, A = [2]: A2 = [1 2], A2 Q A2^T = q00 + 4 q01 + 4 q11 with q01 = q10.
        let q = [1.0, 0.5, 0.5, 3.0];
        assert_eq!(reduced(&q, &[2.0], 2, 1), vec![1.0 + 2.0 * 2.0 * 0.5 + 4.0 * 3.0]);
    }
}
