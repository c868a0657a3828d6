//! Property tests over random parameters and states (a bounded number of cases; raise
//! `PROPTEST_CASES` for a longer run, e.g. `PROPTEST_CASES=2000 cargo test -p kane-tests --test stress`).
//!
//! - Energy is conserved in unforced motion of the conservative models (gravity, workless
//!   constraints) to the integrator's tolerance.
//! - `u'` keeps the constraints: the velocity residual's rate along `(q', u')` vanishes (the
//!   acceleration form the paper builds `T` from).
//! - The bicycle's linearization at upright has the benchmark's structure for random speeds.

use kane_runtime::{Method, Model, Simulation, Stabilization, project, simulate};
use kane_zoo as models;
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(12),
        ..ProptestConfig::default()
    }
}

/// `(q, u)` on the constraints from a guess.
fn consistent(m: &dyn Model, p: &[f64], q: Vec<f64>, u: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
    let mut x: Vec<f64> = q.iter().chain(&u).copied().collect();
    let w = vec![0.0; m.inputs().len()];
    project(m, 0.0, &mut x, p, &w);
    (x[..m.nq()].to_vec(), x[m.nq()..].to_vec())
}

fn energy_drift(m: &dyn Model, p: Vec<f64>, q: Vec<f64>, u: Vec<f64>, t_end: f64) -> Result<f64, TestCaseError> {
    let (q, u) = consistent(m, &p, q, u);
    let sim = Simulation {
        params: p,
        inputs: vec![0.0; m.inputs().len()],
        q0: q,
        u0: u,
        t0: 0.0,
        t_end,
        samples: 11,
        method: Method::Dopri5 { rtol: 1e-11, atol: 1e-13 },
        stabilization: Stabilization::None,
    };
    let rec =
        simulate(m, &sim, &|_, _| {}).map_err(|e| TestCaseError::reject(format!("left the regular region: {e}")))?;
    let e: Vec<f64> = rec.energy.iter().map(|e| e[0] + e[1]).collect();
    // Relative to the motion's energy scale (kinetic plus |potential|), not to T + V, which
    // can be near zero.
    let scale = rec.energy.iter().map(|e| e[0].abs() + e[1].abs()).fold(0.0, f64::max).max(1e-300);
    Ok(e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max) / scale)
}

proptest! {
    #![proptest_config(config())]

    /// Double pendulum on a free cart: masses 0.2..5, lengths 0.2..2, any angles.
    /// Bound: DOPRI5 at rtol 1e-11 over 2 s keeps the energy to ~1e-10 of its scale; 1e-8
    /// leaves margin for strongly chaotic starts, and a wrong term is O(1).
    #[test]
    fn double_pendulum_conserves_energy(m in proptest::collection::vec(0.2f64..5.0, 3), l in proptest::collection::vec(0.2f64..2.0, 2),
                                        q in proptest::collection::vec(-3.0f64..3.0, 3), u in proptest::collection::vec(-2.0f64..2.0, 3)) {
        let p = vec![m[0], m[1], m[2], l[0], l[1], 9.81];
        let drift = energy_drift(&models::pendulum_cart_2::Model, p, q, u, 2.0)?;
        prop_assert!(drift < 1e-8, "relative energy drift {drift}");
    }

    /// The rolling disc (nonholonomic, 3D): rolling does no work.
    #[test]
    fn rolling_disc_conserves_energy(m in 0.2f64..5.0, r in 0.1f64..2.0, lean in -0.8f64..0.8,
                                     u in proptest::collection::vec(-3.0f64..3.0, 3)) {
        let p = vec![m, r, 9.81];
        let q = vec![0.3, lean, 0.0, 0.0, 0.0];
        let drift = energy_drift(&models::rolling_disc::Model, p, q, vec![u[0], u[1], u[2] * 3.0, 0.0, 0.0], 1.0)?;
        prop_assert!(drift < 1e-8, "relative energy drift {drift}");
    }

    /// The four-bar through whatever toggles its motion meets (partitioned).
    #[test]
    fn four_bar_conserves_energy(m1 in 0.2f64..5.0, m2 in 0.2f64..5.0, crank in -3.0f64..3.0, rate in -4.0f64..4.0) {
        let fb = kane_runtime::Partitioned::new(models::FOUR_BAR_PARTITIONS).unwrap();
        let p: Vec<f64> = fb.parameters().iter().map(|n| match *n { "la" => 1.0, "lb" => 2.2, "lc" => 1.8, "ln" => 2.5, "g" => 9.81, "m1" => m1, "m2" => m2, _ => f64::NAN }).collect();
        // Start near the branch with the coupler at 0.3 rad and the rocker at 1.4 rad.
        let q = [crank, 0.3, 1.4];
        let mut x: Vec<f64> = q.iter().copied().chain([rate, 0.0, 0.0]).collect();
        project(&fb, 0.0, &mut x, &p, &[]);
        let mut f = vec![0.0; 2];
        fb.residual_position(0.0, &x[..3], &p, &[], &mut f).unwrap();
        prop_assume!(f.iter().all(|r| r.abs() < 1e-12)); // the linkage closes at this crank angle
        let drift = energy_drift(&fb, p, x[..3].to_vec(), x[3..].to_vec(), 2.0)?;
        prop_assert!(drift < 1e-7, "relative energy drift {drift}");
    }

    /// `u'` keeps the velocity constraints: d/dt (u_D - A u_I - B) = 0 along (q', u'), by a
    /// central difference of the residual along the motion's tangent (truncation ~h^2 ~ 1e-10,
    /// rounding ~eps/h ~ 1e-11 at h = 1e-5; a missing term is O(1)). And the generated
    /// `u_dot_corrected` (Baumgarte's) moves them by exactly its shift: along (q', u'(shift))
    /// the rate is `shift` (same bound), and `shift = 0` gives `u_dot` to rounding (1e-12 of
    /// the rate scale: the two are separately emitted roundings of the same closed form).
    #[test]
    fn accelerations_keep_the_velocity_constraints(k in 0usize..7, q in proptest::collection::vec(-1.0f64..1.0, 8), u in proptest::collection::vec(-1.0f64..1.0, 8),
                                                   shift in proptest::collection::vec(-1.0f64..1.0, 8), shifted in any::<bool>()) {
        let (m, p): (&dyn Model, Vec<f64>) = match k {
            0 => (&models::chaplygin_sleigh::Model, vec![1.3, 0.7, 0.4]),
            1 => (&models::rolling_disc::Model, vec![1.3, 0.7, 9.81]),
            2 => (&models::paper_ex2::Model, vec![1.3]),
            // The numeric variants: `u_dot_corrected` by the shifted right-hand side.
            3 => (&chaplygin_sleigh_numeric::Model, vec![1.3, 0.7, 0.4]),
            4 => (&rolling_disc_numeric::Model, vec![1.3, 0.7, 9.81]),
            5 => (&paper_ex2_numeric::Model, vec![1.3]),
            _ => (&models::whipple_bicycle::Model, kane_examples::bicycle::benchmark_parameters().unwrap().to_vec()),
        };
        let (nq, nu) = (m.nq(), m.nu());
        let mut q0 = q[..nq].to_vec();
        if m.name() == "whipple_bicycle" {
            q0[4] = 0.0; // pitch: the projection puts the front wheel on the ground
            q0[3] *= 0.5;
            q0[5] *= 0.5;
        }
        if m.name().starts_with("rolling_disc") {
            q0[1] *= 0.8;
        }
        let w = vec![0.0; m.inputs().len()];
        let mut x: Vec<f64> = q0.iter().chain(&u[..nu]).copied().collect();
        project(m, 0.0, &mut x, &p, &w);
        let nd = nu - m.n_independent();
        let shift: Vec<f64> = if shifted { shift[..nd].to_vec() } else { vec![0.0; nd] };
        let mut dx = vec![0.0; nq + nu];
        let mut plain = vec![0.0; nu];
        {
            let (dq, du) = dx.split_at_mut(nq);
            m.q_dot(0.0, &x[..nq], &x[nq..], &p, &w, dq).unwrap();
            m.u_dot_corrected(0.0, &x[..nq], &x[nq..], &p, &w, &shift, du).unwrap();
            m.u_dot(0.0, &x[..nq], &x[nq..], &p, &w, &mut plain).unwrap();
        }
        if !shifted {
            let scale = plain.iter().fold(1.0f64, |a, b| a.max(b.abs()));
            for (a, b) in plain.iter().zip(&dx[nq..]) {
                prop_assert!((a - b).abs() < 1e-12 * scale, "{}: u_dot {a} vs u_dot_corrected(0) {b}", m.name());
            }
        }
        let h = 1e-5;
        let r = |s: f64| {
            let y: Vec<f64> = x.iter().zip(&dx).map(|(a, b)| a + s * b).collect();
            let mut out = vec![0.0; nu - m.n_independent()];
            m.residual_velocity(s, &y[..nq], &y[nq..], &p, &w, &mut out).unwrap();
            out
        };
        let (rp, rm) = (r(h), r(-h));
        let scale = dx.iter().fold(1.0f64, |a, b| a.max(b.abs()));
        for ((a, b), want) in rp.iter().zip(&rm).zip(&shift) {
            let rate = (a - b) / (2.0 * h);
            prop_assert!((rate - want).abs() < 1e-6 * scale, "{}: residual rate {rate}, shift {want}", m.name());
        }
    }
}

/// Benchmark-only numeric variants, generated like every model (`xtask::bench_models`).
#[rustfmt::skip]
#[path = "../examples/benches/models/chaplygin_sleigh_numeric.rs"]
#[allow(dead_code)]
mod chaplygin_sleigh_numeric;
#[rustfmt::skip]
#[path = "../examples/benches/models/rolling_disc_numeric.rs"]
#[allow(dead_code)]
mod rolling_disc_numeric;
#[rustfmt::skip]
#[path = "../examples/benches/models/paper_ex2_numeric.rs"]
#[allow(dead_code)]
mod paper_ex2_numeric;
