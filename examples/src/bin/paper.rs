//! The paper end to end, on built-in defaults: derive Examples 1–3 and print their closed
//! forms (the named program of `ClosedForms`, also written as `<example>.md`); simulate
//! Example 3 with the compiled generated model (Figs. 3–5) and write plots; compare the
//! constraint force of Eq. 123 with the auxiliary-speed result of Eq. 139 along the
//! trajectory; report the drift of Eqs. 97 and 99.
//!
//! Usage: `cargo run --release -p kane-examples --bin paper [-- --out <dir>]` (default `out/paper`).

use kane_runtime::{Method, Simulation, models, simulate};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = match args.as_slice() {
        [flag, dir] if flag == "--out" => PathBuf::from(dir),
        [] => kane_examples::workspace_root().join("out/paper"),
        _ => return Err("usage: paper [--out <dir>]".into()),
    };
    std::fs::create_dir_all(&out)?;

    // 1. Derive and emit the three examples (this process runs Symbolica: its notice appears),
    //    then write their modules and pages as one batch.
    let mut files = Vec::new();
    for name in ["paper_ex1", "paper_ex2", "paper_ex3"] {
        let system = kane_sym::models::by_name(name).expect("the paper's examples are in the zoo")?;
        let options = kane_sym::generate::Options::default();
        let derived = kane_sym::generate::derive(&system, &options)?;
        let g = derived.emit(&options.codegen)?;
        let forms = derived.closed_forms();
        files.push((out.join(format!("{name}.rs")), g.source));
        files.push((out.join(format!("{name}.md")), forms.markdown()));
        println!("== {name}: derived in {:.1} ms, emitted in {:.1} ms", 1e3 * g.derive_seconds, 1e3 * g.emit_seconds);
        for line in forms.text().lines() {
            println!("   {line}");
        }
    }
    kane_sym::write::write_all(&files)?;

    // 2. Example 3 simulated with the compiled model (the paper does not print its numbers;
    //    these are representative: m = 1, K = 2, ellipse (x - 0.5)^2 + 2 y^2 = 1).
    let (m, k, a, b, c, x0): (f64, f64, f64, f64, f64, f64) = (1.0, 2.0, 1.0, 2.0, 1.0, 0.5);
    let th: f64 = 0.7;
    let (x, y) = (x0 + (c / a).sqrt() * th.cos(), (c / b).sqrt() * th.sin());
    let u1 = 0.3;
    let u2 = -a * (x - x0) / (b * y) * u1;
    let sim = Simulation {
        params: vec![m, k, a, b, c, x0],
        inputs: vec![],
        q0: vec![x, y],
        u0: vec![u1, u2],
        t0: 0.0,
        t_end: 10.0,
        samples: 1001,
        method: Method::Dopri5 { rtol: 1e-12, atol: 1e-14 },
        stabilization: kane_runtime::Stabilization::None,
    };
    let rec = simulate(models::by_name("paper_ex3").expect("compiled in"), &sim, &|_, _| {})?;
    let col = |rows: &[Vec<f64>], i: usize| rows.iter().map(|r| r[i]).collect::<Vec<_>>();
    kane_examples::plot::lines(
        &out.join("ex3_coordinates.svg"),
        "Example 3: generalized coordinates (Fig. 3)",
        &rec.t,
        &[("x", col(&rec.q, 0)), ("y", col(&rec.q, 1))],
    )?;
    kane_examples::plot::lines(
        &out.join("ex3_speeds.svg"),
        "Example 3: generalized speeds (Fig. 4)",
        &rec.t,
        &[("u1", col(&rec.u, 0)), ("u2", col(&rec.u, 1))],
    )?;
    kane_examples::plot::lines(
        &out.join("ex3_constraint_forces.svg"),
        "Example 3: constraint forces, Eq. 123 (Fig. 5)",
        &rec.t,
        &[("F1c", col(&rec.constraint_forces, 0)), ("F2c", col(&rec.constraint_forces, 1))],
    )?;

    // 3. Eq. 139 (auxiliary generalized speed along the normal), evaluated independently.
    let mut max_diff = 0.0f64;
    let mut max_force = 0.0f64;
    for (q, (u, fc)) in rec.q.iter().zip(rec.u.iter().zip(&rec.constraint_forces)) {
        let (x, y, u1, u2) = (q[0], q[1], u[0], u[1]);
        let xb = x - x0;
        let eps = a * xb / (b * y);
        let e1 = a * b * u1 * (-y * u1 + xb * u2) / (b * y).powi(2);
        let d = eps * eps + 1.0;
        let g = m * e1 + k * (eps * x + y);
        let (f1, f2) = (eps / d * g, g / d);
        max_diff = max_diff.max((f1 - fc[0]).abs()).max((f2 - fc[1]).abs());
        max_force = max_force.max(fc[0].abs()).max(fc[1].abs());
    }
    let drift_p = rec.residual_position.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
    let drift_v = rec.residual_velocity.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
    let report = format!(
        "Example 3 over t = 0..10 s, DOPRI5 rtol 1e-12, {} samples, {} right-hand-side calls\n\
         max |Eq.123 - Eq.139| along the trajectory: {max_diff:.3e} (largest force component {max_force:.3})\n\
         max |a (x-x0)^2 + b y^2 - c| (Eq. 97 drift): {drift_p:.3e}\n\
         max |u2 + eps u1| (Eq. 99 drift): {drift_v:.3e}\n\
         plots: {}\n",
        rec.t.len(),
        rec.rhs_calls,
        out.join("ex3_*.svg").display()
    );
    kane_sym::write::write_all(&[(out.join("ex3_report.txt"), &report)])?;
    print!("{report}");
    Ok(())
}
