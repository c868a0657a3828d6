//! The zoo's compiled models against independent formulations in 60-digit arithmetic
//! (`reference/zoo_reference.py`): d'Alembert with hand-written kinematics for the pendulum on
//! a cart, Lagrange multipliers for the four-bar and the sleigh, Newton–Euler with the contact
//! force as an unknown for the rolling disc.
//!
//! States satisfy the constraints (dependent speeds from the velocity constraints, the
//! four-bar closed), because the multiplier and Newton–Euler forms coincide with the
//! acceleration form only there. Tolerance 1e-12 relative, the product's target: each output
//! is at most a few thousand operations on O(1) values (rounding ~1e-13 at worst), and
//! the states avoid the toggle positions where the equations are ill-conditioned.

use kane_tests::{Metric, Rng, compare_with_reference, compare_with_reference_by};
use serde_json::{Value, json};

fn pendulum_cases(n: usize, count: usize, rng: &mut Rng) -> Value {
    let cases: Vec<Value> = (0..count)
        .map(|_| {
            let mut q = serde_json::Map::new();
            let mut u = serde_json::Map::new();
            let mut p = serde_json::Map::new();
            for i in 0..=n {
                q.insert(format!("q{i}"), json!(rng.range(-3.0, 3.0)));
                u.insert(format!("u{i}"), json!(rng.range(-2.0, 2.0)));
                p.insert(format!("m{i}"), json!(rng.range(0.5, 2.0)));
                if i > 0 {
                    p.insert(format!("l{i}"), json!(rng.range(0.5, 1.5)));
                }
            }
            p.insert("g".into(), json!(9.81));
            json!({"q": q, "u": u, "params": p, "inputs": {"F": rng.range(-5.0, 5.0)}})
        })
        .collect();
    json!({"model": format!("pendulum_cart_{n}"), "cases": cases})
}

/// A closed four-bar: pick the crank angle, then solve the loop for the coupler and rocker.
fn four_bar_cases(count: usize, rng: &mut Rng) -> Value {
    let mut cases = Vec::new();
    while cases.len() < count {
        let (la, lb, lc, ln) = (rng.range(0.5, 1.0), rng.range(1.5, 2.5), rng.range(1.2, 2.0), rng.range(1.5, 2.5));
        let q1: f64 = rng.range(-3.1, 3.1);
        // The rocker end (ln + lc cos q3, lc sin q3) is at distance lb from the crank end.
        let (ax, ay) = (la * q1.cos() - ln, la * q1.sin());
        let d = (ax * ax + ay * ay).sqrt();
        let cos_beta = (lc * lc + d * d - lb * lb) / (2.0 * lc * d);
        if !(cos_beta.abs() < 0.95) {
            continue; // not assemblable here, or too near a toggle position
        }
        let q3 = ay.atan2(ax) + cos_beta.acos();
        let (bx, by) = (ln + lc * q3.cos() - la * q1.cos(), lc * q3.sin() - la * q1.sin());
        let q2 = by.atan2(bx);
        // Velocities: Phi_I u1 + Phi_D [u2 u3] = 0.
        let u1 = rng.range(-2.0, 2.0);
        let (a11, a12, a21, a22) = (-lb * q2.sin(), lc * q3.sin(), lb * q2.cos(), -lc * q3.cos());
        let (r1, r2) = (la * q1.sin() * u1, -la * q1.cos() * u1);
        let det = a11 * a22 - a12 * a21;
        if det.abs() < 0.2 {
            continue;
        }
        let (u2, u3) = ((r1 * a22 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det);
        cases.push(json!({"q": {"q1": q1, "q2": q2, "q3": q3}, "u": {"u1": u1, "u2": u2, "u3": u3},
            "params": {"la": la, "lb": lb, "lc": lc, "ln": ln, "m1": rng.range(0.5, 2.0), "m2": rng.range(0.5, 2.0), "g": 9.81}}));
    }
    json!({"model": "four_bar", "cases": cases})
}

fn sleigh_cases(count: usize, rng: &mut Rng) -> Value {
    let cases: Vec<Value> = (0..count)
        .map(|_| {
            // Headings away from +-90 degrees, where u2 = tan(theta) u1 is unbounded.
            let th = rng.range(-1.2, 1.2) + if rng.unit() < 0.5 { 0.0 } else { std::f64::consts::PI };
            let u1 = rng.range(-2.0, 2.0);
            json!({"q": {"x": rng.range(-2.0, 2.0), "y": rng.range(-2.0, 2.0), "theta": th},
                   "u": {"u1": u1, "u2": th.tan() * u1, "u3": rng.range(-2.0, 2.0)},
                   "params": {"m": rng.range(0.5, 3.0), "I": rng.range(0.1, 1.0), "a": rng.range(0.1, 1.0)}})
        })
        .collect();
    json!({"model": "chaplygin_sleigh", "cases": cases})
}

fn disc_cases(count: usize, rng: &mut Rng) -> Value {
    let cases: Vec<Value> = (0..count)
        .map(|_| {
            let (q1, r) = (rng.range(-3.0, 3.0), rng.range(0.2, 1.0));
            let u3 = rng.range(-3.0, 3.0);
            json!({"q": {"q1": q1, "q2": rng.range(-1.2, 1.2), "q3": rng.range(-3.0, 3.0), "q4": rng.range(-2.0, 2.0), "q5": rng.range(-2.0, 2.0)},
                   "u": {"u1": rng.range(-2.0, 2.0), "u2": rng.range(-2.0, 2.0), "u3": u3, "u4": r * u3 * q1.cos(), "u5": r * u3 * q1.sin()},
                   "params": {"m": rng.range(0.5, 3.0), "r": r, "g": 9.81}})
        })
        .collect();
    json!({"model": "rolling_disc", "cases": cases})
}

/// n = 1, 2 are closed forms (component-wise); from n = 3 the generated code solves
/// `T u' = rhs` numerically (norm-wise; measured component-wise the worst is 2e-12 at n = 3 and
/// 1.7e-11 at n = 20, on small components made by cancellation; norm-wise 4e-15 .. 6e-14).
#[test]
fn pendulum_on_a_cart_matches_dalembert() {
    for (n, seed) in [(1, 11u64), (2, 12), (3, 13), (5, 15), (10, 20), (20, 30)] {
        let count = if n >= 10 { 30 } else { 100 };
        let closed_form = n < kane_sym::Inversion::AUTO_MAX_DOF;
        let metric = if closed_form { Metric::Componentwise } else { Metric::Normwise };
        let doc = pendulum_cases(n, count, &mut Rng(0x5DEECE66D ^ seed));
        compare_with_reference_by(&format!("pendulum_cart_{n}"), &doc, "zoo_reference.py", 1e-12, metric);
    }
}

/// Extreme but valid inputs: the double pendulum on a cart with mass ratios from 1e-6 to 1e6
/// and lengths from 1e-4 to 1e4 (each combination of a light/heavy tip and a short/long
/// link), against the 60-digit d'Alembert reference, norm-wise on u'. The mass matrix's
/// condition grows with these ratios, and a backward-stable solve's forward error is
/// ~cond(T) eps. Measured: a light tip or any length ratio keeps 2-50 ulps; a heavy tip
/// (m2 x 1e6) loses to 5e-10 (3e-9 on a short link), consistent with cond(Q) ~ 1e6..1e7 times
/// eps: lost to the problem's conditioning, not to a formula. The bound 1e-6 admits cond(Q) up
/// to ~5e9; an error in a term would be O(1).
#[test]
fn extreme_masses_and_lengths() {
    let mut rng = Rng(0xE7_7E3E);
    for (m_ratio, l_ratio) in
        [(1e-6, 1.0), (1e6, 1.0), (1.0, 1e-4), (1.0, 1e4), (1e-6, 1e-4), (1e6, 1e4), (1e-6, 1e4), (1e6, 1e-4)]
    {
        let mut doc = pendulum_cases(2, 20, &mut rng);
        for c in doc["cases"].as_array_mut().unwrap() {
            let p = c["params"].as_object_mut().unwrap();
            p.insert("m2".into(), json!(p["m2"].as_f64().unwrap() * m_ratio));
            p.insert("l2".into(), json!(p["l2"].as_f64().unwrap() * l_ratio));
        }
        eprint!("mass ratio {m_ratio:e}, length ratio {l_ratio:e}: ");
        compare_with_reference_by("pendulum_cart_2", &doc, "zoo_reference.py", 1e-6, Metric::Normwise);
    }
}

#[test]
fn four_bar_matches_lagrange_multipliers() {
    compare_with_reference("four_bar", &four_bar_cases(100, &mut Rng(0xA5A5_1234)), "zoo_reference.py", 1e-12);
}

#[test]
fn chaplygin_sleigh_matches_lagrange_multipliers() {
    compare_with_reference("chaplygin_sleigh", &sleigh_cases(100, &mut Rng(0xC0FFEE)), "zoo_reference.py", 1e-12);
}

/// Component-wise while the disc (p = 3) is in closed form, norm-wise if `Inversion::Auto`
/// solves it numerically (its constraint force on `u2` is zero exactly; a solve leaves ~1e-14
/// there, 4e-12 of the component-wise measure's 1e-3 floor, measured with the solve).
#[test]
fn rolling_disc_matches_newton_euler() {
    let metric = if 3 <= kane_sym::Inversion::AUTO_MAX_DOF { Metric::Componentwise } else { Metric::Normwise };
    compare_with_reference_by("rolling_disc", &disc_cases(100, &mut Rng(0xD15C)), "zoo_reference.py", 1e-12, metric);
}

/// The emitted LDL^T solve of `T = Q` (unconstrained chains) against a general partial-pivoting
/// LU of the same `T` and right-hand side (nalgebra), at random states. Both are backward
/// stable, so they agree to about cond(T) * eps relative, norm-wise; cond(T) of these chains
/// at random angles and masses in [0.5, 2] stays below ~1e4, hence 1e-11.
#[test]
fn ldlt_solve_matches_general_lu() {
    use kane_zoo::{pendulum_cart_3 as p3, pendulum_cart_10 as p10, pendulum_cart_20 as p20};
    let mut rng = Rng(0xc401_e5a7);
    macro_rules! check {
        ($m:ident) => {{
            let mut worst = 0.0f64;
            for _ in 0..50 {
                let q: [f64; $m::NQ] = std::array::from_fn(|_| rng.range(-3.0, 3.0));
                let u: [f64; $m::NU] = std::array::from_fn(|_| rng.range(-1.0, 1.0));
                let p: [f64; $m::NP] = std::array::from_fn(|_| rng.range(0.5, 2.0));
                let w: [f64; $m::NW] = std::array::from_fn(|_| rng.range(-1.0, 1.0));
                let mut ud = [0.0; $m::NU];
                $m::u_dot(0.0, &q, &u, &p, &w, &mut ud).unwrap();
                let (mut t, mut rhs) = ([[0.0; $m::NU]; $m::NU], [0.0; $m::NU]);
                $m::linear_system(0.0, &q, &u, &p, &w, &mut t, &mut rhs);
                let tm = nalgebra::DMatrix::from_fn($m::NU, $m::NU, |i, j| t[i][j]);
                let x = tm.lu().solve(&nalgebra::DVector::from_column_slice(&rhs)).unwrap();
                let diff = (0..$m::NU).map(|i| (ud[i] - x[i]).powi(2)).sum::<f64>().sqrt() / x.norm();
                worst = worst.max(diff);
            }
            println!("{}: LDL^T vs LU, worst norm-wise relative difference {worst:.1e}", $m::NAME);
            assert!(worst < 1e-11, "{}: {worst}", $m::NAME);
        }};
    }
    check!(p3);
    check!(p10);
    check!(p20);
}

/// The benchmark-only numeric variants of the constrained models solved in closed form by
/// default (generated like every model; see `xtask::bench_models`).
#[rustfmt::skip]
#[path = "../examples/benches/models/paper_ex1_numeric.rs"]
#[allow(dead_code)]
mod paper_ex1_numeric;
#[rustfmt::skip]
#[path = "../examples/benches/models/paper_ex2_numeric.rs"]
#[allow(dead_code)]
mod paper_ex2_numeric;
#[rustfmt::skip]
#[path = "../examples/benches/models/paper_ex3_numeric.rs"]
#[allow(dead_code)]
mod paper_ex3_numeric;
#[rustfmt::skip]
#[path = "../examples/benches/models/four_bar_numeric.rs"]
#[allow(dead_code)]
mod four_bar_numeric;
#[rustfmt::skip]
#[path = "../examples/benches/models/chaplygin_sleigh_numeric.rs"]
#[allow(dead_code)]
mod chaplygin_sleigh_numeric;
#[rustfmt::skip]
#[path = "../examples/benches/models/rolling_disc_numeric.rs"]
#[allow(dead_code)]
mod rolling_disc_numeric;
#[rustfmt::skip]
#[path = "../examples/benches/models/whipple_bicycle_numeric.rs"]
#[allow(dead_code)]
mod whipple_bicycle_numeric;

/// The emitted reduced solve of a constrained `T u' = rhs` (u_D' from the rows `A1 = [-A I]`,
/// u_I' from the p x p `A2 Q A2^T` by LDL^T) against a general partial-pivoting LU of the same
/// `T` and rhs (nalgebra), at random states (on or off the constraint manifold: the reduction
/// is exact algebra for any `T` of that structure). Both are backward stable in their
/// factorizations, so they agree to about cond(T) eps norm-wise; the bound 1e3 cond(T) eps
/// leaves room for the reduction's own products (a few hundred operations). States with
/// cond(T) > 1e8 (toggle positions) are skipped, and at least 40 of 50 must be checked.
#[test]
fn reduced_solve_matches_general_lu() {
    let mut rng = Rng(0x2ed0_c3d5);
    macro_rules! check {
        ($m:ident) => {{
            let (mut worst, mut checked) = (0.0f64, 0);
            for _ in 0..50 {
                let q: [f64; $m::NQ] = std::array::from_fn(|_| rng.range(-1.4, 1.4));
                let u: [f64; $m::NU] = std::array::from_fn(|_| rng.range(-1.0, 1.0));
                let p: [f64; $m::NP] = std::array::from_fn(|_| rng.range(0.5, 2.0));
                let w: [f64; $m::NW] = std::array::from_fn(|_| rng.range(-1.0, 1.0));
                let (mut t, mut rhs) = ([[0.0; $m::NU]; $m::NU], [0.0; $m::NU]);
                $m::linear_system(0.0, &q, &u, &p, &w, &mut t, &mut rhs);
                let tm = nalgebra::DMatrix::from_fn($m::NU, $m::NU, |i, j| t[i][j]);
                let sv = tm.clone().svd(false, false).singular_values;
                let cond = sv.max() / sv.min();
                if !(cond < 1e8) {
                    continue;
                }
                let mut ud = [0.0; $m::NU];
                $m::u_dot(0.0, &q, &u, &p, &w, &mut ud).unwrap();
                let x = tm.lu().solve(&nalgebra::DVector::from_column_slice(&rhs)).unwrap();
                let diff = (0..$m::NU).map(|i| (ud[i] - x[i]).powi(2)).sum::<f64>().sqrt() / x.norm();
                assert!(diff <= 1e3 * cond * f64::EPSILON, "{}: {diff:e} at cond(T) {cond:e}", $m::NAME);
                worst = worst.max(diff);
                checked += 1;
            }
            println!(
                "{}: reduced LDL^T vs LU, worst norm-wise relative difference {worst:.1e} over {checked} states",
                $m::NAME
            );
            assert!(checked >= 40, "{}: only {checked} regular states", $m::NAME);
        }};
    }
    check!(paper_ex1_numeric);
    check!(paper_ex2_numeric);
    check!(paper_ex3_numeric);
    check!(four_bar_numeric);
    check!(chaplygin_sleigh_numeric);
    check!(rolling_disc_numeric);
    check!(whipple_bicycle_numeric);
}
