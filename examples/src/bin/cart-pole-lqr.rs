//! `cart-pole-lqr`: an LQR controller for the cart-pole (`pendulum_cart_1`) designed on the
//! generated linearization and run in closed loop on the generated nonlinear dynamics.
//!
//! The upright equilibrium is `q1 = pi/2` (link angle from +x). The generated `linearize`
//! gives `x' = A x + B F` in `x = (q0, q1, u0, u1)`; the controller samples at 100 Hz, so the
//! plant is discretized exactly for a zero-order hold (`exp([[A, B], [0, 0]] h)`) and the
//! discrete Riccati equation is iterated to its fixed point. The nonlinear model is then
//! integrated (DOPRI5, rtol 1e-10) between samples with the force held, from a start 0.4 rad
//! off upright. Prints a JSON summary and writes `out/cart_pole_lqr.svg` (or `--out <dir>`).

use kane_runtime::{Method, Simulation, Stabilization, simulate};
use kane_zoo::pendulum_cart_1 as cp;
use nalgebra::{DMatrix, DVector};
use serde_json::json;

fn run() -> Result<String, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = match args.as_slice() {
        [flag, dir] if flag == "--out" => std::path::PathBuf::from(dir),
        [] => kane_examples::workspace_root().join("out"),
        _ => return Err("usage: cart-pole-lqr [--out <dir>]".into()),
    };
    // m0 (cart), m1 (bob), l1, g in the model's order.
    let value = |n: &str| match n {
        "m0" => 1.0,
        "m1" => 0.2,
        "l1" => 0.5,
        "g" => 9.81,
        _ => f64::NAN,
    };
    let p: [f64; cp::NP] = std::array::from_fn(|i| value(cp::PARAMETERS[i]));
    let upright = [0.0, std::f64::consts::FRAC_PI_2];
    let (mut a, mut b) = ([[0.0; cp::N_STATES]; cp::N_STATES], [[0.0; cp::NW]; cp::N_STATES]);
    cp::linearize(0.0, &upright, &[0.0; cp::NU], &p, &[0.0], &mut a, &mut b).map_err(|e| format!("{e:?}"))?;
    let n = cp::N_STATES;
    let h = 0.01;
    // Zero-order-hold discretization.
    let mut aug = DMatrix::<f64>::zeros(n + 1, n + 1);
    for i in 0..n {
        for j in 0..n {
            aug[(i, j)] = a[i][j] * h;
        }
        aug[(i, n)] = b[i][0] * h;
    }
    let e = aug.exp();
    let ad = e.view((0, 0), (n, n)).into_owned();
    let bd = e.view((0, n), (n, 1)).into_owned();
    // Weights: cart position and angle errors cost most; force is cheap-ish.
    let q = DMatrix::from_diagonal(&DVector::from_vec(vec![10.0, 100.0, 1.0, 1.0]));
    let r = DMatrix::from_element(1, 1, 0.1);
    let mut pm = q.clone();
    let mut k = DMatrix::<f64>::zeros(1, n);
    for it in 0..100_000 {
        let s = &r + bd.transpose() * &pm * &bd;
        let k_new = s.clone().try_inverse().ok_or("R + B'PB is singular")? * bd.transpose() * &pm * &ad;
        let p_new = &q + ad.transpose() * &pm * (&ad - &bd * &k_new);
        let change = (&p_new - &pm).norm() / p_new.norm();
        pm = p_new;
        k = k_new;
        if change < 1e-13 {
            break;
        }
        if it == 99_999 {
            return Err("the Riccati iteration did not converge".into());
        }
    }
    let closed = &ad - &bd * &k;
    let rho = closed.complex_eigenvalues().iter().map(|z| z.norm()).fold(0.0, f64::max);
    if !(rho < 1.0) {
        return Err(format!("the closed loop is not stable (spectral radius {rho})"));
    }
    // Closed loop on the nonlinear model.
    let mut x = vec![0.0, upright[1] + 0.4, 0.0, 0.0];
    let (mut ts, mut cart, mut angle, mut force) = (vec![0.0], vec![x[0]], vec![x[1] - upright[1]], vec![]);
    let steps = 800;
    for s in 0..steps {
        let err = DVector::from_vec(vec![x[0] - upright[0], x[1] - upright[1], x[2], x[3]]);
        let f = -(&k * err)[0];
        force.push(f);
        let sim = Simulation {
            params: p.to_vec(),
            inputs: vec![f],
            q0: x[..2].to_vec(),
            u0: x[2..].to_vec(),
            t0: s as f64 * h,
            t_end: (s + 1) as f64 * h,
            samples: 2,
            method: Method::Dopri5 { rtol: 1e-10, atol: 1e-12 },
            stabilization: Stabilization::None,
        };
        let rec = simulate(&cp::Model, &sim, &|_, _| {}).map_err(|e| e.to_string())?;
        x = rec.q[1].iter().chain(&rec.u[1]).copied().collect();
        ts.push((s + 1) as f64 * h);
        cart.push(x[0]);
        angle.push(x[1] - upright[1]);
    }
    force.push(*force.last().unwrap_or(&0.0));
    std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
    let svg = out.join("cart_pole_lqr.svg");
    kane_examples::plot::lines(
        &svg,
        "Cart-pole, LQR on the generated linearization, nonlinear plant",
        &ts,
        &[
            ("cart q0 [m]", cart.clone()),
            ("angle q1 - pi/2 [rad]", angle.clone()),
            ("force F / 10 [N]", force.iter().map(|f| f / 10.0).collect()),
        ],
    )
    .map_err(|e| e.to_string())?;
    let tail = |v: &[f64]| v[v.len() - 100..].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let summary = json!({
        "A": a, "B": b, "K": k.iter().copied().collect::<Vec<_>>(),
        "closed_loop_spectral_radius": rho,
        "initial_angle_error": angle[0],
        "peak_force": force.iter().fold(0.0f64, |m, f| m.max(f.abs())),
        "final_second_max_angle_error": tail(&angle),
        "final_second_max_cart_offset": tail(&cart),
        "plot": svg.display().to_string(),
    });
    Ok(serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())? + "\n")
}

fn main() -> std::process::ExitCode {
    kane_examples::exit_with("cart-pole-lqr", run())
}
