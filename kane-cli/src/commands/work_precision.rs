//! Work against precision: for each scenario, every integrator kane-runtime offers (RK4 over a
//! range of steps, DOPRI5 over tolerances 1e-3 .. 1e-12) runs to a fixed end time; the error
//! at the end is measured against a reference and plotted against wall time (best of 5),
//! log-log, one curve per method.
//!
//! - `sleigh`: the Chaplygin sleigh through theta = 90° (partitioned model), against the
//!   closed-form forward speed v(t) = V tanh(kappa t + atanh(v0 / V)).
//! - `paper_ex3`, `double_pendulum` (`pendulum_cart_2` with the cart free), `four_bar`
//!   (partitioned, through its toggle positions), `rolling_disc`: against an independent
//!   formulation of the same model (`tests/reference/`: the paper's closed form, d'Alembert,
//!   Lagrange multipliers, Newton-Euler) integrated in decimal arithmetic by
//!   `tests/reference/trajectory.py` (Gragg-Bulirsch-Stoer, order 16, local tolerance 1e-22,
//!   Example 3 1e-30), which also estimates its own error. Error: the largest absolute difference over the
//!   final q and u.
//! - `bicycle` (the benchmark bicycle at 5 m/s after a lean-rate kick): no independent
//!   formulation, so against DOPRI5 at rtol 1e-14, atol 1e-16 in f64; errors below ~1e-12
//!   are not resolved there.
//!
//! Writes `<dir>/<scenario>.json` and `.svg` (`--out`, default `out/work-precision` in the
//! workspace); prints markdown tables. `kane work-precision [scenario ...]` (in release:
//! `cargo run --release -p kane-cli -- work-precision`). The sweep's progress (runs done of
//! the runs asked for, ETA) shows on stderr on a terminal.
//!
//! Exit codes ([`crate::exit`]): 0 success; 1 a scenario or its reference failed; 2 an
//! unknown scenario; 3 the tables, a JSON file or a plot could not be written (one line on
//! stderr); 141 stdout was closed (a broken pipe), quietly.

use crate::exit::{Failure, line};
use crate::scenarios::{Scenario, decimal_reference, scenarios};
use kane_runtime::{Method, Record, Simulation, simulate};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// The scenarios' names, as `kane work-precision` takes them.
pub const SCENARIOS: [&str; 6] = ["sleigh", "paper_ex3", "double_pendulum", "four_bar", "rolling_disc", "bicycle"];

/// `kane work-precision`'s command line.
#[derive(clap::Args, Debug)]
#[command(after_help = super::after_help(&[
    "kane work-precision",
    "kane work-precision sleigh four_bar --out /tmp/wp",
    "cargo run --release -p kane-cli -- work-precision",
]))]
pub struct Args {
    /// The scenarios to run (all by default).
    #[arg(value_name = "SCENARIO", value_parser = clap::builder::PossibleValuesParser::new(SCENARIOS))]
    scenarios: Vec<String>,
    /// The directory the JSON tables and SVG plots are written to [default: out/work-precision in the workspace].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

fn final_state(rec: &Record) -> Vec<f64> {
    rec.q.last().expect("end").iter().chain(rec.u.last().expect("end")).copied().collect()
}

/// The reference of `sc`, announced on `out`: `None` when it has an exact solution, else the
/// independent formulation integrated in decimal arithmetic, else (the bicycle) kane's own
/// tightest f64 run.
fn reference(sc: &Scenario, out: &mut impl Write) -> Result<Option<Vec<f64>>, Failure> {
    let tightest = || -> Result<Vec<f64>, Failure> {
        let s = Simulation { method: Method::Dopri5 { rtol: 1e-14, atol: 1e-16 }, ..sc.sim.clone() };
        Ok(final_state(&simulate(sc.model.as_ref(), &s, &|_, _| {})?))
    };
    match (&sc.exact, sc.independent) {
        (Some(_), _) => {
            line(out, format_args!("\nreference of {}: its exact solution", sc.name))?;
            Ok(None)
        }
        (None, Some(_)) => {
            let r = decimal_reference(sc)?;
            let f64_error = tightest()?.iter().zip(&r.state).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            line(
                out,
                format_args!(
                    "\nreference of {}: {}; estimated error {:.1e}; DOPRI5 at rtol 1e-14 in f64 is {f64_error:.1e} from it",
                    sc.name, r.how, r.error_estimate
                ),
            )?;
            Ok(Some(r.state))
        }
        (None, None) => {
            line(
                out,
                format_args!(
                    "\nreference of {}: DOPRI5 at rtol 1e-14, atol 1e-16 in f64 (no independent formulation)",
                    sc.name
                ),
            )?;
            Ok(Some(tightest()?))
        }
    }
}

/// Every method compared: RK4 over a range of steps, DOPRI5 over tolerances.
fn methods() -> Vec<(String, Method)> {
    let mut methods: Vec<(String, Method)> = Vec::new();
    for dt in [0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001] {
        methods.push((format!("rk4 dt={dt}"), Method::Rk4 { dt }));
    }
    for k in 3..=12 {
        let tol = 10f64.powi(-k);
        methods.push((format!("dopri5 tol=1e-{k}"), Method::Dopri5 { rtol: tol, atol: tol }));
    }
    methods
}

/// One scenario's table on `out`, its JSON and its plot in `dir`.
fn scenario(
    sc: &Scenario,
    dir: &std::path::Path,
    out: &mut impl Write,
    bar: &crate::progress::Bar,
) -> Result<(), Failure> {
    bar.set_message(format!("{}: reference", sc.name));
    let reference = reference(sc, out)?;
    let error = |rec: &Record| -> f64 {
        match (&sc.exact, &reference) {
            (Some(f), _) => f(rec),
            (None, Some(r)) => final_state(rec).iter().zip(r).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max),
            (None, None) => unreachable!("a reference exists when there is no exact solution"),
        }
    };
    line(out, format_args!("\n### {}\n\n| method | error | rhs calls | wall time |\n|---|---|---|---|", sc.name))?;
    let mut rows = Vec::new();
    for (name, method) in methods() {
        bar.set_message(format!("{}: {name}", sc.name));
        bar.inc(1);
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
                    line(out, format_args!("| {name} | failed: {e} | | |"))?;
                    break;
                }
            }
            best = best.min(t.elapsed().as_secs_f64());
        }
        let Some(rec) = rec else { continue };
        let err = error(&rec).max(1e-17);
        line(out, format_args!("| {name} | {err:.2e} | {} | {:.1} µs |", rec.rhs_calls, best * 1e6))?;
        rows.push((name, err, rec.rhs_calls, best));
    }
    let json: Vec<_> = rows
        .iter()
        .map(|(n, e, c, w)| serde_json::json!({"method": n, "error": e, "rhs_calls": c, "wall_seconds": w}))
        .collect();
    let path = dir.join(format!("{}.json", sc.name));
    let text = serde_json::to_string_pretty(&json).map_err(|e| e.to_string())? + "\n";
    std::fs::write(&path, text).map_err(|e| Failure::output_to(&path, &e))?;
    let svg = dir.join(format!("{}.svg", sc.name));
    plot(&svg, sc.title, &rows).map_err(|e| Failure::output_to(&svg, &std::io::Error::other(e.to_string())))
}

/// Run `kane work-precision`: the scenarios asked for, their progress on stderr.
pub fn run(a: Args, quiet: bool) -> Result<(), Failure> {
    let dir = a.out.unwrap_or_else(|| crate::workspace_root().join("out/work-precision"));
    std::fs::create_dir_all(&dir).map_err(|e| Failure::output_to(&dir, &e))?;
    let chosen: Vec<Scenario> = scenarios()?
        .into_iter()
        .filter(|sc| a.scenarios.is_empty() || a.scenarios.iter().any(|w| w == sc.name))
        .collect();
    let bar = crate::progress::bar(quiet, "kane work-precision", (chosen.len() * methods().len()) as u64);
    let mut out = std::io::stdout().lock();
    for sc in &chosen {
        scenario(sc, &dir, &mut out, &bar)?;
    }
    Ok(())
}

fn plot(
    svg: &std::path::Path,
    title: &str,
    rows: &[(String, f64, usize, f64)],
) -> Result<(), Box<dyn std::error::Error>> {
    let series: Vec<(&str, Vec<(f64, f64)>)> = ["rk4", "dopri5"]
        .iter()
        .map(|prefix| {
            (*prefix, rows.iter().filter(|r| r.0.starts_with(prefix)).map(|r| (r.3, r.1.max(1e-17))).collect())
        })
        .collect();
    crate::plot::loglog(svg, title, "wall time [s]", "error", &series)
}
