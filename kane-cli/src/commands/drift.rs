//! Constraint drift and its remedies, side by side: long runs of the constrained scenarios
//! (Example 3, the four-bar through its toggles, the rolling disc, the sleigh) at DOPRI5 rtol
//! 1e-8, atol 1e-10, with no stabilization, projection after every step, and Baumgarte's
//! stabilization at two gains. Per run: the worst configuration and velocity residuals over
//! the samples, the worst relative energy error (where the model defines one:
//! Example 3's spring is not among the loads the energy covers), right-hand-side
//! calls, projections and the wall time (best of 3).
//!
//! `kane drift [t_end]` (default 100 s; in release: `cargo run --release -p kane-cli --
//! drift`); prints a markdown table and writes `drift.json` to `--out` (default `out/` in the
//! workspace). The runs' progress (done of 16, ETA) shows on stderr on a terminal.
//!
//! Exit codes ([`crate::exit`]): 0 success; 1 a run failed; 2 `t_end` is not a positive
//! number; 3 the table or `drift.json` could not be written (one line on stderr); 141 stdout
//! was closed (a broken pipe), quietly.

use crate::exit::{Failure, line};
use crate::scenarios::{Scenario, scenarios};
use kane_runtime::{Method, Record, Simulation, Stabilization, simulate};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// `kane drift`'s command line.
#[derive(clap::Args, Debug)]
#[command(after_help = super::after_help(&[
    "kane drift",
    "kane drift 10 --out /tmp/drift",
    "cargo run --release -p kane-cli -- drift",
]))]
pub struct Args {
    /// How long each run is (s).
    #[arg(value_name = "T_END", default_value_t = 100.0, value_parser = super::sim::positive, allow_negative_numbers = true)]
    t_end: f64,
    /// The directory `drift.json` is written to [default: out/ in the workspace].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// The scenarios compared.
const SCENARIOS: [&str; 4] = ["paper_ex3", "four_bar", "rolling_disc", "sleigh"];

fn worst(rows: &[Vec<f64>]) -> f64 {
    rows.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn energy_error(rec: &Record) -> f64 {
    if rec.energy.first().is_none_or(|e| e.is_empty()) {
        return f64::NAN;
    }
    let total: Vec<f64> = rec.energy.iter().map(|e| e.iter().sum()).collect();
    let Some(e0) = total.first() else { return f64::NAN };
    let scale = rec.energy[0].iter().fold(0.0f64, |m, x| m.max(x.abs())).max(e0.abs());
    total.iter().fold(0.0f64, |m, e| m.max((e - e0).abs())) / scale
}

/// The remedies compared, with their labels.
const REMEDIES: [(&str, Stabilization); 4] = [
    ("none", Stabilization::None),
    ("projection", Stabilization::Projection),
    ("baumgarte 10/s", Stabilization::Baumgarte { alpha: 10.0, beta: 10.0 }),
    ("baumgarte 40/s", Stabilization::Baumgarte { alpha: 40.0, beta: 40.0 }),
];

/// One scenario under one remedy to `t_end` (best of 3): its table row on `out`, its JSON.
fn row(
    sc: &Scenario,
    (label, stabilization): (&str, Stabilization),
    t_end: f64,
    out: &mut impl Write,
) -> Result<serde_json::Value, Failure> {
    let s = Simulation {
        t_end,
        samples: 1001,
        method: Method::Dopri5 { rtol: 1e-8, atol: 1e-10 },
        stabilization,
        ..sc.sim.clone()
    };
    let mut best = f64::INFINITY;
    let mut rec = None;
    for _ in 0..3 {
        let t = Instant::now();
        rec = Some(simulate(sc.model.as_ref(), &s, &|_, _| {})?);
        best = best.min(t.elapsed().as_secs_f64());
    }
    let rec = rec.expect("three runs");
    let (rp, rv, de) = (worst(&rec.residual_position), worst(&rec.residual_velocity), energy_error(&rec));
    let rp_s = if sc.model.n_position_constraints() == 0 { "—".to_string() } else { format!("{rp:.1e}") };
    let de_s = if sc.model.has_energy() { format!("{de:.1e}") } else { "—".to_string() };
    line(
        out,
        format_args!(
            "| {} | {label} | {rp_s} | {rv:.1e} | {de_s} | {} | {} | {:.2} ms |",
            sc.name,
            rec.rhs_calls,
            rec.projections,
            best * 1e3
        ),
    )?;
    Ok(
        serde_json::json!({"scenario": sc.name, "t_end": t_end, "remedy": label, "worst_position_residual": rp, "worst_velocity_residual": rv,
        "worst_relative_energy_error": if de.is_nan() { serde_json::Value::Null } else { serde_json::json!(de) }, "rhs_calls": rec.rhs_calls, "projections": rec.projections, "wall_seconds": best}),
    )
}

/// Run `kane drift`: every scenario under every remedy, the table on stdout, the JSON file.
pub fn run(a: Args, quiet: bool) -> Result<(), Failure> {
    let t_end = a.t_end;
    let mut out = std::io::stdout().lock();
    line(
        &mut out,
        format_args!(
            "| scenario ({t_end} s) | remedy | worst position residual | worst velocity residual | worst relative energy error | rhs calls | projections | wall time |"
        ),
    )?;
    line(&mut out, format_args!("|---|---|---|---|---|---|---|---|"))?;
    let bar = crate::progress::bar(quiet, "kane drift", (SCENARIOS.len() * REMEDIES.len()) as u64);
    let mut json = Vec::new();
    for sc in scenarios()? {
        if SCENARIOS.contains(&sc.name) {
            for remedy in REMEDIES {
                bar.set_message(format!("{}: {}", sc.name, remedy.0));
                json.push(row(&sc, remedy, t_end, &mut out)?);
                bar.inc(1);
            }
        }
    }
    let dir = a.out.unwrap_or_else(|| crate::workspace_root().join("out"));
    std::fs::create_dir_all(&dir).map_err(|e| Failure::output_to(&dir, &e))?;
    let path = dir.join("drift.json");
    let text = serde_json::to_string_pretty(&json).map_err(|e| e.to_string())? + "\n";
    std::fs::write(&path, text).map_err(|e| Failure::output_to(&path, &e))
}
