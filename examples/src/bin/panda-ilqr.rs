//! `panda-ilqr`: the Franka Panda reaching a joint-space target 1.66 rad away in 0.3 s, fast
//! enough that its torque limits bind, planned by iLQR on kane's generated dynamics and their generated derivatives.
//!
//! The plant is the committed module `kane_robots::panda` (`u_dot`, and `u_dot_derivatives`
//! for the Jacobians `∂u'/∂q`, `∂u'/∂u`, `∂u'/∂w`), stepped by semi-implicit Euler
//! (`u+ = u + h u'`, `q+ = q + h u+`, `h` = 10 ms, 30 steps), whose Jacobians follow from
//! those three exactly. The cost is a small running cost on speeds and torques and a terminal
//! cost on the distance to the target and the final speeds. iLQR (Li and Todorov 2004): a
//! backward Riccati pass on the linearized steps (Levenberg–Marquardt regularization of
//! `Q_uu`), a forward pass with a backtracking line search; torques are clamped to the URDF's
//! effort limits in the forward pass. The same solve is run twice, with the derivatives in
//! `f64` and in `f32` (`kane_example_embedded_f32::panda`, the `no_std` f32 module of the same
//! robot; the rollouts stay `f64`), and each iteration timed.
//!
//! `panda-ilqr [--out <dir>] [--iterations <n>]` prints a JSON summary and writes
//! `<dir>/panda_ilqr_cost.svg` (cost per iteration) and `<dir>/panda_ilqr_motion.svg`.

use kane_example_embedded_f32::panda as p32;
use kane_robots::panda as p64;
use nalgebra::{SMatrix, SVector};
use serde_json::json;
use std::time::Instant;

const N: usize = p64::NU;
const NX: usize = 2 * N;
const STEPS: usize = 30;
const H: f64 = 0.01;
/// Effort limits of `robots/urdf/panda.urdf` (N m for the arm, N for the fingers).
const LIMITS: [f64; N] = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0, 100.0, 100.0];
const START: [f64; N] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785, 0.02, 0.02];
const TARGET: [f64; N] = [0.9, -0.2, -0.5, -1.6, 0.4, 2.1, 0.2, 0.02, 0.02];

type X = SVector<f64, NX>;
type W = SVector<f64, N>;
type A = SMatrix<f64, NX, NX>;
type B = SMatrix<f64, NX, N>;

/// `∂u'/∂q`, `∂u'/∂u`, `∂u'/∂w` at a state, row-major: from the f64 or the f32 module.
type Derivatives = fn(&[f64; N], &[f64; N], &[f64; N]) -> Result<[[f64; N * N]; 3], String>;

fn derivatives_f64(q: &[f64; N], u: &[f64; N], w: &[f64; N]) -> Result<[[f64; N * N]; 3], String> {
    let mut d = [[0.0; N * N]; 3];
    let [dq, du, dw] = &mut d;
    p64::u_dot_derivatives(0.0, q, u, &[], w, dq, du, dw).map_err(|e| e.to_string())?;
    Ok(d)
}

fn derivatives_f32(q: &[f64; N], u: &[f64; N], w: &[f64; N]) -> Result<[[f64; N * N]; 3], String> {
    let narrow = |x: &[f64; N]| -> [f32; N] { std::array::from_fn(|i| x[i] as f32) };
    let mut d = [[0.0f32; N * N]; 3];
    let [dq, du, dw] = &mut d;
    p32::u_dot_derivatives(0.0, &narrow(q), &narrow(u), &[], &narrow(w), dq, du, dw).map_err(|e| e.to_string())?;
    Ok(d.map(|m| m.map(f64::from)))
}

fn split(x: &X) -> ([f64; N], [f64; N]) {
    (std::array::from_fn(|i| x[i]), std::array::from_fn(|i| x[N + i]))
}

/// One semi-implicit Euler step of the plant.
fn step(x: &X, w: &W) -> Result<X, String> {
    let (q, u) = split(x);
    let mut a = [0.0; N];
    p64::u_dot(0.0, &q, &u, &[], &(*w).into(), &mut a).map_err(|e| e.to_string())?;
    let mut next = X::zeros();
    for i in 0..N {
        next[N + i] = u[i] + H * a[i];
        next[i] = q[i] + H * next[N + i];
    }
    Ok(next)
}

/// The step's Jacobians from `∂u'/∂(q, u, w)`: `u+ = u + h u'`, `q+ = q + h u+`.
fn linearize(derivatives: Derivatives, x: &X, w: &W) -> Result<(A, B), String> {
    let (q, u) = split(x);
    let [dq, du, dw] = derivatives(&q, &u, &(*w).into())?;
    let (mut a, mut b) = (A::identity(), B::zeros());
    for r in 0..N {
        a[(r, N + r)] += H;
        for c in 0..N {
            let (jq, ju, jw) = (dq[r * N + c], du[r * N + c], dw[r * N + c]);
            a[(N + r, c)] = H * jq;
            a[(N + r, N + c)] += H * ju;
            b[(N + r, c)] = H * jw;
            a[(r, c)] += H * H * jq;
            a[(r, N + c)] += H * H * ju;
            b[(r, c)] = H * H * jw;
        }
    }
    Ok((a, b))
}

/// The cost's weights: running `h (|u|² Qv + |w|² R) / 2`, terminal `(|q - q*|² Qf + |u|² Qs) / 2`.
const QV: f64 = 1e-2;
const R: f64 = 1e-4;
const QF: f64 = 1e3;
const QS: f64 = 1e2;

fn running(x: &X, w: &W) -> f64 {
    0.5 * H * (QV * x.rows(N, N).norm_squared() + R * w.norm_squared())
}

fn terminal(x: &X) -> f64 {
    let target = W::from(TARGET);
    0.5 * (QF * (x.rows(0, N) - target).norm_squared() + QS * x.rows(N, N).norm_squared())
}

/// A rollout from the start under `w` (clamped to the limits), with its cost.
fn rollout(w: &mut [W]) -> Result<(Vec<X>, f64), String> {
    let mut xs = vec![X::from_iterator(START.iter().copied().chain([0.0; N]))];
    let mut cost = 0.0;
    for wk in w.iter_mut() {
        *wk = clamp(wk);
        let x = xs.last().expect("the start");
        cost += running(x, wk);
        xs.push(step(x, wk)?);
    }
    Ok((xs.clone(), cost + terminal(xs.last().expect("the end"))))
}

fn clamp(w: &W) -> W {
    W::from_fn(|i, _| w[i].clamp(-LIMITS[i], LIMITS[i]))
}

/// Gains of one backward pass: feedforward `k` and feedback `K` per step, and the expected
/// decrease's linear and quadratic parts; `None` where `Q_uu` is not positive definite.
type Gains = (Vec<W>, Vec<SMatrix<f64, N, NX>>, f64, f64);

fn backward(linear: &[(A, B)], xs: &[X], ws: &[W], mu: f64) -> Option<Gains> {
    let target = W::from(TARGET);
    let mut vx = X::zeros();
    vx.rows_mut(0, N).copy_from(&(QF * (xs[STEPS].rows(0, N) - target)));
    vx.rows_mut(N, N).copy_from(&(QS * xs[STEPS].rows(N, N)));
    let mut vxx = A::from_diagonal(&X::from_fn(|i, _| if i < N { QF } else { QS }));
    let (mut ks, mut gains, mut d1, mut d2) = (vec![W::zeros(); STEPS], vec![SMatrix::zeros(); STEPS], 0.0, 0.0);
    let lxx = A::from_diagonal(&X::from_fn(|i, _| if i < N { 0.0 } else { H * QV }));
    for k in (0..STEPS).rev() {
        let (a, b) = &linear[k];
        let mut lx = X::zeros();
        lx.rows_mut(N, N).copy_from(&(H * QV * xs[k].rows(N, N)));
        let (qx, qu) = (lx + a.transpose() * vx, H * R * ws[k] + b.transpose() * vx);
        let qxx = lxx + a.transpose() * vxx * a;
        let quu = SMatrix::<f64, N, N>::identity() * (H * R + mu) + b.transpose() * vxx * b;
        let qux = b.transpose() * vxx * a;
        let chol = quu.cholesky()?;
        let (kk, gain) = (-chol.solve(&qu), -chol.solve(&qux));
        vx = qx + gain.transpose() * quu * kk + gain.transpose() * qu + qux.transpose() * kk;
        vxx = qxx + gain.transpose() * quu * gain + gain.transpose() * qux + qux.transpose() * gain;
        vxx = 0.5 * (vxx + vxx.transpose());
        d1 += kk.dot(&qu);
        d2 += 0.5 * kk.dot(&(quu * kk));
        (ks[k], gains[k]) = (kk, gain);
    }
    Some((ks, gains, d1, d2))
}

/// One iterate: the controls, their trajectory and cost.
struct Iterate {
    ws: Vec<W>,
    xs: Vec<X>,
    cost: f64,
}

/// The forward pass: the controls `w + alpha k + K (x - x_nominal)`, clamped, along the
/// plant's own trajectory.
fn forward(it: &Iterate, ks: &[W], gains: &[SMatrix<f64, N, NX>], alpha: f64) -> Result<Iterate, String> {
    let (mut ws, mut xs, mut cost) = (Vec::with_capacity(STEPS), vec![it.xs[0]], 0.0);
    for k in 0..STEPS {
        let x = xs[k];
        let w = clamp(&(it.ws[k] + alpha * ks[k] + gains[k] * (x - it.xs[k])));
        cost += running(&x, &w);
        xs.push(step(&x, &w)?);
        ws.push(w);
    }
    cost += terminal(&xs[STEPS]);
    Ok(Iterate { ws, xs, cost })
}

/// One iLQR iteration from `it`: linearize along it, a backward pass (raising `mu` until
/// `Q_uu` is positive definite), and a line search on the forward pass; `None` when no step
/// lowers the cost.
fn iterate(derivatives: Derivatives, it: &Iterate, mu: &mut f64) -> Result<Option<Iterate>, String> {
    let linear: Vec<(A, B)> =
        (0..STEPS).map(|k| linearize(derivatives, &it.xs[k], &it.ws[k])).collect::<Result<_, _>>()?;
    while *mu < 1e6 {
        let Some((ks, gains, d1, d2)) = backward(&linear, &it.xs, &it.ws, *mu) else {
            *mu *= 10.0;
            continue;
        };
        let mut alpha = 1.0;
        while alpha > 1e-3 {
            let next = forward(it, &ks, &gains, alpha)?;
            let expected = -(alpha * d1 + alpha * alpha * d2);
            if next.cost < it.cost && (it.cost - next.cost) > 1e-4 * expected.max(0.0) {
                *mu = (*mu / 10.0).max(1e-9);
                return Ok(Some(next));
            }
            alpha *= 0.5;
        }
        *mu *= 10.0;
    }
    Ok(None)
}

/// The solve: gravity compensation at the start as the first guess, then `iterations` iLQR
/// iterations (fewer once one lowers the cost by less than 1e-9 of it, or none lowers it);
/// the cost after each, and each one's time.
fn solve(derivatives: Derivatives, iterations: usize) -> Result<(Iterate, Vec<f64>, Vec<f64>), String> {
    let mut g = [0.0; N];
    p64::gravity(0.0, &START, &[], &mut g).map_err(|e| e.to_string())?;
    let mut ws = vec![W::from(g); STEPS];
    let (xs, cost) = rollout(&mut ws)?;
    let (mut it, mut costs, mut times, mut mu) = (Iterate { ws, xs, cost }, vec![cost], vec![], 1e-6);
    for _ in 0..iterations {
        let t0 = Instant::now();
        let Some(next) = iterate(derivatives, &it, &mut mu)? else { break };
        times.push(t0.elapsed().as_secs_f64());
        costs.push(next.cost);
        let converged = it.cost - next.cost < 1e-9 * it.cost;
        it = next;
        if converged {
            break;
        }
    }
    Ok((it, costs, times))
}

/// ns per `u_dot_derivatives` call of each precision, at the start.
fn derivative_ns(derivatives: Derivatives) -> Result<f64, String> {
    let (mut q, u, w) = (START, [0.1; N], [1.0; N]);
    let calls = 2000;
    let t0 = Instant::now();
    for k in 0..calls {
        q[0] = std::hint::black_box(1e-6 * k as f64);
        std::hint::black_box(derivatives(&q, &u, &w)?);
    }
    Ok(t0.elapsed().as_secs_f64() * 1e9 / calls as f64)
}

fn plots(out: &std::path::Path, costs: &[(&str, Vec<f64>)], best: &Iterate) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(out).map_err(|e| e.to_string())?;
    let (cost_svg, motion_svg) = (out.join("panda_ilqr_cost.svg"), out.join("panda_ilqr_motion.svg"));
    let series: Vec<(&str, Vec<(f64, f64)>)> =
        costs.iter().map(|(l, c)| (*l, c.iter().enumerate().map(|(k, c)| ((k + 1) as f64, *c)).collect())).collect();
    kane_examples::plot::loglog(&cost_svg, "Panda iLQR: cost per iteration", "iteration + 1", "cost", &series)
        .map_err(|e| e.to_string())?;
    let t: Vec<f64> = (0..=STEPS).map(|k| k as f64 * H).collect();
    let target = W::from(TARGET);
    let distance = best.xs.iter().map(|x| (x.rows(0, N) - target).norm()).collect();
    let speed = best.xs.iter().map(|x| x.rows(N, N).norm()).collect();
    let mut load: Vec<f64> =
        best.ws.iter().map(|w| (0..N).map(|i| w[i].abs() / LIMITS[i]).fold(0.0, f64::max)).collect();
    load.push(*load.last().expect("steps"));
    kane_examples::plot::lines(
        &motion_svg,
        "Panda iLQR: the planned motion (nonlinear plant)",
        &t,
        &[("|q - q*| [rad]", distance), ("|u| [rad/s]", speed), ("max |w_i| / limit_i", load)],
    )
    .map_err(|e| e.to_string())?;
    Ok(vec![cost_svg.display().to_string(), motion_svg.display().to_string()])
}

fn run() -> Result<String, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (mut out, mut iterations) = (kane_examples::workspace_root().join("out"), 30);
    let mut rest = args.iter();
    while let Some(flag) = rest.next() {
        let value = rest.next().ok_or(format!("`{flag}` needs a value"))?;
        match flag.as_str() {
            "--out" => out = value.into(),
            "--iterations" => {
                iterations = value.parse().map_err(|_| format!("--iterations: `{value}` is not a count"))?
            }
            _ => return Err(format!("unknown flag `{flag}`; usage: panda-ilqr [--out <dir>] [--iterations <n>]")),
        }
    }
    let (best, costs64, times64) = solve(derivatives_f64, iterations)?;
    let (best32, costs32, times32) = solve(derivatives_f32, iterations)?;
    let plots = plots(&out, &[("f64 derivatives", costs64.clone()), ("f32 derivatives", costs32.clone())], &best)?;
    let end = best.xs[STEPS];
    let mean_ms = |t: &[f64]| 1e3 * t.iter().sum::<f64>() / t.len().max(1) as f64;
    let summary = json!({
        "steps": STEPS, "h": H, "start": START, "target": TARGET,
        "cost_per_iteration_f64": costs64, "cost_per_iteration_f32": costs32,
        "final_distance_to_target": (end.rows(0, N) - W::from(TARGET)).norm(),
        "final_speed": end.rows(N, N).norm(),
        "final_cost_f32_derivatives": best32.cost,
        "peak_torque_over_limit": best.ws.iter().map(|w| (0..N).map(|i| w[i].abs() / LIMITS[i]).fold(0.0, f64::max)).fold(0.0, f64::max),
        "ms_per_iteration_f64": mean_ms(&times64), "ms_per_iteration_f32": mean_ms(&times32),
        "ns_per_u_dot_derivatives_f64": derivative_ns(derivatives_f64)?,
        "ns_per_u_dot_derivatives_f32": derivative_ns(derivatives_f32)?,
        "plots": plots,
    });
    Ok(serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())? + "\n")
}

fn main() -> std::process::ExitCode {
    kane_examples::exit_with("panda-ilqr", run())
}
