//! `kane-eval <model>`: evaluate compiled generated code on JSON cases from stdin.
//!
//! - `kane-eval --list`: model names;
//! - `kane-eval --describe <model>`: the names it expects and returns;
//! - `kane-eval --time <iterations> <model>`: ns per call of `u'` over the cases, round-robin;
//! - `kane-eval --help`: this usage and the exit codes.
//!
//! Errors go to stderr as one line with a non-zero exit and nothing on stdout. Exit codes
//! (`kane_examples::exit`): 0 success; 1 the input was refused or the model failed; 2 usage;
//! 3 writing the output failed (a full disk, `/dev/full`), reported as one line; 141 stdout
//! was closed before the output was written (a pipe whose reader exited), quietly. This binary
//! never runs Symbolica: it only calls the models compiled into kane-runtime.

use kane_examples::eval::{describe, evaluate, parse_cases};
use kane_examples::exit::{self, CODES_HELP, Failure};
use kane_runtime::Model;
use serde_json::{Value, json};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str =
    "usage: kane-eval <model> < cases.json | --list | --describe <model> | --time <iterations> <model> | --help";

/// The compiled model `name`; an unknown name is a usage error that lists the known ones.
fn model(name: &str) -> Result<&'static dyn Model, Failure> {
    kane_runtime::models::by_name(name).ok_or_else(|| {
        let names: Vec<&str> = kane_runtime::models::ALL.iter().map(|m| m.name()).collect();
        Failure::usage(format!("unknown model `{name}`; known: {}", names.join(", ")))
    })
}

fn read_stdin() -> Result<Value, String> {
    let s = kane_examples::input::stdin()?;
    serde_json::from_str(&s).map_err(|e| format!("malformed JSON on stdin: {e}"))
}

/// The most iterations `--time` runs (a billion: minutes at the slowest model's `u'`).
const MAX_ITERATIONS: u64 = 1_000_000_000;

/// `--time`: ns per call of `u'` over the cases from stdin, after a warm-up.
fn time(iters: &str, name: &str) -> Result<String, Failure> {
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
    for i in 0..warm {
        let c = &cases[(i as usize) % cases.len()];
        let _ = m.u_dot(std::hint::black_box(c.t), std::hint::black_box(&c.q), &c.u, &c.p, &c.w, &mut out);
    }
    let t0 = Instant::now();
    for i in 0..iters {
        let c = &cases[(i as usize) % cases.len()];
        let _ = m.u_dot(
            std::hint::black_box(c.t),
            std::hint::black_box(&c.q),
            std::hint::black_box(&c.u),
            &c.p,
            &c.w,
            &mut out,
        );
        std::hint::black_box(&out);
    }
    let ns = t0.elapsed().as_nanos() as f64 / iters as f64;
    Ok(json!({"ns_per_call": ns, "iterations": iters}).to_string() + "\n")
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

fn run() -> Result<String, Failure> {
    let args = kane_examples::input::args().map_err(Failure::usage)?;
    match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["--help" | "-h"] => Ok(format!("{USAGE}\n{CODES_HELP}\n")),
        ["--list"] => Ok(kane_runtime::models::ALL.iter().map(|m| m.name().to_string() + "\n").collect()),
        ["--describe", name] => Ok(serde_json::to_string_pretty(&describe(model(name)?)).expect("json") + "\n"),
        ["--time", iters, name] => time(iters, name),
        [name] if !name.starts_with('-') => cases(name),
        _ => Err(Failure::usage(USAGE)),
    }
}

fn main() -> ExitCode {
    exit::print("kane-eval", run())
}
