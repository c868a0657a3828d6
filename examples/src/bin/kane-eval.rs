//! `kane-eval <model>`: evaluate compiled generated code on JSON cases from stdin.
//!
//! - `kane-eval --list`: model names;
//! - `kane-eval --describe <model>`: the names it expects and returns;
//! - `kane-eval --time <iterations> <model>`: ns per call of `u'` over the cases, round-robin.
//!
//! Errors go to stderr with a non-zero exit and nothing on stdout. This binary never runs
//! Symbolica: it only calls the models compiled into kane-runtime.

use kane_examples::eval::{describe, evaluate, parse_cases};
use kane_runtime::Model;
use serde_json::{Value, json};
use std::io::Read;
use std::process::ExitCode;
use std::time::Instant;

fn model(name: &str) -> Result<&'static dyn Model, String> {
    kane_runtime::models::by_name(name).ok_or_else(|| {
        let names: Vec<&str> = kane_runtime::models::ALL.iter().map(|m| m.name()).collect();
        format!("unknown model `{name}`; known: {}", names.join(", "))
    })
}

fn read_stdin() -> Result<Value, String> {
    let mut s = String::new();
    std::io::stdin().read_to_string(&mut s).map_err(|e| format!("reading stdin: {e}"))?;
    serde_json::from_str(&s).map_err(|e| format!("malformed JSON on stdin: {e}"))
}

fn run() -> Result<String, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: kane-eval <model> < cases.json | --list | --describe <model> | --time <iterations> <model>";
    match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["--list"] => Ok(kane_runtime::models::ALL.iter().map(|m| m.name().to_string() + "\n").collect()),
        ["--describe", name] => Ok(serde_json::to_string_pretty(&describe(model(name)?)).expect("json") + "\n"),
        ["--time", iters, name] => {
            let iters: u64 = iters
                .parse()
                .map_err(|_| format!("--time needs a positive whole number of iterations, got `{iters}`"))?;
            if iters == 0 {
                return Err("--time needs at least one iteration".into());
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
        [name] if !name.starts_with('-') => {
            let m = model(name)?;
            let cases = parse_cases(m, &read_stdin()?)?;
            let mut out = Vec::with_capacity(cases.len());
            for (i, c) in cases.iter().enumerate() {
                out.push(evaluate(m, c).map_err(|e| format!("case {i}: {e}"))?);
            }
            Ok(json!({ "cases": out }).to_string() + "\n")
        }
        _ => Err(usage.into()),
    }
}

fn main() -> ExitCode {
    kane_examples::exit_with("kane-eval", run())
}
