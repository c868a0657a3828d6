//! The motions the work-precision and drift commands run: a model, parameters, a consistent
//! start and an end time each.

use kane_runtime::{Method, Model, Partitioned, Record, Simulation, Stabilization};
use kane_zoo as models;

/// The error of a run's record against an exact solution.
pub type ErrorOf = Box<dyn Fn(&Record) -> f64>;

/// One motion.
pub struct Scenario {
    /// Short name (file stem, command-line selector).
    pub name: &'static str,
    /// Plot title.
    pub title: &'static str,
    /// The model (partitioned where it has toggle positions).
    pub model: Box<dyn Model>,
    /// The run: parameters, a consistent start, the end time.
    pub sim: Simulation,
    /// Error of a run; `None`: against the reference run.
    pub exact: Option<ErrorOf>,
    /// The independent formulation (`tests/reference/trajectory.py`'s model name) whose
    /// high-precision trajectory is the reference, with the local tolerance that run needs;
    /// `None`: kane's own tightest f64 run.
    pub independent: Option<(&'static str, f64)>,
}

/// A final state computed independently of kane, in decimal arithmetic.
#[derive(Clone, Debug)]
pub struct Reference {
    /// `[q; u]` at the end time, rounded to f64.
    pub state: Vec<f64>,
    /// The reference's own estimated error (its distance from a run at 1000 times its
    /// tolerance: an upper bound).
    pub error_estimate: f64,
    /// How it was computed.
    pub how: String,
}

/// Integrate `sc`'s motion with `tests/reference/trajectory.py`: the independent formulation
/// and local tolerance named by `sc.independent` ([`decimal_trajectory`]).
pub fn decimal_reference(sc: &Scenario) -> Result<Reference, String> {
    let (formulation, tol) =
        sc.independent.ok_or_else(|| format!("scenario {} has no independent formulation", sc.name))?;
    decimal_trajectory(formulation, tol, sc.model.as_ref(), &sc.sim)
}

/// The final state of `sim` (its start, parameters, inputs and end time; `model` names them)
/// by `tests/reference/trajectory.py`: the independent formulation `formulation` of
/// `tests/reference/` integrated by Gragg-Bulirsch-Stoer extrapolation of order 16 at local
/// tolerance `tol`, in decimal arithmetic with ten digits more than the tolerance resolves.
/// Needs `python3` (standard library only).
pub fn decimal_trajectory(formulation: &str, tol: f64, m: &dyn Model, s: &Simulation) -> Result<Reference, String> {
    let digits = (-tol.log10()).ceil() as u32 + 10;
    let named = |names: &[&str], values: &[f64]| -> serde_json::Value {
        names
            .iter()
            .zip(values)
            .map(|(n, v)| (n.to_string(), serde_json::json!(v)))
            .collect::<serde_json::Map<_, _>>()
            .into()
    };
    let doc = serde_json::json!({
        "model": formulation, "t0": s.t0, "t_end": s.t_end,
        "q": named(m.coordinates(), &s.q0), "u": named(m.speeds(), &s.u0),
        "params": named(m.parameters(), &s.params), "inputs": named(m.inputs(), &s.inputs),
        "tol": format!("{tol:e}"), "order": 16, "digits": digits,
    });
    let v = run_reference("trajectory.py", &doc)?;
    let value = |group: &str, name: &str| -> Result<f64, String> {
        v[group][name].as_str().and_then(|x| x.parse().ok()).ok_or_else(|| format!("reference lacks {group}.{name}"))
    };
    let mut state = Vec::new();
    for n in m.coordinates() {
        state.push(value("q", n)?);
    }
    for n in m.speeds() {
        state.push(value("u", n)?);
    }
    Ok(Reference {
        state,
        error_estimate: v["error_estimate"].as_f64().unwrap_or(f64::NAN),
        how: format!(
            "{formulation} (independent formulation), GBS order 16, {digits} digits, tol {tol:e}, {} steps",
            v["steps"]
        ),
    })
}

/// Run the Python script `script` of `tests/reference/` (standard library only) on the JSON
/// `doc` given on its standard input, and parse the JSON it prints.
pub fn run_reference(script: &str, doc: &serde_json::Value) -> Result<serde_json::Value, String> {
    use std::io::Write;
    let path = crate::workspace_root().join("tests/reference").join(script);
    let mut child = std::process::Command::new("python3")
        .arg(&path)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| format!("python3 (needed for the high-precision references): {e}"))?;
    child.stdin.take().expect("piped").write_all(doc.to_string().as_bytes()).map_err(|e| e.to_string())?;
    let out = child.wait_with_output().map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err(format!("{}: {}", path.display(), String::from_utf8_lossy(&out.stderr)));
    }
    serde_json::from_slice(&out.stdout).map_err(|e| format!("{}: {e}", path.display()))
}

fn sim(params: Vec<f64>, inputs: Vec<f64>, q0: Vec<f64>, u0: Vec<f64>, t_end: f64) -> Simulation {
    Simulation {
        params,
        inputs,
        q0,
        u0,
        t0: 0.0,
        t_end,
        samples: 2,
        method: Method::Rk4 { dt: 0.1 },
        stabilization: Stabilization::None,
    }
}

/// Dependent speeds from the velocity constraints (and q onto the configuration constraints).
pub fn consistent(model: &dyn Model, p: &[f64], w: &[f64], q: Vec<f64>, u: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
    let mut x: Vec<f64> = q.iter().chain(&u).copied().collect();
    kane_runtime::project(model, 0.0, &mut x, p, w);
    (x[..q.len()].to_vec(), x[q.len()..].to_vec())
}

/// The scenarios: `sleigh`, `paper_ex3`, `double_pendulum`, `four_bar`, `bicycle`, `rolling_disc`.
pub fn scenarios() -> Result<Vec<Scenario>, Box<dyn std::error::Error>> {
    let mut out = Vec::new();
    // Sleigh, with its exact solution.
    let (m, inertia, a) = (1.5, 0.4, 0.3);
    let (th0, w0, v0): (f64, f64, f64) = (1.2, 2.0, 0.2);
    let t_end = 5.0;
    let j = inertia + m * a * a;
    let vmax = ((m * v0 * v0 + j * w0 * w0) / m).sqrt();
    let kappa = a * m * vmax / j;
    let exact = vmax * (kappa * t_end + (v0 / vmax).atanh()).tanh();
    out.push(Scenario {
        name: "sleigh",
        title: "Chaplygin sleigh: error in v(5 s) against wall time",
        model: Box::new(Partitioned::new(models::CHAPLYGIN_SLEIGH_PARTITIONS)?),
        sim: sim(vec![m, inertia, a], vec![], vec![0.0, 0.0, th0], vec![v0 * th0.cos(), w0, v0 * th0.sin()], t_end),
        exact: Some(Box::new(move |rec: &Record| {
            let (q, u) = (rec.q.last().expect("end"), rec.u.last().expect("end"));
            (u[0] * q[2].cos() + u[2] * q[2].sin() - exact).abs()
        })),
        independent: None,
    });
    // Example 3 on its ellipse (the paper's parameters and start).
    let (a3, b3, c3, x03): (f64, f64, f64, f64) = (1.0, 2.0, 1.0, 0.5);
    let th: f64 = 0.7;
    let (x, y) = (x03 + (c3 / a3).sqrt() * th.cos(), (c3 / b3).sqrt() * th.sin());
    let u1 = 0.3;
    out.push(Scenario {
        name: "paper_ex3",
        title: "Paper Example 3 (10 s): final-state error against wall time",
        model: Box::new(models::paper_ex3::Model),
        sim: sim(vec![1.0, 2.0, a3, b3, c3, x03], vec![], vec![x, y], vec![u1, -a3 * (x - x03) / (b3 * y) * u1], 10.0),
        exact: None,
        // Passing through the toggle position y = 0 of its one partition amplifies local errors
        // by about 1e10 (the decimal runs at 1e-26 and 1e-30 differ by 4e-16), hence 1e-30.
        independent: Some(("paper_ex3", 1e-30)),
    });
    // Double pendulum on a free cart.
    out.push(Scenario {
        name: "double_pendulum",
        title: "Double pendulum on a free cart (5 s): final-state error against wall time",
        model: Box::new(models::pendulum_cart_2::Model),
        sim: sim(vec![1.0, 0.5, 0.7, 1.0, 0.8, 9.81], vec![0.0], vec![0.0, -0.3, 0.9], vec![0.0, 0.5, -0.4], 5.0),
        exact: None,
        independent: Some(("pendulum_cart_2", 1e-22)),
    });
    // Four-bar through its toggle positions (partitioned).
    let fb = Partitioned::new(models::FOUR_BAR_PARTITIONS)?;
    let fb_p: Vec<f64> = fb
        .parameters()
        .iter()
        .map(|n| match *n {
            "la" => 1.0,
            "lb" => 2.2,
            "lc" => 1.8,
            "ln" => 2.5,
            "g" => 9.81,
            _ => 1.0,
        })
        .collect();
    let (q, u) = consistent(&fb, &fb_p, &[], vec![0.8, 0.3, 1.4], vec![2.0, 0.0, 0.0]);
    out.push(Scenario {
        name: "four_bar",
        title: "Four-bar (5 s, toggles): final-state error against wall time",
        model: Box::new(fb),
        sim: sim(fb_p, vec![], q, u, 5.0),
        exact: None,
        independent: Some(("four_bar", 1e-22)),
    });
    // The rolling disc, leaning and rolling in a circle-ish path.
    let disc = models::rolling_disc::Model;
    let dp = vec![1.3, 0.7, 9.81];
    let (q, u) = consistent(&disc, &dp, &[], vec![0.3, 0.4, 0.0, 0.0, 0.0], vec![0.6, -0.5, 4.0, 0.0, 0.0]);
    out.push(Scenario {
        name: "rolling_disc",
        title: "Rolling disc (5 s): final-state error against wall time",
        model: Box::new(disc),
        sim: sim(dp, vec![], q, u, 5.0),
        exact: None,
        independent: Some(("rolling_disc", 1e-22)),
    });
    // The benchmark bicycle at 5 m/s after a lean-rate kick.
    let bike = models::whipple_bicycle::Model;
    let bp = crate::bicycle::benchmark_parameters()?.to_vec();
    let mut u0 = vec![0.0; bike.nu()];
    u0[0] = 0.5;
    u0[2] = -5.0 / 0.3;
    let (q, u) = consistent(&bike, &bp, &[0.0; 3], vec![0.0; bike.nq()], u0);
    out.push(Scenario {
        name: "bicycle",
        title: "Benchmark bicycle at 5 m/s (3 s): final-state error against wall time",
        model: Box::new(bike),
        sim: sim(bp, vec![0.0; 3], q, u, 3.0),
        exact: None,
        independent: None,
    });
    Ok(out)
}
