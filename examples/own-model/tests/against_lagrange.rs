//! The crane's `u'` from kane against a second formulation written by hand: Lagrange's
//! equations with multipliers on the Cartesian coordinates (`tests/reference/own_model.py`,
//! 50-digit decimal arithmetic), at random consistent states.

use kane_example_own_model::{PARAMETERS, consistent_state, crane};
use std::io::Write;
use std::process::{Command, Stdio};

#[test]
fn u_dot_matches_lagrange_multipliers() {
    assert_eq!(crane::SPEEDS, ["v", "vx", "vy", "vz", "omega"], "u = [u_I; u_D] in the reference's order");
    let mut cases = Vec::new();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..50 {
        let p: [f64; crane::NP] = std::array::from_fn(|i| PARAMETERS[i] * (1.0 + 0.5 * next()));
        let (q, u) =
            consistent_state(&p, next(), 0.6 * p[5] * next(), 0.6 * p[5] * next(), 2.0 * next(), next(), next());
        cases.push((q, u, p, 100.0 * next()));
    }
    let text: String = cases
        .iter()
        .map(|(q, u, p, f)| format!("{:?} {:?} {:?} {f:?}\n", q, u, p))
        .collect::<String>()
        .replace(['[', ']', ','], " ");
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/reference/own_model.py");
    let mut child = Command::new("python3")
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("python3 runs the reference");
    child.stdin.take().unwrap().write_all(text.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let reference: Vec<Vec<f64>> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    let mut worst: f64 = 0.0;
    for ((q, u, p, f), want) in cases.iter().zip(&reference) {
        let mut got = [0.0; crane::NU];
        crane::u_dot(0.0, q, u, p, &[*f], &mut got).unwrap();
        let norm = want.iter().map(|v| v * v).sum::<f64>().sqrt();
        let err = got.iter().zip(want).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt() / norm;
        worst = worst.max(err);
        // The reference is exact to 50 digits, so this is kane's rounding alone: a few hundred
        // operations at eps = 1.1e-16 on a well-conditioned 5 x 5 system bound it near 1e-13
        // (measured worst: 1.3e-15 over these 50 states). A formulation error would be O(1).
        assert!(err < 1e-13, "u' = {got:?} by kane, {want:?} by Lagrange multipliers (relative error {err:.1e})");
    }
    println!("worst norm-wise relative error over {} states: {worst:.1e}", cases.len());
}
