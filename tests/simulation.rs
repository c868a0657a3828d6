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

