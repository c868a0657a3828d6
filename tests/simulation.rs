//! Simulating the compiled paper models: constraint drift stays small, bad inputs are named.

use kane_runtime::{Method, SimError, Simulation, simulate};
use kane_zoo as models;

/// Example 3 from a consistent state: the ellipse a (x-x0)^2 + b y^2 = c with u2 = -eps u1.
fn ex3_run(method: Method, t_end: f64) -> kane_runtime::Record {
    ex3_run_with(method, t_end, kane_runtime::Stabilization::None)
}

fn ex3_run_with(method: Method, t_end: f64, stabilization: kane_runtime::Stabilization) -> kane_runtime::Record {
    let (a, b, c, x0): (f64, f64, f64, f64) = (1.0, 2.0, 1.0, 0.5);
    let th: f64 = 0.7;
    let (x, y) = (x0 + (c / a).sqrt() * th.cos(), (c / b).sqrt() * th.sin());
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
        stabilization,
    };
    simulate(models::by_name("paper_ex3").unwrap(), &sim, &|_, _| {}).unwrap()
}

/// Projection after every step holds Example 3 on its ellipse to rounding over 100 s, where
/// the plain acceleration form at the same tolerance drifts by orders of magnitude more.
/// Bounds: the Gauss–Newton stop is 4 eps of the coordinates' scale (~1e-15); the velocity
/// residual is set exactly, then one step of integration error accrues before the sample
/// (rtol 1e-8), hence the looser velocity bound.
#[test]
fn projection_removes_example_3_drift() {
    let m = Method::Dopri5 { rtol: 1e-8, atol: 1e-10 };
    let worst = |rec: &kane_runtime::Record| {
        let p = rec.residual_position.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        let v = rec.residual_velocity.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        (p, v)
    };
    let plain = worst(&ex3_run_with(m.clone(), 100.0, kane_runtime::Stabilization::None));
    let projected_rec = ex3_run_with(m, 100.0, kane_runtime::Stabilization::Projection);
    let projected = worst(&projected_rec);
    println!(
        "Example 3, 100 s, rtol 1e-8: plain drift {plain:?}, projected {projected:?}, {} projections",
        projected_rec.projections
    );
    assert!(projected_rec.projections > 0);
    assert!(projected.0 < 1e-6 && projected.0 < plain.0 / 100.0, "position drift {plain:?} -> {projected:?}");
    assert!(projected.1 < plain.1, "velocity drift {plain:?} -> {projected:?}");
}

/// With projection every recorded sample lies on the constraints to round-off, not only the
/// states the steps start from: Example 3 over 200 s (Dopri5, rtol 1e-8, atol 1e-10) and the
/// four-bar through its toggle positions. Bound: 1e-12 relative to the coordinates' scale (the
/// issue's figure; the projection's own stop is 4 ε of it, ~1e-15) in position, and the
/// velocity residual `u_D - A u_I - B`, set exactly, to 1e-12 of the speeds' scale.
#[test]
fn projection_holds_every_recorded_sample_on_the_constraints() {
    let check = |label: &str, rec: &kane_runtime::Record| {
        let mut worst = (0.0f64, 0.0f64);
        for k in 0..rec.t.len() {
            let q = rec.q[k].iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let u = rec.u[k].iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let p = rec.residual_position[k].iter().fold(0.0f64, |m, x| m.max(x.abs())) / q;
            let v = rec.residual_velocity[k].iter().fold(0.0f64, |m, x| m.max(x.abs())) / u;
            worst = (worst.0.max(p), worst.1.max(v));
        }
        eprintln!("{label}: worst recorded residuals, relative: position {:.1e}, velocity {:.1e}", worst.0, worst.1);
        assert!(worst.0 <= 1e-12 && worst.1 <= 1e-12, "{label}: {worst:?}");
    };
    let m = Method::Dopri5 { rtol: 1e-8, atol: 1e-10 };
    check("Example 3, 200 s", &ex3_run_with(m, 200.0, kane_runtime::Stabilization::Projection));
    let (la, lb, lc, ln) = (1.0f64, 1.2, 1.5, 2.0);
    let (q2, q3) = four_bar_closure(la, lb, lc, ln, 1.4);
    let sim = Simulation {
        params: vec![la, lb, lc, ln, 1.0, 0.7, 9.81],
        inputs: vec![],
        q0: vec![1.4, q2, q3],
        u0: vec![0.0, 0.0, 0.0],
        t0: 0.0,
        t_end: 6.0,
        samples: 601,
        method: Method::Dopri5 { rtol: 1e-8, atol: 1e-10 },
        stabilization: kane_runtime::Stabilization::Projection,
    };
    let partitioned = kane_runtime::Partitioned::new(models::FOUR_BAR_PARTITIONS).unwrap();
    check("four-bar, 6 s", &simulate(&partitioned, &sim, &|_, _| {}).unwrap());
}

/// Baumgarte stabilization (gains 20/s, critically damped) holds Example 3 near its ellipse
/// over 100 s where the plain acceleration form drifts: the residuals obey
/// `e' = -2 alpha e + (local error rate)` instead of accumulating, so what is left is the local
/// error of about one 1/(2 alpha) window (rtol 1e-8; measured 2.9e-8 in position, 2.5e-7 in
/// velocity at the passes near the toggle position y = 0, where `A ~ 1/y` magnifies it): bound
/// 1e-6, and at least 100x (position) and 10x (velocity) below the plain drift.
#[test]
fn baumgarte_holds_example_3_on_its_constraints() {
    let m = Method::Dopri5 { rtol: 1e-8, atol: 1e-10 };
    let worst = |rec: &kane_runtime::Record| {
        let p = rec.residual_position.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        let v = rec.residual_velocity.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        (p, v)
    };
    let plain = worst(&ex3_run_with(m.clone(), 100.0, kane_runtime::Stabilization::None));
    let rec = ex3_run_with(m, 100.0, kane_runtime::Stabilization::Baumgarte { alpha: 20.0, beta: 20.0 });
    let stabilized = worst(&rec);
    println!(
        "Example 3, 100 s, rtol 1e-8: plain drift {plain:?}, Baumgarte {stabilized:?}, {} rhs calls",
        rec.rhs_calls
    );
    assert!(stabilized.0 < 1e-6 && stabilized.0 < plain.0 / 100.0, "position drift {plain:?} -> {stabilized:?}");
    assert!(stabilized.1 < 1e-6 && stabilized.1 < plain.1 / 10.0, "velocity drift {plain:?} -> {stabilized:?}");
}

/// Baumgarte gains are checked (a negative gain is named), and a model generated without
/// `u_dot_corrected` is refused with a message that says so.
#[test]
fn baumgarte_inputs_are_checked() {
    let (a, b) = (1.0, 2.0);
    let mut sim = Simulation {
        params: vec![1.0, 2.0, a, b, 1.0, 0.5],
        inputs: vec![],
        q0: vec![1.2, 0.4],
        u0: vec![0.3, 0.0],
        t0: 0.0,
        t_end: 1.0,
        samples: 2,
        method: Method::Rk4 { dt: 0.01 },
        stabilization: kane_runtime::Stabilization::Baumgarte { alpha: -1.0, beta: 5.0 },
    };
    let ex3 = models::by_name("paper_ex3").unwrap();
    let err = simulate(ex3, &sim, &|_, _| {}).unwrap_err().to_string();
    assert!(err.contains("non-negative") && err.contains("alpha -1"), "{err}");
    sim.stabilization = kane_runtime::Stabilization::Baumgarte { alpha: 5.0, beta: 5.0 };
    assert!(simulate(ex3, &sim, &|_, _| {}).is_ok());
    let err = simulate(&WithoutCorrection(ex3), &sim, &|_, _| {}).unwrap_err().to_string();
    assert!(err.contains("without `u_dot_corrected`") && err.contains("paper_ex3"), "{err}");
}

/// A model as generated without `Options::stabilization`: everything but `u_dot_corrected`.
struct WithoutCorrection(&'static dyn kane_runtime::Model);

#[rustfmt::skip]
impl kane_runtime::Model for WithoutCorrection {
    fn name(&self) -> &'static str { self.0.name() }
    fn coordinates(&self) -> &'static [&'static str] { self.0.coordinates() }
    fn speeds(&self) -> &'static [&'static str] { self.0.speeds() }
    fn n_independent(&self) -> usize { self.0.n_independent() }
    fn parameters(&self) -> &'static [&'static str] { self.0.parameters() }
    fn inputs(&self) -> &'static [&'static str] { self.0.inputs() }
    fn n_position_constraints(&self) -> usize { self.0.n_position_constraints() }
    fn has_constraint_forces(&self) -> bool { self.0.has_constraint_forces() }
    fn uses(&self, o: kane_runtime::Output) -> kane_runtime::Uses { self.0.uses(o) }
    fn q_dot(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), kane_runtime::EvalError> { self.0.q_dot(t, q, u, p, w, out) }
    fn u_dot(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), kane_runtime::EvalError> { self.0.u_dot(t, q, u, p, w, out) }
    fn constraint_forces(&self, t: f64, q: &[f64], u: &[f64], ud: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), kane_runtime::EvalError> { self.0.constraint_forces(t, q, u, ud, p, w, out) }
    fn constraint_matrix(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), kane_runtime::EvalError> { self.0.constraint_matrix(t, q, p, w, out) }
    fn residual_position(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), kane_runtime::EvalError> { self.0.residual_position(t, q, p, w, out) }
    fn residual_velocity(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), kane_runtime::EvalError> { self.0.residual_velocity(t, q, u, p, w, out) }
    fn position_jacobian(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), kane_runtime::EvalError> { self.0.position_jacobian(t, q, p, w, out) }
}

/// The benchmark bicycle at 5 m/s (between the weave and capsize speeds, so self-stable by the
/// linear theory) recovers from a lean-rate kick on the nonlinear model, and conserves energy
/// (rolling without slip and gravity do no net work): an independent physical check of the
/// nonlinear equations away from the upright state the benchmark matrices test.
#[test]
fn bicycle_is_self_stable_at_5_m_per_s_and_conserves_energy() {
    let m = models::by_name("whipple_bicycle").unwrap();
    let p = kane_examples::bicycle::benchmark_parameters().unwrap().to_vec();
    let (v, r_r) = (5.0, 0.3);
    let mut u = vec![0.0; m.nu()];
    u[0] = 0.5; // lean rate, rad/s
    u[2] = -v / r_r;
    let q = vec![0.0; m.nq()];
    // Dependent speeds from the constraints.
    let mut x: Vec<f64> = q.iter().chain(&u).copied().collect();
    kane_runtime::project(m, 0.0, &mut x, &p, &[0.0; 3]);
    let sim = Simulation {
        params: p,
        inputs: vec![0.0; 3],
        q0: x[..m.nq()].to_vec(),
        u0: x[m.nq()..].to_vec(),
        t0: 0.0,
        t_end: 10.0,
        samples: 201,
        method: Method::Dopri5 { rtol: 1e-10, atol: 1e-12 },
        stabilization: kane_runtime::Stabilization::None,
    };
    let rec = simulate(m, &sim, &|_, _| {}).unwrap();
    let lean = |k: usize| rec.q[k][3];
    let peak = (0..rec.t.len()).map(|k| lean(k).abs()).fold(0.0, f64::max);
    let last = (rec.t.len() - 20..rec.t.len()).map(|k| lean(k).abs()).fold(0.0, f64::max);
    let e: Vec<f64> = rec.energy.iter().map(|e| e[0] + e[1]).collect();
    let drift = e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max) / e[0].abs();
    let contact = rec.residual_position.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
    println!(
        "bicycle at 5 m/s: peak lean {peak:.3e}, lean over the last second {last:.3e}, relative energy drift {drift:.1e}, contact residual {contact:.1e}"
    );
    // The slowest mode at 5 m/s decays at ~0.8/s (weave) or ~0.3/s (the barely stable
    // capsize mode): over 10 s the lean falls well below a tenth of its peak.
    assert!(last < peak / 10.0, "lean {peak} -> {last}: not self-stable");
    // Energy: integration error at rtol 1e-10 over 10 s, relative to E ~ 1e3 J.
    assert!(drift < 1e-8, "relative energy drift {drift}");
    assert!(contact < 1e-8, "front contact left the ground by {contact}");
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
        stabilization: kane_runtime::Stabilization::None,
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
        stabilization: kane_runtime::Stabilization::None,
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
        stabilization: kane_runtime::Stabilization::None,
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
    eprintln!(
        "sleigh: theta {th0} -> {theta_end:.4} rad, worst |v - v_exact| = {worst:e}, {} rhs calls",
        rec.rhs_calls
    );
    assert!(theta_end > std::f64::consts::FRAC_PI_2 + 0.3, "the run must pass 90 degrees (ended at {theta_end})");
    // Local tolerance 1e-11 over ~500 steps: the global error stays within 1e-8 of V ~ 1.
    assert!(worst < 1e-8, "forward speed error {worst:e}");
    // Without switching, the default partition cannot pass: its A = tan(theta) blows up.
    let single = simulate(models::by_name("chaplygin_sleigh").unwrap(), &sim, &|_, _| {});
    eprintln!("sleigh, single partition: {:?}", single.as_ref().map(|r| r.q.last().unwrap()[2]));
    assert!(
        matches!(single, Err(SimError::Eval { .. } | SimError::StepTooSmall { .. })),
        "the single partition should fail at 90 degrees"
    );
}

/// A non-Grashof four-bar (la + ln > lb + lc): no link turns fully, and the crank reverses at
/// the configurations where coupler and rocker are collinear (sin(q2 - q3) = 0), exactly where
/// the crank-independent partition is singular. The partitioned model passes them, and the
/// energy (a conservative system: gravity only) is kept to the integrator's accuracy.
#[test]
fn four_bar_passes_its_toggle_positions_conserving_energy() {
    let (la, lb, lc, ln, m1, m2, g) = (1.0f64, 1.2, 1.5, 2.0, 1.0, 0.7, 9.81);
    let q1: f64 = 1.4;
    let (q2, q3) = four_bar_closure(la, lb, lc, ln, q1);
    let params = vec![la, lb, lc, ln, m1, m2, g];
    let energy = |q: &[f64], u: &[f64]| {
        let (v1x, v1y) = (-la * q[0].sin() * u[0], la * q[0].cos() * u[0]);
        let (v2x, v2y) = (v1x - lb * q[1].sin() * u[1], v1y + lb * q[1].cos() * u[1]);
        let (y1, y2) = (la * q[0].sin(), la * q[0].sin() + lb * q[1].sin());
        0.5 * m1 * (v1x * v1x + v1y * v1y) + 0.5 * m2 * (v2x * v2x + v2y * v2y) + g * (m1 * y1 + m2 * y2)
    };
    let partitioned = kane_runtime::Partitioned::new(models::FOUR_BAR_PARTITIONS).unwrap();
    // Start at rest: u = 0 satisfies the velocity constraints.
    let sim = Simulation {
        params: params.clone(),
        inputs: vec![],
        q0: vec![q1, q2, q3],
        u0: vec![0.0, 0.0, 0.0],
        t0: 0.0,
        t_end: 6.0,
        samples: 601,
        method: Method::Dopri5 { rtol: 1e-11, atol: 1e-12 },
        stabilization: kane_runtime::Stabilization::None,
    };
    let rec = simulate(&partitioned, &sim, &|_, _| {}).unwrap();
    let e0 = energy(&rec.q[0], &rec.u[0]);
    let drift = rec.q.iter().zip(&rec.u).map(|(q, u)| (energy(q, u) - e0).abs()).fold(0.0, f64::max);
    let toggles =
        rec.q.windows(2).filter(|w| (w[0][1] - w[0][2]).sin().signum() != (w[1][1] - w[1][2]).sin().signum()).count();
    let closure = rec.residual_position.iter().flat_map(|r| r.iter()).fold(0.0f64, |m, x| m.max(x.abs()));
    eprintln!(
        "four-bar: {toggles} toggle crossings, energy drift {drift:e} (E0 = {e0:.3}), loop-closure drift {closure:e}"
    );
    assert!(toggles >= 2, "the motion should cross coupler-rocker collinearity (toggles: {toggles})");
    // Dopri5 at rtol 1e-11 over ~6 s of O(1) motion: energy is kept to ~1e-9 of E0 ~ 10.
    assert!(drift < 1e-8 * e0.abs().max(1.0), "energy drift {drift:e}");
    // The crank-independent partition alone loses accuracy at the toggles (measured: energy
    // drift 9.2e-4 against 6.6e-10, with 26% more right-hand-side calls): it must fail or
    // drift at least a thousand times more.
    match simulate(models::by_name("four_bar").unwrap(), &sim, &|_, _| {}) {
        Err(e) => eprintln!("four-bar, crank-independent partition alone: {e}"),
        Ok(r) => {
            let d1 = r.q.iter().zip(&r.u).map(|(q, u)| (energy(q, u) - e0).abs()).fold(0.0, f64::max);
            eprintln!(
                "four-bar, crank-independent partition alone: energy drift {d1:e}, {} rhs calls (partitioned: {})",
                r.rhs_calls, rec.rhs_calls
            );
            assert!(d1 > 1e3 * drift, "the single partition is not worse: {d1:e} vs {drift:e}");
        }
    }
}

/// The coupler and rocker angles `(q2, q3)` that close the four-bar's loop at crank angle
/// `q1` (the rocker's upper branch).
fn four_bar_closure(la: f64, lb: f64, lc: f64, ln: f64, q1: f64) -> (f64, f64) {
    let (ax, ay) = (la * q1.cos() - ln, la * q1.sin());
    let d = (ax * ax + ay * ay).sqrt();
    let q3 = ay.atan2(ax) + ((lc * lc + d * d - lb * lb) / (2.0 * lc * d)).acos();
    let q2 = (lc * q3.sin() - la * q1.sin()).atan2(ln + lc * q3.cos() - la * q1.cos());
    (q2, q3)
}

/// A run of `model` and its final `[q; u]`.
fn final_state(model: &dyn kane_runtime::Model, sim: &Simulation) -> Vec<f64> {
    let rec = simulate(model, sim, &|_, _| {}).unwrap();
    rec.q.last().unwrap().iter().chain(rec.u.last().unwrap()).copied().collect()
}

/// The final state of `sim` by `tests/reference/trajectory.py` (the independent formulation
/// `formulation`, hand-written in `tests/reference/`, integrated in decimal arithmetic by
/// extrapolation of order 16 at local tolerance 1e-20); checks the script's own error estimate.
fn decimal_final_state(formulation: &str, model: &dyn kane_runtime::Model, sim: &Simulation) -> Vec<f64> {
    let r = kane_examples::scenarios::decimal_trajectory(formulation, 1e-20, model, sim).unwrap();
    // The reference must be far below the errors it measures (1e-8 and up, below).
    assert!(
        r.error_estimate < 1e-14,
        "decimal reference not converged: {}, estimated error {:e}",
        r.how,
        r.error_estimate
    );
    r.state
}

/// RK4 on kane's generated `u'` converges at fourth order to a trajectory computed without
/// kane: a formulation written by hand (d'Alembert's principle for the double pendulum on a
/// free cart; Lagrange multipliers on three angles for the four-bar, whose kane model is
/// Kane's full-order `T u' = rhs` with `A'`, `B'`) integrated in decimal arithmetic. Halving
/// the step must divide the final-state error by 2^4 = 16, up to the next term of the error
/// expansion (`O(h)` relative). At dt = 0.02 that term is still large (measured ratio 34 for
/// the pendulum), from 0.01 on the ratios are 15.3-15.9 (errors 7e-6 down to 1.4e-8), so
/// the band is 16 ± 25%. A model whose `u'` differed from the independent one by `d` would
/// stall at an error ~`d` and the ratio would fall towards 1; a first-order slip in the
/// integrator would give 2. The reference's own error estimate must be below 1e-14, a
/// millionth of the smallest error measured.
#[test]
fn rk4_converges_at_fourth_order_to_an_independent_decimal_trajectory() {
    let pendulum = models::by_name("pendulum_cart_2").unwrap();
    let four_bar = models::by_name("four_bar").unwrap();
    let (la, lb, lc, ln, m1, m2, g) = (1.0f64, 2.2, 1.8, 2.5, 1.0, 0.7, 9.81);
    // A consistent four-bar start: q1 given, q3 and q2 closing the loop, the crank turning.
    let q1: f64 = 0.8;
    let (q2, q3) = four_bar_closure(la, lb, lc, ln, q1);
    // Velocities: u1 = 1 and (u2, u3) from the two velocity constraints.
    let (det, w) = (lb * lc * (q3 - q2).sin(), 1.0);
    let u2 = la * lc * (q1 - q3).sin() * w / det;
    let u3 = la * lb * (q1 - q2).sin() * w / det;
    let base = |params: Vec<f64>, inputs: Vec<f64>, q0: Vec<f64>, u0: Vec<f64>| Simulation {
        params,
        inputs,
        q0,
        u0,
        t0: 0.0,
        t_end: 1.0,
        samples: 2,
        method: Method::Rk4 { dt: 0.1 },
        stabilization: kane_runtime::Stabilization::None,
    };
    let cases = [
        (
            "pendulum_cart_2",
            pendulum,
            base(vec![1.0, 0.5, 0.7, 1.0, 0.8, 9.81], vec![0.0], vec![0.0, -0.3, 0.9], vec![0.0, 0.5, -0.4]),
        ),
        ("four_bar", four_bar, base(vec![la, lb, lc, ln, m1, m2, g], vec![], vec![q1, q2, q3], vec![w, u2, u3])),
    ];
    for (formulation, model, sim) in cases {
        let reference = decimal_final_state(formulation, model, &sim);
        let errors: Vec<f64> = [0.01, 0.005, 0.0025]
            .iter()
            .map(|&dt| {
                let x = final_state(model, &Simulation { method: Method::Rk4 { dt }, ..sim.clone() });
                x.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
            })
            .collect();
        let ratios = [errors[0] / errors[1], errors[1] / errors[2]];
        eprintln!("{formulation}: RK4 errors at dt 0.01, 0.005, 0.0025: {errors:?}, ratios {ratios:?}");
        // The smallest error must be far above f64 rounding (~1e-15) for the ratio to mean anything.
        assert!(errors[2] > 1e-12, "{formulation}: errors {errors:?} too small to measure an order");
        for r in ratios {
            assert!(
                (12.0..20.0).contains(&r),
                "{formulation}: error ratio {r} per halving, expected 16 (errors {errors:?})"
            );
        }
    }
}

/// The driver's bounds and its progress, on Example 3 (moved from kane-runtime's unit tests
/// when the zoo left the runtime crate).
mod driver {
    use kane_runtime::{MAX_RECORD_BYTES, Method, Model, SimError, Simulation, Stabilization, simulate, simulate_with};

    /// Example 3 for one second, RK4 at `dt`, recording `samples` samples.
    fn ex3(dt: f64, samples: usize) -> (&'static dyn Model, Simulation) {
        let sim = Simulation {
            params: vec![1.0, 2.0, 1.0, 2.0, 1.0, 0.5],
            inputs: vec![],
            q0: vec![1.2, 0.4],
            u0: vec![0.3, -0.21],
            t0: 0.0,
            t_end: 1.0,
            samples,
            method: Method::Rk4 { dt },
            stabilization: Stabilization::None,
        };
        (kane_zoo::by_name("paper_ex3").expect("compiled in"), sim)
    }

    #[test]
    fn an_rk4_step_below_the_resolution_of_t_is_refused() {
        // The case: at t = 1, f64 resolves steps above 2.2e-16, so 1e-17 never moves t.
        let (m, sim) = ex3(1e-17, 2);
        let err = simulate(m, &sim, &|_, _| {}).unwrap_err();
        assert_eq!(err, SimError::StepBelowResolution { t: 1.0, dt: 1e-17 });
        assert!(err.to_string().contains("cannot advance time at t = 1"), "{err}");
    }

    #[test]
    fn an_rk4_run_beyond_the_step_bound_is_refused() {
        // 1 s at 1e-9 is 1e9 steps, ten times MAX_STEPS (ceil of the quotient, exact to a step).
        let (m, sim) = ex3(1e-9, 2);
        let err = simulate(m, &sim, &|_, _| {}).unwrap_err();
        assert!(matches!(err, SimError::TooManySteps { t: 0.0, steps } if (steps - 1e9).abs() <= 1.0), "{err:?}");
        assert!(err.to_string().contains("more than the bound of 100000000"), "{err}");
    }

    #[test]
    fn a_record_beyond_its_bound_is_refused_before_allocating() {
        let (m, mut sim) = ex3(0.01, usize::MAX);
        // usize::MAX samples would take ~2^72 bytes: refused by arithmetic, nothing allocated.
        let err = simulate(m, &sim, &|_, _| {}).unwrap_err();
        assert!(matches!(err, SimError::RecordTooLarge { samples: usize::MAX, bytes } if bytes > 1 << 70), "{err:?}");
        assert!(err.to_string().contains("more than the bound of 1073741824"), "{err}");
        // The bound is exact: the largest count that fits is accepted, one more is not.
        sim.samples = 1;
        let per_sample = sim.record_bytes(m);
        sim.samples = (u128::from(MAX_RECORD_BYTES) / per_sample) as usize;
        assert_eq!(sim.validate(m), Ok(()));
        sim.samples += 1;
        assert!(matches!(sim.validate(m), Err(SimError::RecordTooLarge { .. })));
    }

    #[test]
    fn samples_closer_than_time_resolves_are_refused() {
        // Near t = 1e9 f64 resolves 2.2e-7 (by the integrator's rule): 1001 samples over 1e-6
        // are 1e-9 apart.
        let (m, mut sim) = ex3(1e-3, 1001);
        (sim.t0, sim.t_end) = (1e9, 1e9 + 1e-6);
        let err = simulate(m, &sim, &|_, _| {}).unwrap_err().to_string();
        assert!(err.contains("closer than time resolves"), "{err}");
    }

    #[test]
    fn progress_sees_every_step_and_sample_in_order() {
        let (m, sim) = ex3(0.01, 11);
        let mut seen = Vec::new();
        let rec = simulate_with(m, &sim, &|_, _| {}, Some(&mut |t| seen.push(t))).unwrap();
        // RK4 starts each step once (4 calls per step) and each of the 10 intervals ends in a
        // sample, reported too; times never go back, and the last is the end, exactly.
        assert_eq!(seen.len(), rec.rhs_calls / 4 + 10);
        assert!(seen.windows(2).all(|p| p[0] <= p[1]), "in order");
        assert_eq!((seen[0], *seen.last().unwrap()), (0.0, 1.0));
        // Without an observer the run is the same run.
        assert_eq!(simulate(m, &sim, &|_, _| {}).unwrap().q, rec.q);
    }
}
