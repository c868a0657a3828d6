//! The paper end to end, on built-in defaults: derive Examples 1–3 and print their closed
//! forms (the named program of `ClosedForms`, also written as `<example>.md`); simulate
//! Example 3 with the compiled generated model (Figs. 3–5) and write plots; compare the
//! constraint force of Eq. 123 with the auxiliary-speed result of Eq. 139 along the
//! trajectory; report the drift of Eqs. 97 and 99.
//!
//! Usage: `kane paper [--out <dir>]` (default `out/paper` in the workspace); the README's
//! main job is `cargo run -p kane-cli -- paper` (or the alias, `cargo run -p kane-examples
//! --bin paper`). The derivations' stages show on stderr on a terminal.

use crate::exit::Failure;
#[cfg(feature = "cas")]
use kane_runtime::{Method, Record, Simulation, simulate};
#[cfg(feature = "cas")]
use kane_zoo as models;
#[cfg(feature = "cas")]
use std::path::Path;
use std::path::PathBuf;

/// `kane paper`'s command line.
#[derive(clap::Args, Debug)]
#[command(after_help = super::after_help(&[
    "kane paper",
    "kane paper --out /tmp/paper",
    "cargo run -p kane-cli -- paper",
]))]
pub struct Args {
    /// The directory the modules, pages, plots and report are written to [default: out/paper in the workspace].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// Without the CAS there are no examples to derive: refused before anything is written.
#[cfg(not(feature = "cas"))]
pub fn run(_: Args, _: bool) -> Result<(), Failure> {
    Err(Failure::usage(super::derive::without_cas("`kane paper` (it derives the paper's examples)")))
}

/// Run `kane paper`: derive, simulate, compare, report.
#[cfg(feature = "cas")]
pub fn run(a: Args, quiet: bool) -> Result<(), Failure> {
    let out = a.out.unwrap_or_else(|| crate::workspace_root().join("out/paper"));
    std::fs::create_dir_all(&out).map_err(|e| Failure::output_to(&out, &e))?;
    derive_examples(&out, quiet)?;
    let rec = simulate_ex3(&out)?;
    let report = compare(&rec, &out);
    kane_sym::write::write_all(&[(out.join("ex3_report.txt"), &report)]).map_err(|e| e.to_string())?;
    crate::exit::to_stdout(|w| w.write_all(report.as_bytes()))
}

/// Step 1: derive and emit the three examples (this process runs Symbolica: its notice appears),
/// then write their modules and pages as one batch.
#[cfg(feature = "cas")]
fn derive_examples(out: &Path, quiet: bool) -> Result<(), Failure> {
    let bar = crate::progress::spinner(quiet, "kane paper");
    let mut files = Vec::new();
    let mut text = String::new();
    for name in ["paper_ex1", "paper_ex2", "paper_ex3"] {
        let system =
            kane_sym::models::by_name(name).expect("the paper's examples are in the zoo").map_err(|e| e.to_string())?;
        let options = kane_sym::generate::Options {
            progress: crate::progress::Stages::progress(&bar, name),
            ..kane_sym::generate::Options::default()
        };
        let derived = kane_sym::generate::derive(&system, &options).map_err(|e| e.to_string())?;
        let g = derived.emit(&options.codegen).map_err(|e| e.to_string())?;
        let forms = derived.closed_forms();
        files.push((out.join(format!("{name}.rs")), g.source));
        files.push((out.join(format!("{name}.md")), forms.markdown()));
        text += &format!(
            "== {name}: derived in {:.1} ms, emitted in {:.1} ms\n",
            1e3 * g.derive_seconds,
            1e3 * g.emit_seconds
        );
        for line in forms.text().lines() {
            text += &format!("   {line}\n");
        }
    }
    drop(bar);
    kane_sym::write::write_all(&files).map_err(|e| e.to_string())?;
    crate::exit::to_stdout(|w| w.write_all(text.as_bytes()))
}

/// Example 3's parameters `m, K, a, b, c, x0`.
#[cfg(feature = "cas")]
const EX3_PARAMETERS: [f64; 6] = [1.0, 2.0, 1.0, 2.0, 1.0, 0.5];

/// Step 2: Example 3 simulated with the compiled model (the paper does not print its numbers;
/// these are representative: m = 1, K = 2, ellipse (x - 0.5)^2 + 2 y^2 = 1), and its plots.
#[cfg(feature = "cas")]
fn simulate_ex3(out: &Path) -> Result<Record, Failure> {
    let [m, k, a, b, c, x0] = EX3_PARAMETERS;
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
    plots(&rec, out).map_err(|e| Failure::output_to(out, &std::io::Error::other(e.to_string())))?;
    Ok(rec)
}

/// A figure: its file, its title, the record's rows it plots and the two columns' names.
#[cfg(feature = "cas")]
type Figure<'a> = (&'a str, &'a str, &'a [Vec<f64>], [&'a str; 2]);

/// Figs. 3-5 of Example 3's run `rec`, in `out`.
#[cfg(feature = "cas")]
fn plots(rec: &Record, out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let figures: [Figure; 3] = [
        ("ex3_coordinates.svg", "generalized coordinates (Fig. 3)", &rec.q, ["x", "y"]),
        ("ex3_speeds.svg", "generalized speeds (Fig. 4)", &rec.u, ["u1", "u2"]),
        ("ex3_constraint_forces.svg", "constraint forces, Eq. 123 (Fig. 5)", &rec.constraint_forces, ["F1c", "F2c"]),
    ];
    for (file, title, rows, names) in figures {
        let series: Vec<(&str, Vec<f64>)> =
            names.iter().enumerate().map(|(i, n)| (*n, rows.iter().map(|r| r[i]).collect())).collect();
        crate::plot::lines(&out.join(file), &format!("Example 3: {title}"), &rec.t, &series)?;
    }
    Ok(())
}

/// Step 3: Eq. 139 (auxiliary generalized speed along the normal), evaluated independently along
/// the run `rec`, against Eq. 123's forces; the drift of Eqs. 97 and 99: the report.
#[cfg(feature = "cas")]
fn compare(rec: &Record, out: &Path) -> String {
    let [m, k, a, b, _, x0] = EX3_PARAMETERS;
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
    format!(
        "Example 3 over t = 0..10 s, DOPRI5 rtol 1e-12, {} samples, {} right-hand-side calls\n\
         max |Eq.123 - Eq.139| along the trajectory: {max_diff:.3e} (largest force component {max_force:.3})\n\
         max |a (x-x0)^2 + b y^2 - c| (Eq. 97 drift): {drift_p:.3e}\n\
         max |u2 + eps u1| (Eq. 99 drift): {drift_v:.3e}\n\
         plots: {}\n",
        rec.t.len(),
        rec.rhs_calls,
        out.join("ex3_*.svg").display()
    )
}
