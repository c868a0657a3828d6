//! The generated linearizations against central finite differences of the generated nonlinear
//! `q'` and `u'`, on the constraint manifold: the reduced state `x = [q_I; u_I]` is completed to
//! full `(q, u)` by Newton on the configuration constraints (for `q_D`) and by the velocity
//! constraints (for `u_D`), exactly as the elimination in `linearize` assumes.

use kane_runtime::Model;
use kane_tests::Rng;
use kane_zoo as models;
use nalgebra::{DMatrix, DVector};

struct Case {
    model: &'static dyn Model,
    p: Vec<f64>,
    q: Vec<f64>,
    u_i: Vec<f64>,
}

/// Complete `x = [q_I; u_I]` to `(q, u)` on the constraints; `q_guess` seeds the dependent
/// coordinates.
fn complete(m: &dyn Model, p: &[f64], x: &[f64], q_guess: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (nq, nu, ni, npos) = (m.nq(), m.nu(), m.n_independent(), m.n_position_constraints());
    let states = m.states();
    let w = vec![0.0; m.inputs().len()];
    let mut q = q_guess.to_vec();
    let ind: Vec<usize> = (0..nq).filter(|i| states.contains(&m.coordinates()[*i])).collect();
    let dep: Vec<usize> = (0..nq).filter(|i| !ind.contains(i)).collect();
    for (k, &i) in ind.iter().enumerate() {
        q[i] = x[k];
    }
    for _ in 0..50 {
        let mut f = vec![0.0; npos];
        m.residual_position(0.0, &q, p, &w, &mut f).unwrap();
        if f.iter().all(|r| r.abs() < 1e-15) {
            break;
        }
        let mut jac = vec![0.0; npos * nq];
        m.position_jacobian(0.0, &q, p, &w, &mut jac).unwrap();
        let jd = DMatrix::from_fn(npos, npos, |r, c| jac[r * nq + dep[c]]);
        let step = jd.lu().solve(&DVector::from_vec(f)).expect("df/dq_D regular");
        for (c, &i) in dep.iter().enumerate() {
            q[i] -= step[c];
        }
    }
    let mut u = vec![0.0; nu];
    u[..ni].copy_from_slice(&x[ind.len()..]);
    // u_D - A u_I - B is linear in u_D with unit coefficient: one step is exact.
    let mut r = vec![0.0; nu - ni];
    m.residual_velocity(0.0, &q, &u, p, &w, &mut r).unwrap();
    for k in 0..nu - ni {
        u[ni + k] -= r[k];
    }
    (q, u)
}

/// The reduced rates `[q_I'; u_I']` at `x` with inputs `w`.
fn rates(m: &dyn Model, p: &[f64], x: &[f64], w: &[f64], q_guess: &[f64]) -> Vec<f64> {
    let (q, u) = complete(m, p, x, q_guess);
    let mut qd = vec![0.0; m.nq()];
    let mut ud = vec![0.0; m.nu()];
    m.q_dot(0.0, &q, &u, p, w, &mut qd).unwrap();
    m.u_dot(0.0, &q, &u, p, w, &mut ud).unwrap();
    let states = m.states();
    let mut out: Vec<f64> = (0..m.nq()).filter(|i| states.contains(&m.coordinates()[*i])).map(|i| qd[i]).collect();
    out.extend(&ud[..m.n_independent()]);
    out
}

fn check(case: &Case) -> f64 {
    let m = case.model;
    let (nw, ns) = (m.inputs().len(), m.states().len());
    assert!(ns > 0, "{} has no linearization", m.name());
    let ind: Vec<usize> = (0..m.nq()).filter(|i| m.states().contains(&m.coordinates()[*i])).collect();
    let mut x: Vec<f64> = ind.iter().map(|&i| case.q[i]).collect();
    x.extend(&case.u_i);
    let (q, u) = complete(m, &case.p, &x, &case.q);
    let w = vec![0.0; nw];
    let (mut a, mut b) = (vec![0.0; ns * ns], vec![0.0; ns * nw]);
    m.linearize(0.0, &q, &u, &case.p, &w, &mut a, &mut b).unwrap();
    // Central differences: truncation ~h^2 |f'''| ~ 1e-10, rounding ~eps |f| / h ~ 1e-10 at
    // h = 1e-5 on values of order one; 1e-7 of the Jacobian's scale leaves three orders of
    // margin over both and is still far below any real error (a missing term is O(1)).
    let h = 1e-5;
    let mut worst = 0.0f64;
    let scale = a.iter().chain(&b).fold(1.0f64, |s, v| s.max(v.abs()));
    for k in 0..ns + nw {
        let (mut xp, mut xm, mut wp, mut wm) = (x.clone(), x.clone(), w.clone(), w.clone());
        if k < ns {
            xp[k] += h;
            xm[k] -= h;
        } else {
            wp[k - ns] += h;
            wm[k - ns] -= h;
        }
        let (fp, fm) = (rates(m, &case.p, &xp, &wp, &q), rates(m, &case.p, &xm, &wm, &q));
        for r in 0..ns {
            let fd = (fp[r] - fm[r]) / (2.0 * h);
            let exact = if k < ns { a[r * ns + k] } else { b[r * nw + k - ns] };
            let err = (fd - exact).abs() / scale;
            assert!(
                err < 1e-7,
                "{}: d({})'/d({}) = {exact} vs finite difference {fd}",
                m.name(),
                m.states()[r],
                if k < ns { m.states()[k] } else { m.inputs()[k - ns] }
            );
            worst = worst.max(err);
        }
    }
    worst
}

fn random(rng: &mut Rng, n: usize, a: f64, b: f64) -> Vec<f64> {
    (0..n).map(|_| rng.range(a, b)).collect()
}

#[test]
fn generated_linearizations_match_finite_differences() {
    let mut rng = Rng(0x5eed_1234);
    let bike_p = kane_examples::bicycle::benchmark_parameters().unwrap().to_vec();
    let four_bar_p = |m: &dyn Model| -> Vec<f64> {
        m.parameters()
            .iter()
            .map(|n| match *n {
                "la" => 1.0,
                "lb" => 2.2,
                "lc" => 1.8,
                "ln" => 2.5,
                "g" => 9.81,
                _ => 1.3,
            })
            .collect()
    };
    let mut cases = Vec::new();
    for _ in 0..3 {
        for m in [
            &models::paper_ex3::Model as &dyn Model,
            &models::chaplygin_sleigh::Model,
            &models::rolling_disc::Model,
            &models::pendulum_cart_1::Model,
            &models::pendulum_cart_2::Model,
        ] {
            let mut q = random(&mut rng, m.nq(), -1.0, 1.0);
            if m.name() == "paper_ex3" {
                // Example 3 has x^2 and y^2 terms: keep x away from the wire's ends.
                q = vec![rng.range(0.8, 1.2), rng.range(0.2, 0.6)];
            }
            if m.name() == "rolling_disc" {
                q[1] = rng.range(-0.6, 0.6); // lean away from lying flat
            }
            cases.push(Case {
                model: m,
                p: random(&mut rng, m.parameters().len(), 0.5, 2.0),
                q,
                u_i: random(&mut rng, m.n_independent(), -1.0, 1.0),
            });
        }
        let fb = &models::four_bar::Model;
        cases.push(Case {
            model: fb,
            p: four_bar_p(fb),
            q: vec![rng.range(0.5, 1.0), 0.3, 1.4],
            u_i: random(&mut rng, 1, -1.0, 1.0),
        });
        // The bicycle leaning, steering, rolling and turning: pitch from the constraint.
        let bike = &models::whipple_bicycle::Model;
        let mut q = vec![0.0; 8];
        q[2] = rng.range(-3.0, 3.0); // yaw
        q[3] = rng.range(-0.3, 0.3); // lean
        q[5] = rng.range(-0.3, 0.3); // steer
        cases.push(Case {
            model: bike,
            p: bike_p.clone(),
            q,
            u_i: vec![rng.range(-0.5, 0.5), rng.range(-0.5, 0.5), rng.range(-15.0, -5.0)],
        });
    }
    let mut report = Vec::new();
    for c in &cases {
        report.push((c.model.name(), check(c)));
    }
    for (n, e) in report {
        println!("{n}: worst |A - FD| / scale = {e:.1e}");
    }
}
