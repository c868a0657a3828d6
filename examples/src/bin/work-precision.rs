//! Work against precision on the Chaplygin sleigh, whose forward speed has a closed form:
//! v(t) = V tanh(kappa t + atanh(v0 / V)). Each method runs 0..5 s through theta = 90° (the
//! partitioned model switches there); the error is |v(t_end) - exact| and the cost the wall
//! time (best of 5) and the right-hand-side calls. Writes `out/work-precision/sleigh.json` and
//! `sleigh.svg` and prints a markdown table.
//!
//! `cargo run --release -p kane-examples --bin work-precision`

use kane_runtime::{Method, Partitioned, Simulation, models, simulate};
use plotters::prelude::*;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = kane_examples::workspace_root().join("out/work-precision");
    std::fs::create_dir_all(&out)?;
    let model = Partitioned::new(models::CHAPLYGIN_SLEIGH_PARTITIONS)?;
    let (m, inertia, a) = (1.5, 0.4, 0.3);
    let (th0, w0, v0): (f64, f64, f64) = (1.2, 2.0, 0.2);
    let t_end = 5.0;
    let j = inertia + m * a * a;
    let vmax = ((m * v0 * v0 + j * w0 * w0) / m).sqrt();
    let kappa = a * m * vmax / j;
    let exact = vmax * (kappa * t_end + (v0 / vmax).atanh()).tanh();
    let mut methods: Vec<(String, Method)> = Vec::new();
    for dt in [0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001] {
        methods.push((format!("rk4 dt={dt}"), Method::Rk4 { dt }));
    }
    for k in 3..=12 {
        let tol = 10f64.powi(-k);
        methods.push((format!("dopri5 tol=1e-{k}"), Method::Dopri5 { rtol: tol, atol: tol }));
    }
    println!("| method | error in v(5 s) | rhs calls | wall time |\n|---|---|---|---|");
    let mut rows = Vec::new();
    for (name, method) in methods {
        let sim = Simulation {
            params: vec![m, inertia, a],
            inputs: vec![],
            q0: vec![0.0, 0.0, th0],
            u0: vec![v0 * th0.cos(), w0, v0 * th0.sin()],
            t0: 0.0,
            t_end,
            samples: 2,
            method,
        stabilization: kane_runtime::Stabilization::None,
        };
        let mut best = f64::INFINITY;
        let mut rec = None;
        for _ in 0..5 {
            let t = Instant::now();
            let r = simulate(&model, &sim, &|_, _| {})?;
            best = best.min(t.elapsed().as_secs_f64());
            rec = Some(r);
        }
        let rec = rec.expect("ran");
        let (q, u) = (rec.q.last().expect("end"), rec.u.last().expect("end"));
        let v = u[0] * q[2].cos() + u[2] * q[2].sin();
        let err = (v - exact).abs().max(1e-17);
        println!("| {name} | {err:.2e} | {} | {:.1} µs |", rec.rhs_calls, best * 1e6);
        rows.push((name, err, rec.rhs_calls, best));
    }
    let json: Vec<_> = rows.iter().map(|(n, e, c, w)| serde_json::json!({"method": n, "error": e, "rhs_calls": c, "wall_seconds": w})).collect();
    std::fs::write(out.join("sleigh.json"), serde_json::to_string_pretty(&json)? + "\n")?;

    let svg = out.join("sleigh.svg");
    let root = SVGBackend::new(&svg, (800, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let (wmin, wmax) = rows.iter().fold((f64::INFINITY, 0.0f64), |(a, b), r| (a.min(r.3), b.max(r.3)));
    let mut chart = ChartBuilder::on(&root)
        .caption("Chaplygin sleigh: error in v(5 s) against wall time", ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((wmin * 0.5..wmax * 2.0).log_scale(), (1e-17f64..1.0).log_scale())?;
    chart.configure_mesh().x_desc("wall time [s]").y_desc("|v - v_exact|").draw()?;
    for (prefix, color) in [("rk4", RED), ("dopri5", BLUE)] {
        let pts: Vec<(f64, f64)> = rows.iter().filter(|r| r.0.starts_with(prefix)).map(|r| (r.3, r.1)).collect();
        chart.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?.label(prefix).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, color.filled())))?;
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}
