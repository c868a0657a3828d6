//! Simulating the compiled paper models: constraint drift stays small, bad inputs are named.

use kane_runtime::{Method, SimError, Simulation, models, simulate};

/// Example 3 from a consistent state: the ellipse a (x-x0)^2 + b y^2 = c with u2 = -eps u1.
fn ex3_run(method: Method, t_end: f64) -> kane_runtime::Record {
    let (a, b, c, x0) = (1.0, 2.0, 1.0, 0.5);
    let th: f64 = 0.7;
    let (x, y) = (x0 + (c / a as f64).sqrt() * th.cos(), (c / b as f64).sqrt() * th.sin());
    let u1 = 0.3;
    let u2 = -a * (x - x0) / (b * y) * u1;
    let sim = Simulation {
        params: vec![1.0, 2.0, a, b, c, x0],
        inputs: vec![],
        q0: vec![x, y],
        u0: vec![u1, u2],
        t0: 0.0,
        t_end,
        samples: 101,
        method,
    };
    simulate(models::by_name("paper_ex3").unwrap(), &sim, &|_, _| {}).unwrap()
}

/// The acceleration-level form drifts off the constraint (the paper's closing remark); the
/// drift must shrink as the integration error does. This motion passes |y| ~ 0.03 from the
/// toggle position y = 0 of these speeds, where the drift is made; measured: 7.5e-5, 2.5e-6,
/// 7.5e-8 at rtol 1e-8, 1e-10, 1e-12. A wrong model (or wrong A', B') drifts O(1) and does not
/// converge.
#[test]
fn example_3_drift_converges_with_tolerance() {
    let drift = |tol: f64| {
        let rec = ex3_run(Method::Dopri5 { rtol: tol, atol: tol * 1e-2 }, 10.0);
        let p = rec.residual_position.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        let v = rec.residual_velocity.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        (p, v)
    };
    let (coarse, fine) = (drift(1e-8), drift(1e-12));
    // Four orders of tolerance buy at least two orders of drift (measured: three).
    assert!(fine.0 < coarse.0 / 100.0, "position drift {coarse:?} -> {fine:?} does not converge");
    assert!(fine.1 < coarse.1 / 100.0, "velocity drift {coarse:?} -> {fine:?} does not converge");
    // At 1e-12 the ellipse (semi-axes ~0.7-1) is held to better than 1e-6.
    assert!(fine.0 < 1e-6 && fine.1 < 1e-6, "drift at 1e-12: {fine:?}");
}

#[test]
fn rk4_and_dopri5_agree() {
    let a = ex3_run(Method::Rk4 { dt: 1e-3 }, 2.0);
    let b = ex3_run(Method::Dopri5 { rtol: 1e-12, atol: 1e-14 }, 2.0);
    let (qa, qb) = (a.q.last().unwrap(), b.q.last().unwrap());
    // RK4 global error at h = 1e-3 is ~h^4 * O(1) = 1e-12 here; allow 1e-8.
    for i in 0..2 {
        assert!((qa[i] - qb[i]).abs() < 1e-8, "q[{i}]: {} vs {}", qa[i], qb[i]);
    }
}

#[test]
fn nan_state_is_named() {
    let sim = Simulation {
        params: vec![1.0, 2.0, 1.0, 2.0, 1.0, 0.5],
        inputs: vec![],
        q0: vec![1.0, f64::NAN],
        u0: vec![0.0, 0.0],
        t0: 0.0,
        t_end: 1.0,
        samples: 2,
        method: Method::Rk4 { dt: 0.01 },
    };
    let err = simulate(models::by_name("paper_ex3").unwrap(), &sim, &|_, _| {}).unwrap_err();
    assert_eq!(err, SimError::Invalid("coordinate `y` is NaN, not a finite number".into()));
}

#[test]
fn singular_configuration_is_an_error_not_garbage() {
    // y = 0 makes eps = a (x - x0) / (b y) infinite: the toggle position of Example 3's speeds.
    let sim = Simulation {
        params: vec![1.0, 2.0, 1.0, 2.0, 1.0, 0.5],
        inputs: vec![],
        q0: vec![1.5, 0.0],
        u0: vec![0.0, 0.3],
        t0: 0.0,
        t_end: 1.0,
        samples: 2,
        method: Method::Rk4 { dt: 0.01 },
    };
    let err = simulate(models::by_name("paper_ex3").unwrap(), &sim, &|_, _| {}).unwrap_err();
    assert!(matches!(err, SimError::Eval { error: kane_runtime::EvalError::NonFinite { .. }, .. }), "{err:?}");
}


/// The Chaplygin sleigh passes theta = 90°, where its default partition (u2 = tan(theta) u1)
/// is singular, by switching to u1 dependent. Its forward speed v (velocity of the knife edge
/// along the body axis) has the closed form v(t) = V tanh(kappa t + atanh(v0 / V)), with
/// V = sqrt(2E/m) and kappa = a m V / (I + m a^2), from m v' = m a w^2 and energy conservation.
#[test]
fn chaplygin_sleigh_passes_ninety_degrees_and_follows_its_closed_form() {
    let partitioned = kane_runtime::Partitioned::new(models::CHAPLYGIN_SLEIGH_PARTITIONS).unwrap();
    let (m, inertia, a) = (1.5, 0.4, 0.3);
    let (th0, w0, v0): (f64, f64, f64) = (1.2, 2.0, 0.2);
    let (u1, u2) = (v0 * th0.cos(), v0 * th0.sin());
    let sim = Simulation {
        params: vec![m, inertia, a],
        inputs: vec![],
        q0: vec![0.0, 0.0, th0],
        u0: vec![u1, w0, u2], // u order of the default partition: u1, u3, u2
        t0: 0.0,
        t_end: 3.0,
        samples: 61,
        method: Method::Dopri5 { rtol: 1e-11, atol: 1e-13 },
    };
    let rec = simulate(&partitioned, &sim, &|_, _| {}).unwrap();
    let j = inertia + m * a * a;
    let energy = 0.5 * m * v0 * v0 + 0.5 * j * w0 * w0;
    let vmax = (2.0 * energy / m).sqrt();
    let kappa = a * m * vmax / j;
    let mut worst = 0.0f64;
    for (t, (q, u)) in rec.t.iter().zip(rec.q.iter().zip(&rec.u)) {
        let th = q[2];
        let v = u[0] * th.cos() + u[2] * th.sin();
        let exact = vmax * (kappa * t + (v0 / vmax).atanh()).tanh();
        worst = worst.max((v - exact).abs());
    }
    let theta_end = rec.q.last().unwrap()[2];
    eprintln!("sleigh: theta {th0} -> {theta_end:.4} rad, worst |v - v_exact| = {worst:e}, {} rhs calls", rec.rhs_calls);
    assert!(theta_end > std::f64::consts::FRAC_PI_2 + 0.3, "the run must pass 90 degrees (ended at {theta_end})");
    // Local tolerance 1e-11 over ~500 steps: the global error stays within 1e-8 of V ~ 1.
    assert!(worst < 1e-8, "forward speed error {worst:e}");
    // Without switching, the default partition cannot pass: its A = tan(theta) blows up.
    let single = simulate(models::by_name("chaplygin_sleigh").unwrap(), &sim, &|_, _| {});
    eprintln!("sleigh, single partition: {:?}", single.as_ref().map(|r| r.q.last().unwrap()[2]));
    assert!(matches!(single, Err(SimError::Eval { .. } | SimError::StepTooSmall { .. })), "the single partition should fail at 90 degrees");
}
