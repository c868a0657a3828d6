//! `kane-derive <model> --out <dir> --report <file>`: derive a zoo model, write its generated
//! module to `<dir>/<model>.rs` and a JSON report (timings, operation counts) to `<file>`.
//! `kane-derive --refresh` regenerates the models committed in kane-runtime and the
//! benchmark-only variants in `examples/benches/models`.
//!
//! Nothing goes to stdout: Symbolica prints its licence notice there, so machine-readable
//! output is written to files.

use kane_sym::generate::{Options, derive_and_emit, write_atomic};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

fn usage() -> String {
    format!(
        "usage: kane-derive <model> --out <dir> [--report <file>]\n       kane-derive --refresh\nmodels: {}",
        kane_sym::models::NAMES.join(", ")
    )
}

fn run() -> Result<(), String> {
    let t0 = Instant::now();
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--refresh") {
        let dir = kane_examples::workspace_root().join(kane_examples::COMMITTED_DIR);
        let bench = kane_examples::workspace_root().join(kane_sym::generate::BENCH_MODELS_DIR);
        let mut changed = kane_sym::generate::refresh_runtime_models(&dir).map_err(|e| e.to_string())?;
        changed.extend(kane_sym::generate::refresh_bench_models(&bench).map_err(|e| e.to_string())?);
        for p in changed {
            eprintln!("refreshed {}", p.display());
        }
        return Ok(());
    }
    let (mut model, mut out, mut report) = (None, None, None);
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = Some(PathBuf::from(it.next().ok_or("--out needs a directory")?)),
            "--report" => report = Some(PathBuf::from(it.next().ok_or("--report needs a file")?)),
            "-h" | "--help" => return Err(usage()),
            s if s.starts_with('-') => return Err(format!("unknown option `{s}`\n{}", usage())),
            s if model.is_none() => model = Some(s.to_string()),
            s => return Err(format!("unexpected argument `{s}`\n{}", usage())),
        }
    }
    let model = model.ok_or_else(usage)?;
    let out = out.ok_or_else(|| format!("--out is required\n{}", usage()))?;
    let system = kane_sym::models::by_module_name(&model)
        .ok_or_else(|| format!("unknown model `{model}`; known: {}", kane_sym::models::NAMES.join(", ")))?
        .map_err(|e| e.to_string())?;
    let mut options = Options::default();
    options.codegen.command(format!("kane-derive {model}"));
    let g = derive_and_emit(&system, &options).map_err(|e| e.to_string())?;
    let path = out.join(format!("{model}.rs"));
    write_atomic(&path, &g.source).map_err(|e| e.to_string())?;
    if let Some(report) = report {
        let counts: serde_json::Map<String, serde_json::Value> = g
            .counts
            .iter()
            .map(|(f, c)| {
                let calls: serde_json::Map<String, serde_json::Value> = c.calls.iter().map(|(k, v)| (k.to_string(), (*v).into())).collect();
                (f.clone(), serde_json::json!({"adds": c.adds, "muls": c.muls, "divs": c.divs, "negs": c.negs, "calls": calls, "total": c.total()}))
            })
            .collect();
        let json = serde_json::json!({
            "model": model,
            "output": path.display().to_string(),
            "closed_form": g.closed_form,
            "derive_seconds": g.derive_seconds,
            "emit_seconds": g.emit_seconds,
            "total_seconds": t0.elapsed().as_secs_f64(),
            "peak_memory_bytes": peak_memory_bytes(),
            "op_counts": counts,
        });
        write_atomic(&report, &(serde_json::to_string_pretty(&json).expect("json") + "\n"))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("kane-derive: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The process's peak resident set size (Linux `VmHWM`), or `null` where it is not available.
fn peak_memory_bytes() -> serde_json::Value {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<u64>().ok())
        })
        .map_or(serde_json::Value::Null, |kb| (kb * 1024).into())
}
