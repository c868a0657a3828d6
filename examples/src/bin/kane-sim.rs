//! `kane-sim <model> --method <rk4|dopri5> [--rtol x] [--atol y] [--dt h]
//! [--stabilize none|baumgarte|projection] [--alpha a] [--beta b] [--samples k]`: simulate a
//! compiled model. Baumgarte's gains `--alpha`, `--beta` (1/s) default to 10: larger gains pull
//! drift down faster and make the equations stiffer (more steps for an explicit method).
//!
//! Reads `{"t0":..,"t_end":..,"q":{..},"u":{..},"params":{..},"inputs":{..}}` on stdin
//! (dependent speeds may be omitted: they are computed from the constraints) and prints JSON
//! with the sampled times, `q` and `u` by name, the position- and velocity-level constraint
//! residuals, the number of right-hand-side calls and the wall time. Models with alternative
//! partitions (the four-bar, the sleigh) switch partitions at toggle positions by themselves.
//! Bad input: a message on stderr, a non-zero exit, nothing on stdout. Never runs Symbolica.

use kane_examples::eval::{number, parse_state};
use kane_runtime::{Method, Model, Partitioned, Simulation, simulate};
use serde_json::{Map, Value, json};
use std::io::Read;
use std::process::ExitCode;
use std::time::Instant;

/// The model's partitions, where it has alternatives to switch between at toggle positions.
fn partitions(name: &str) -> Option<&'static [&'static dyn Model]> {
    match name {
        "chaplygin_sleigh" => Some(kane_runtime::models::CHAPLYGIN_SLEIGH_PARTITIONS),
        "four_bar" => Some(kane_runtime::models::FOUR_BAR_PARTITIONS),
        _ => None,
    }
}

fn run() -> Result<String, String> {
    let usage = "usage: kane-sim <model> --method <rk4|dopri5> [--rtol x] [--atol y] [--dt h] [--stabilize none|baumgarte|projection] [--alpha a] [--beta b] [--samples k] < start.json";
    let mut args = std::env::args().skip(1);
    let (mut name, mut method, mut rtol, mut atol, mut dt, mut samples, mut stabilize) =
        (None, None, 1e-8, 1e-10, None, 101usize, "none".to_string());
    let (mut alpha, mut beta) = (10.0, 10.0);
    while let Some(a) = args.next() {
        let mut val = |flag: &str| args.next().ok_or_else(|| format!("{flag} needs a value\n{usage}"));
        let num = |flag: &str, v: String| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| format!("{flag} needs a positive number, got `{v}`"))
        };
        match a.as_str() {
            "--method" => method = Some(val("--method")?),
            "--rtol" => rtol = num("--rtol", val("--rtol")?)?,
            "--atol" => atol = num("--atol", val("--atol")?)?,
            "--dt" => dt = Some(num("--dt", val("--dt")?)?),
            "--samples" => {
                let v = val("--samples")?;
                samples = v
                    .parse()
                    .ok()
                    .filter(|k| *k >= 2)
                    .ok_or_else(|| format!("--samples needs a whole number >= 2, got `{v}`"))?
            }
            "--stabilize" => stabilize = val("--stabilize")?,
            "--alpha" => alpha = num("--alpha", val("--alpha")?)?,
            "--beta" => beta = num("--beta", val("--beta")?)?,
            s if s.starts_with('-') => return Err(format!("unknown option `{s}`\n{usage}")),
            s if name.is_none() => name = Some(s.to_string()),
            s => return Err(format!("unexpected argument `{s}`\n{usage}")),
        }
    }
    let name = name.ok_or(usage)?;
    let partitioned;
    let m: &dyn Model = match partitions(&name) {
        Some(p) => {
            partitioned = Partitioned::new(p)?;
            &partitioned
        }
        None => kane_runtime::models::by_name(&name).ok_or_else(|| {
            let names: Vec<&str> = kane_runtime::models::ALL.iter().map(|m| m.name()).collect();
            format!("unknown model `{name}`; known: {}", names.join(", "))
        })?,
    };
    let method = match method.as_deref() {
        Some("rk4") => Method::Rk4 { dt: dt.ok_or("--method rk4 needs --dt")? },
        Some("dopri5") => Method::Dopri5 { rtol, atol },
        Some(other) => return Err(format!("unknown method `{other}` (rk4, dopri5)")),
        None => return Err(format!("--method is required\n{usage}")),
    };
    let stabilization = match stabilize.as_str() {
        "none" => kane_runtime::Stabilization::None,
        "projection" => kane_runtime::Stabilization::Projection,
        "baumgarte" => kane_runtime::Stabilization::Baumgarte { alpha, beta },
        other => return Err(format!("unknown --stabilize `{other}` (none, baumgarte, projection)")),
    };
    let mut s = String::new();
    std::io::stdin().read_to_string(&mut s).map_err(|e| format!("reading stdin: {e}"))?;
    let doc: Value = serde_json::from_str(&s).map_err(|e| format!("malformed JSON on stdin: {e}"))?;
    let obj: &Map<String, Value> = doc.as_object().ok_or("the input must be a JSON object")?;
    let start = parse_state(m, obj, "t0", &["t_end"])?;
    let t_end = number(obj.get("t_end").ok_or("missing `t_end`")?, "`t_end`")?;
    let sim = Simulation {
        params: start.p,
        inputs: start.w,
        q0: start.q,
        u0: start.u,
        t0: start.t,
        t_end,
        samples,
        method,
        stabilization,
    };
    let t0 = Instant::now();
    let rec = simulate(m, &sim, &|_, _| {}).map_err(|e| e.to_string())?;
    let wall = t0.elapsed().as_secs_f64();
    let by_name = |rows: &[Vec<f64>], names: &[&str]| -> Value {
        Value::Object(
            names
                .iter()
                .enumerate()
                .map(|(i, n)| (n.to_string(), json!(rows.iter().map(|r| r[i]).collect::<Vec<_>>())))
                .collect(),
        )
    };
    let out = json!({
        "model": name,
        "t": rec.t,
        "q": by_name(&rec.q, m.coordinates()),
        "u": by_name(&rec.u, m.speeds()),
        "residual_position": rec.residual_position,
        "residual_velocity": rec.residual_velocity,
        "energy": if m.has_energy() {
            json!({"kinetic": rec.energy.iter().map(|e| e[0]).collect::<Vec<_>>(), "potential": rec.energy.iter().map(|e| e[1]).collect::<Vec<_>>(), "total": rec.energy.iter().map(|e| e[0] + e[1]).collect::<Vec<_>>()})
        } else {
            Value::Null
        },
        "projections": rec.projections,
        "rhs_calls": rec.rhs_calls,
        "wall_seconds": wall,
    });
    Ok(out.to_string() + "\n")
}

fn main() -> ExitCode {
    kane_examples::exit_with("kane-sim", run())
}
