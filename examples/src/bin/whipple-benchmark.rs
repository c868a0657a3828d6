//! `whipple-benchmark`: the benchmark bicycle's linearized lean/steer model, derived from the
//! nonlinear `whipple_bicycle` model, as JSON:
//! `{"M":..,"C1":..,"K0":..,"K2":..,"v_weave":..,"v_capsize":..,"eigenvalues":[{"v":..,"re":[..],"im":[..]},..]}`
//! for v = 0, 0.5, ..., 10 m/s.
use kane_examples::bicycle::{benchmark_matrices, benchmark_parameters};
use serde_json::json;

fn run() -> Result<String, String> {
    if let Some(a) = std::env::args().nth(1) {
        return Err(format!("unexpected argument `{a}` (whipple-benchmark takes none)"));
    }
    let p = benchmark_parameters()?;
    let b = benchmark_matrices(&p)?;
    let eig: Vec<_> = (0..=20)
        .map(|k| {
            let v = 0.5 * k as f64;
            let ev = b.eigenvalues(v);
            json!({"v": v, "re": ev.iter().map(|e| e.0).collect::<Vec<_>>(), "im": ev.iter().map(|e| e.1).collect::<Vec<_>>()})
        })
        .collect();
    let out = json!({
        "M": b.m, "C1": b.c1, "K0": b.k0, "K2": b.k2,
        "v_weave": b.weave_speed()?, "v_capsize": b.capsize_speed()?,
        "eigenvalues": eig,
    });
    Ok(serde_json::to_string_pretty(&out).map_err(|e| e.to_string())? + "\n")
}

fn main() -> std::process::ExitCode {
    kane_examples::exit_with("whipple-benchmark", run())
}
