//! Work against precision: for each scenario, every integrator kane-runtime offers (RK4 over a
//! range of steps, DOPRI5 over tolerances 1e-3 .. 1e-12) runs to a fixed end time; the error
//! at the end is measured against a reference and plotted against wall time (best of 5),
//! log-log, one curve per method.
//!
//! - `sleigh`: the Chaplygin sleigh through theta = 90° (partitioned model), against the
//!   closed-form forward speed v(t) = V tanh(kappa t + atanh(v0 / V)).
//! - `paper_ex3`, `double_pendulum` (`pendulum_cart_2` with the cart free), `four_bar`
//!   (partitioned, through its toggle positions), `bicycle` (the benchmark bicycle at 5 m/s
//!   after a lean-rate kick): against DOPRI5 at rtol 1e-14, atol 1e-16, the tightest f64 run
//!   (no analytic solution; the reference is f64, so errors below ~1e-12 are not resolved).
//!   Error: the largest absolute difference over the final q and u.
//!
//! Writes `out/work-precision/<scenario>.json` and `.svg`; prints markdown tables.
//! `cargo run --release -p kane-examples --bin work-precision [scenario ...]`

use kane_runtime::{Method, Model, Partitioned, Record, Simulation, Stabilization, models, simulate};
use std::time::Instant;

struct Scenario {
    name: &'static str,
    title: &'static str,
    model: Box<dyn Model>,
    sim: Simulation,
    /// Error of a run; `None`: against the reference run.
    exact: Option<Box<dyn Fn(&Record) -> f64>>,
}

fn sim(params: Vec<f64>, inputs: Vec<f64>, q0: Vec<f64>, u0: Vec<f64>, t_end: f64) -> Simulation {
    Simulation { params, inputs, q0, u0, t0: 0.0, t_end, samples: 2, method: Method::Rk4 { dt: 0.1 }, stabilization: Stabilization::None }
}

/// Dependent speeds from the velocity constraints (and q onto the configuration constraints).
fn consistent(model: &dyn Model, p: &[f64], w: &[f64], q: Vec<f64>, u: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
    let mut x: Vec<f64> = q.iter().chain(&u).copied().collect();
    kane_runtime::project(model, 0.0, &mut x, p, w);
    (x[..q.len()].to_vec(), x[q.len()..].to_vec())
}

fn scenarios() -> Result<Vec<Scenario>, Box<dyn std::error::Error>> {
    let mut out = Vec::new();
    // Sleigh, with its exact solution.
    let (m, inertia, a) = (1.5, 0.4, 0.3);
    let (th0, w0, v0): (f64, f64, f64) = (1.2, 2.0, 0.2);
    let t_end = 5.0;
    let j = inertia + m * a * a;
    let vmax = ((m * v0 * v0 + j * w0 * w0) / m).sqrt();
    let kappa = a * m * vmax / j;
    let exact = vmax * (kappa * t_end + (v0 / vmax).atanh()).tanh();
    out.push(Scenario {
        name: "sleigh",
        title: "Chaplygin sleigh: error in v(5 s) against wall time",
        model: Box::new(Partitioned::new(models::CHAPLYGIN_SLEIGH_PARTITIONS)?),
        sim: sim(vec![m, inertia, a], vec![], vec![0.0, 0.0, th0], vec![v0 * th0.cos(), w0, v0 * th0.sin()], t_end),
        exact: Some(Box::new(move |rec: &Record| {
            let (q, u) = (rec.q.last().expect("end"), rec.u.last().expect("end"));
            (u[0] * q[2].cos() + u[2] * q[2].sin() - exact).abs()
        })),
    });
    // Example 3 on its ellipse (the paper's parameters and start).
    let (a3, b3, c3, x03) = (1.0, 2.0, 1.0, 0.5);
    let th: f64 = 0.7;
    let (x, y) = (x03 + (c3 / a3 as f64).sqrt() * th.cos(), (c3 / b3 as f64).sqrt() * th.sin());
    let u1 = 0.3;
    out.push(Scenario {
        name: "paper_ex3",
        title: "Paper Example 3 (10 s): final-state error against wall time",
        model: Box::new(models::paper_ex3::Model),
        sim: sim(vec![1.0, 2.0, a3, b3, c3, x03], vec![], vec![x, y], vec![u1, -a3 * (x - x03) / (b3 * y) * u1], 10.0),
        exact: None,
    });
    // Double pendulum on a free cart.
    out.push(Scenario {
        name: "double_pendulum",
        title: "Double pendulum on a free cart (5 s): final-state error against wall time",
        model: Box::new(models::pendulum_cart_2::Model),
        sim: sim(vec![1.0, 0.5, 0.7, 1.0, 0.8, 9.81], vec![0.0], vec![0.0, -0.3, 0.9], vec![0.0, 0.5, -0.4], 5.0),
        exact: None,
    });
    // Four-bar through its toggle positions (partitioned).
    let fb = Partitioned::new(models::FOUR_BAR_PARTITIONS)?;
    let fb_p: Vec<f64> = fb.parameters().iter().map(|n| match *n { "la" => 1.0, "lb" => 2.2, "lc" => 1.8, "ln" => 2.5, "g" => 9.81, _ => 1.0 }).collect();
    let (q, u) = consistent(&fb, &fb_p, &[], vec![0.8, 0.3, 1.4], vec![2.0, 0.0, 0.0]);
    out.push(Scenario { name: "four_bar", title: "Four-bar (5 s, toggles): final-state error against wall time", model: Box::new(fb), sim: sim(fb_p, vec![], q, u, 5.0), exact: None });
    // The benchmark bicycle at 5 m/s after a lean-rate kick.
    let bike = models::whipple_bicycle::Model;
    let bp = kane_examples::bicycle::benchmark_parameters()?.to_vec();
    let mut u0 = vec![0.0; bike.nu()];
    u0[0] = 0.5;
    u0[2] = -5.0 / 0.3;
    let (q, u) = consistent(&bike, &bp, &[0.0; 3], vec![0.0; bike.nq()], u0);
    out.push(Scenario { name: "bicycle", title: "Benchmark bicycle at 5 m/s (3 s): final-state error against wall time", model: Box::new(bike), sim: sim(bp, vec![0.0; 3], q, u, 3.0), exact: None });
    Ok(out)
}

fn final_state(rec: &Record) -> Vec<f64> {
    rec.q.last().expect("end").iter().chain(rec.u.last().expect("end")).copied().collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let wanted: Vec<String> = std::env::args().skip(1).collect();
    let out = kane_examples::workspace_root().join("out/work-precision");
    std::fs::create_dir_all(&out)?;
    for sc in scenarios()? {
        if !wanted.is_empty() && !wanted.iter().any(|w| w == sc.name) {
            continue;
        }
        let reference = match &sc.exact {
            Some(_) => None,
            None => {
                let s = Simulation { method: Method::Dopri5 { rtol: 1e-14, atol: 1e-16 }, ..sc.sim.clone() };
                Some(final_state(&simulate(sc.model.as_ref(), &s, &|_, _| {})?))
            }
        };
        let error = |rec: &Record| -> f64 {
            match (&sc.exact, &reference) {
                (Some(f), _) => f(rec),
                (None, Some(r)) => final_state(rec).iter().zip(r).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max),
                (None, None) => unreachable!("a reference exists when there is no exact solution"),
            }
        };
        let mut methods: Vec<(String, Method)> = Vec::new();
        for dt in [0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001] {
            methods.push((format!("rk4 dt={dt}"), Method::Rk4 { dt }));
        }
        for k in 3..=12 {
            let tol = 10f64.powi(-k);
            methods.push((format!("dopri5 tol=1e-{k}"), Method::Dopri5 { rtol: tol, atol: tol }));
        }
        println!("\n### {}\n\n| method | error | rhs calls | wall time |\n|---|---|---|---|", sc.name);
        let mut rows = Vec::new();
        for (name, method) in methods {
            let s = Simulation { method, ..sc.sim.clone() };
            let mut best = f64::INFINITY;
            let mut rec = None;
            for _ in 0..5 {
                let t = Instant::now();
                match simulate(sc.model.as_ref(), &s, &|_, _| {}) {
                    Ok(r) => rec = Some(r),
                    Err(e) => {
                        // A coarse fixed step can leave the motion's domain (a toggle, NaN):
                        // reported, not plotted.
                        println!("| {name} | failed: {e} | | |");
                        break;
                    }
                }
                best = best.min(t.elapsed().as_secs_f64());
            }
            let Some(rec) = rec else { continue };
            let err = error(&rec).max(1e-17);
            println!("| {name} | {err:.2e} | {} | {:.1} µs |", rec.rhs_calls, best * 1e6);
            rows.push((name, err, rec.rhs_calls, best));
        }
        let json: Vec<_> = rows.iter().map(|(n, e, c, w)| serde_json::json!({"method": n, "error": e, "rhs_calls": c, "wall_seconds": w})).collect();
        std::fs::write(out.join(format!("{}.json", sc.name)), serde_json::to_string_pretty(&json)? + "\n")?;
        plot(&out.join(format!("{}.svg", sc.name)), sc.title, &rows)?;
    }
    Ok(())
}

fn plot(svg: &std::path::Path, title: &str, rows: &[(String, f64, usize, f64)]) -> Result<(), Box<dyn std::error::Error>> {
    let series: Vec<(&str, Vec<(f64, f64)>)> =
        ["rk4", "dopri5"].iter().map(|prefix| (*prefix, rows.iter().filter(|r| r.0.starts_with(prefix)).map(|r| (r.3, r.1.max(1e-17))).collect())).collect();
    kane_examples::plot::loglog(svg, title, "wall time [s]", "error", &series)
}
