//! The compiled generated code (what `kane-eval` runs) against an independent reference: the
//! paper's closed forms evaluated in 50-digit decimal arithmetic (`reference/paper_reference.py`,
//! Python standard library only).
//!
//! Tolerance: 1e-12 relative per output, the product's accuracy target. Each output is a few
//! dozen floating-point operations on O(1) inputs, so its rounding error is a few ulps
//! (~1e-15 relative); 1e-12 leaves three orders of margin for the condition number of the
//! formula at the sampled states. Components whose reference is tiny compared with the
//! terms that cancel into them are judged relative to the largest output of the same vector
//! (a cancellation to zero cannot have a small relative error in any evaluation).

use kane_tests::{Rng, compare_with_reference};
use serde_json::{Value, json};

fn cases(model: &str, n: usize, rng: &mut Rng) -> Value {
    let mut cs = Vec::new();
    for k in 0..n {
        let on_constraint = k % 2 == 0;
        let c = match model {
            "paper_ex1" => {
                let (r, phi, u1) = (rng.range(0.5, 3.0), rng.range(0.2, 1.4), rng.range(-2.0, 2.0));
                let u3 = if on_constraint { phi * u1 } else { rng.range(-2.0, 2.0) };
                json!({"t": 0.0, "q": {"r": r, "theta": rng.range(-3.0, 3.0), "phi": phi},
                       "u": {"u1": u1, "u2": rng.range(-2.0, 2.0), "u3": u3},
                       "params": {"m": rng.range(0.5, 5.0), "c": r * phi},
                       "inputs": {"F_r": rng.range(-3.0, 3.0), "F_theta": rng.range(-3.0, 3.0), "F_phi": rng.range(-3.0, 3.0)}})
            }
            "paper_ex2" => {
                let (z, u1, alpha) = (rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), rng.range(-1.0, 1.0));
                let u3 = if on_constraint { z * u1 + alpha } else { rng.range(-2.0, 2.0) };
                json!({"t": rng.range(0.0, 5.0), "q": {"x": rng.range(-2.0, 2.0), "y": rng.range(-2.0, 2.0), "z": z},
                       "u": {"u1": u1, "u2": rng.range(-2.0, 2.0), "u3": u3},
                       "params": {"m": rng.range(0.5, 5.0)},
                       "inputs": {"F_x": rng.range(-3.0, 3.0), "F_y": rng.range(-3.0, 3.0), "F_z": rng.range(-3.0, 3.0),
                                  "alpha": alpha, "alpha_dot": rng.range(-1.0, 1.0)}})
            }
            _ => {
                let (a, b, c, x0) =
                    (rng.range(0.5, 2.0), rng.range(0.5, 2.0), rng.range(0.5, 2.0), rng.range(-1.0, 1.0));
                let th = rng.range(0.2, 2.9) * if rng.unit() < 0.5 { 1.0 } else { -1.0 };
                let (x, y) = (x0 + (c / a).sqrt() * th.cos(), (c / b).sqrt() * th.sin());
                let u1 = rng.range(-2.0, 2.0);
                let u2 = if on_constraint { -a * (x - x0) / (b * y) * u1 } else { rng.range(-2.0, 2.0) };
                json!({"t": 0.0, "q": {"x": x, "y": y}, "u": {"u1": u1, "u2": u2},
                       "params": {"m": rng.range(0.5, 5.0), "K": rng.range(0.5, 5.0), "a": a, "b": b, "c": c, "x0": x0}})
            }
        };
        cs.push(c);
    }
    json!({ "model": model, "cases": cs })
}

fn check(model_name: &str, seed: u64) -> f64 {
    let doc = cases(model_name, 200, &mut Rng(seed));
    compare_with_reference(model_name, &doc, "paper_reference.py", 1e-12)
}

#[test]
fn example_1_matches_the_reference() {
    check("paper_ex1", 0x9E3779B97F4A7C15);
}

#[test]
fn example_2_matches_the_reference() {
    check("paper_ex2", 0xD1B54A32D192ED03);
}

#[test]
fn example_3_matches_the_reference() {
    check("paper_ex3", 0x8CB92BA72F3D8DD7);
}

/// Example 1 near the singular angles of its expressions (`tan(phi)` and `1 / phi` enter through
/// `r phi = c`): measured against the 50-digit reference, the generated code keeps the product's
/// 1e-12 there too (worst ~170 ulps per component, ~12 ulps norm-wise; table in BENCHMARKS.md),
/// so each band asserts that same tolerance and a rewrite that cancels worse fails.
#[test]
fn example_1_near_its_singular_angles() {
    let half_pi = std::f64::consts::FRAC_PI_2;
    let mut rng = Rng(0x51_6E_A1);
    for (label, lo, hi) in [
        ("phi in [1e-6, 1e-5]", 1e-6, 1e-5),
        ("phi in [1e-3, 1e-2]", 1e-3, 1e-2),
        ("phi in pi/2 - [1e-3, 1e-2]", half_pi - 1e-2, half_pi - 1e-3),
        ("phi in pi/2 - [1e-7, 1e-6]", half_pi - 1e-6, half_pi - 1e-7),
    ] {
        let mut doc = cases("paper_ex1", 40, &mut rng);
        for c in doc["cases"].as_array_mut().unwrap() {
            let phi = rng.range(lo, hi);
            let r = c["q"]["r"].as_f64().unwrap();
            c["q"]["phi"] = json!(phi);
            c["params"]["c"] = json!(r * phi);
            let u1 = c["u"]["u1"].as_f64().unwrap();
            c["u"]["u3"] = json!(phi * u1);
        }
        eprint!("{label}: ");
        compare_with_reference("paper_ex1", &doc, "paper_reference.py", 1e-12);
    }
}
