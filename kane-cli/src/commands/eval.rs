//! `kane eval <model>`: evaluate compiled generated code on JSON cases from stdin.
//!
//! - `kane eval --list`: model names;
//! - `kane eval <model> --describe`: the names it expects and returns;
//! - `kane eval <model> --time <iterations>`: ns per call of `u'` over the cases, round-robin
//!   (the calls made show on a terminal's stderr).
//!
//! Errors go to stderr as one line with a non-zero exit and nothing on stdout ([`crate::exit`]).
//! This subcommand never runs Symbolica: it only calls the models compiled into kane-zoo.

use crate::eval::{describe, evaluate, parse_cases};
use crate::exit::Failure;
use indicatif::ProgressBar;
use kane_runtime::Model;
use serde_json::{Value, json};
use std::time::Instant;

/// `kane eval`'s command line.
#[derive(clap::Args, Debug)]
#[command(after_help = super::after_help(&[
    "kane eval --list",
    "kane eval paper_ex3 --describe",
    r#"echo '{"cases":[{"t":0,"q":{"x":1.2,"y":0.5},"u":{"u1":0.3},"params":{"m":1,"K":2,"a":1,"b":2,"c":1,"x0":0.5}}]}' | kane eval paper_ex3"#,
    "kane eval paper_ex3 --time 1000000 < cases.json",
]))]
pub struct Args {
    /// A model compiled into kane-zoo (--list lists them).
    #[arg(value_name = "MODEL", required_unless_present = "list")]
    model: Option<String>,
    /// List the compiled models' names.
    #[arg(long, conflicts_with_all = ["model", "describe", "time"])]
    list: bool,
    /// Print the names the model expects and returns, as JSON.
    #[arg(long, conflicts_with = "time")]
    describe: bool,
    /// Time u' over the cases: ns per call over this many calls.
    #[arg(long, value_name = "ITERATIONS")]
    time: Option<String>,
}

/// The compiled model `name`; an unknown name is a usage error that lists the known ones.
fn model(name: &str) -> Result<&'static dyn Model, Failure> {
    kane_zoo::by_name(name).ok_or_else(|| {
        let names: Vec<&str> = kane_zoo::ALL.iter().map(|m| m.name()).collect();
        Failure::usage(format!("unknown model `{name}`; known: {}", names.join(", ")))
    })
}

fn read_stdin() -> Result<Value, String> {
    let s = crate::input::stdin()?;
    serde_json::from_str(&s).map_err(|e| format!("malformed JSON on stdin: {e}"))
}

/// The most iterations `--time` runs (a billion: minutes at the slowest model's `u'`).
const MAX_ITERATIONS: u64 = 1_000_000_000;

/// Calls between updates of `--time`'s progress bar (a bar update is far below 1 % of them).
const CHUNK: u64 = 1 << 16;

/// `--time`: ns per call of `u'` over the cases from stdin, after a warm-up; the calls made
/// show on a progress bar on a terminal's stderr.
fn time(iters: &str, name: &str, quiet: bool) -> Result<String, Failure> {
    let iters: u64 = iters
        .parse()
        .map_err(|_| Failure::usage(format!("--time needs a positive whole number of iterations, got `{iters}`")))?;
    if iters == 0 || iters > MAX_ITERATIONS {
        return Err(Failure::usage(format!("--time runs 1 to {MAX_ITERATIONS} iterations, not {iters}")));
    }
    let m = model(name)?;
    let cases = parse_cases(m, &read_stdin()?)?;
    if cases.is_empty() {
        return Err("--time needs at least one case".into());
    }
    let mut out = vec![0.0; m.nu()];
    for c in &cases {
        m.u_dot(c.t, &c.q, &c.u, &c.p, &c.w, &mut out).map_err(|e| e.to_string())?;
    }
    let warm = (iters / 10).max(1000);
    let bar = crate::progress::bar(quiet, "kane eval", warm + iters);
    bar.set_message("warming up");
    calls(m, &cases, 0..warm, &mut out, &bar);
    bar.set_message("timing u'");
    let t0 = Instant::now();
    calls(m, &cases, 0..iters, &mut out, &bar);
    let ns = t0.elapsed().as_nanos() as f64 / iters as f64;
    Ok(json!({"ns_per_call": ns, "iterations": iters}).to_string() + "\n")
}

/// Call `u'` of `m` for each `i` in `range` on case `i` (round-robin), advancing `bar` after
/// every [`CHUNK`] calls (outside the loop that is timed).
fn calls(m: &dyn Model, cases: &[crate::eval::Case], range: std::ops::Range<u64>, out: &mut [f64], bar: &ProgressBar) {
    for start in range.clone().step_by(CHUNK as usize) {
        let end = (start + CHUNK).min(range.end);
        for i in start..end {
            let c = &cases[(i as usize) % cases.len()];
            let _ = m.u_dot(
                std::hint::black_box(c.t),
                std::hint::black_box(&c.q),
                std::hint::black_box(&c.u),
                &c.p,
                &c.w,
                out,
            );
            std::hint::black_box(&*out);
        }
        bar.inc(end - start);
    }
}

/// Evaluate every case from stdin on the model `name`.
fn cases(name: &str) -> Result<String, Failure> {
    let m = model(name)?;
    let cases = parse_cases(m, &read_stdin()?)?;
    let mut out = Vec::new();
    out.try_reserve_exact(cases.len()).map_err(|e| format!("{} cases: {e}", cases.len()))?;
    for (i, c) in cases.iter().enumerate() {
        out.push(evaluate(m, c).map_err(|e| format!("case {i}: {e}"))?);
    }
    Ok(json!({ "cases": out }).to_string() + "\n")
}

/// Run `kane eval`: the JSON for stdout.
pub fn run(a: Args, quiet: bool) -> Result<(), Failure> {
    let text = match (&a.model, a.list, a.describe, &a.time) {
        (_, true, _, _) => Ok(kane_zoo::ALL.iter().map(|m| m.name().to_string() + "\n").collect()),
        (Some(name), _, true, _) => Ok(serde_json::to_string_pretty(&describe(model(name)?)).expect("json") + "\n"),
        (Some(name), _, _, Some(iters)) => time(iters, name, quiet),
        (Some(name), ..) => cases(name),
        (None, ..) => Err(Failure::usage("give a model (kane eval --list lists them)")),
    }?;
    crate::exit::to_stdout(|w| w.write_all(text.as_bytes()))
}
