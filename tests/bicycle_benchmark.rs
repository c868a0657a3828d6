//! The Whipple bicycle against the published benchmark (Meijaard, Papadopoulos, Ruina and
//! Schwab 2007, Proc. R. Soc. A 463, eqs. (A1)–(A3) and Table 2): the lean/steer matrices, the
//! weave and capsize speeds and the upright eigenvalues, all read off the generated
//! linearization of the nonlinear model (`kane_examples::bicycle`).

use kane_examples::bicycle::{benchmark_matrices, benchmark_parameters};

/// The published values, to the digits printed in the paper.
const M: [[f64; 2]; 2] = [[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]];
const C1: [[f64; 2]; 2] = [[0.0, 33.86641391492494], [-0.85035641456978, 1.68540397397560]];
const K0: [[f64; 2]; 2] = [[-80.95, -2.59951685249872], [-2.59951685249872, -0.80329488458618]];
const K2: [[f64; 2]; 2] = [[0.0, 76.59734589573222], [0.0, 2.65431523794604]];
const V_WEAVE: f64 = 4.29238253634111;
const V_CAPSIZE: f64 = 6.02426201538837;

/// Every published digit: the paper prints 15 significant digits (14 decimals), so a value
/// matches when it rounds to the printed one, |x - printed| <= half a unit of the last printed
/// decimal, plus the f64 rounding of our evaluation (a few ulps of the matrix's largest entry,
/// which bounds the error of entries that are exactly zero in the paper).
fn assert_matrix(name: &str, ours: [[f64; 2]; 2], published: [[f64; 2]; 2]) {
    let scale = published.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    for i in 0..2 {
        for j in 0..2 {
            let tol = 0.5e-14 + 16.0 * f64::EPSILON * scale;
            let err = (ours[i][j] - published[i][j]).abs();
            assert!(
                err <= tol,
                "{name}[{i}][{j}] = {} vs published {} (|diff| {err:.1e} > {tol:.1e})",
                ours[i][j],
                published[i][j]
            );
        }
    }
}

#[test]
fn lean_steer_matrices_match_the_published_benchmark() {
    let b = benchmark_matrices(&benchmark_parameters().unwrap()).unwrap();
    assert_matrix("M", b.m, M);
    assert_matrix("C1", b.c1, C1);
    assert_matrix("K0", b.k0, K0);
    assert_matrix("K2", b.k2, K2);
}

#[test]
fn linearization_is_of_the_benchmark_form_in_speed() {
    // C(v) = v C1 and K(v) = g K0 + v^2 K2 are properties of the physics, not imposed by the
    // extraction (which reads C1 and K2 at v = 1 only): check them at other speeds. Tolerance:
    // the rounding of the generated Jacobians, ~1e-13 of the entries' scale (~100).
    let p = benchmark_parameters().unwrap();
    let b = benchmark_matrices(&p).unwrap();
    for v in [0.5, 3.0, 7.5] {
        let (_, c, k) = kane_examples::bicycle::lean_steer(&p, v).unwrap();
        for i in 0..2 {
            for j in 0..2 {
                assert!((c[i][j] - v * b.c1[i][j]).abs() < 1e-11, "C({v})[{i}][{j}]");
                assert!((k[i][j] - (b.g * b.k0[i][j] + v * v * b.k2[i][j])).abs() < 1e-11, "K({v})[{i}][{j}]");
            }
        }
    }
}

#[test]
fn weave_and_capsize_speeds_match_the_published_benchmark() {
    let b = benchmark_matrices(&benchmark_parameters().unwrap()).unwrap();
    let (vw, vc) = (b.weave_speed().unwrap(), b.capsize_speed().unwrap());
    // 1e-12 is the requirement; the published values carry 15 significant digits.
    assert!((vw - V_WEAVE).abs() < 1e-12, "weave speed {vw} vs {V_WEAVE}");
    assert!((vc - V_CAPSIZE).abs() < 1e-12, "capsize speed {vc} vs {V_CAPSIZE}");
}

#[test]
fn upright_eigenvalues_at_rest_match_the_published_table() {
    // Table 2 at v = 0: two real pairs, +-3.13164324790656 and +-5.53094371765393 (inverted
    // pendulum modes). Tolerance: the printed digits (1e-13) plus the eigen solver's backward
    // error on a matrix of norm ~100 (~1e-13).
    let b = benchmark_matrices(&benchmark_parameters().unwrap()).unwrap();
    let ev = b.eigenvalues(0.0);
    let expected = [-5.53094371765393, -3.13164324790656, 3.13164324790656, 5.53094371765393];
    for (e, x) in ev.iter().zip(expected) {
        assert!(e.1.abs() < 1e-12 && (e.0 - x).abs() < 2e-13, "eigenvalue {e:?} vs {x}");
    }
}
