//! `kane sim <model> --method <rk4|dopri5> [--rtol x] [--atol y] [--dt h]
//! [--stabilize none|baumgarte|projection] [--alpha a] [--beta b] [--samples k]`: simulate a
//! compiled model. Baumgarte's gains `--alpha`, `--beta` (1/s) default to 10: larger gains pull
//! drift down faster and make the equations stiffer (more steps for an explicit method).
//!
//! Reads `{"t0":..,"t_end":..,"q":{..},"u":{..},"params":{..},"inputs":{..}}` on stdin
//! (dependent speeds may be omitted: they are computed from the constraints) and prints JSON
//! with the sampled times, `q` and `u` by name, the position- and velocity-level constraint
//! residuals, the number of right-hand-side calls and the wall time. Models with alternative
//! partitions (the four-bar, the sleigh) switch partitions at toggle positions by themselves.
//!
//! Runs are bounded before they start (kane-runtime's checks): a record over 1 GiB
//! (`--samples`), an RK4 step that cannot advance `t` or that needs more than 10^8 steps
//! (`--dt`), and a Dormand–Prince run past 10^8 steps are refused with a message naming them.
//! The run's progress (simulated time, ETA) shows on stderr when it is a terminal and
//! `--quiet` is not given ([`crate::progress`]). Never runs Symbolica.

use crate::eval::{number, parse_state};
use crate::exit::{self, Failure};
use kane_runtime::{Method, Model, Partitioned, Record, SimError, Simulation, Stabilization, simulate_with};
use serde_json::{Map, Value};
use std::io::{self, Write};
use std::time::Instant;

/// The model's partitions, where it has alternatives to switch between at toggle positions.
fn partitions(name: &str) -> Option<&'static [&'static dyn Model]> {
    match name {
        "chaplygin_sleigh" => Some(kane_zoo::CHAPLYGIN_SLEIGH_PARTITIONS),
        "four_bar" => Some(kane_zoo::FOUR_BAR_PARTITIONS),
        _ => None,
    }
}

/// `kane sim`'s command line.
#[derive(clap::Args, Debug)]
#[command(after_help = super::after_help(&[
    r#"echo '{"t0":0,"t_end":3,"q":{"x":0,"y":0,"theta":1.2},"u":{"u1":0.0725,"u3":2.0},"params":{"m":1.5,"I":0.4,"a":0.3}}' | kane sim chaplygin_sleigh --method dopri5"#,
    "kane sim four_bar --method rk4 --dt 0.001 --stabilize projection < start.json",
    "kane sim four_bar --method dopri5 --rtol 1e-10 --stabilize baumgarte --alpha 20 --beta 20 < start.json",
]))]
pub struct Args {
    /// A model compiled into kane-zoo (`kane eval --list` lists them).
    #[arg(value_name = "MODEL")]
    model: String,
    /// The integrator: fixed-step RK4 (needs --dt) or Dormand-Prince 5(4).
    #[arg(long, value_enum)]
    method: MethodArg,
    /// DOPRI5's relative tolerance.
    #[arg(long, default_value = "1e-8", value_parser = positive, allow_negative_numbers = true)]
    rtol: f64,
    /// DOPRI5's absolute tolerance.
    #[arg(long, default_value = "1e-10", value_parser = positive, allow_negative_numbers = true)]
    atol: f64,
    /// RK4's step (s).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// How the constraints are held against drift.
    #[arg(long, value_enum, default_value = "none")]
    stabilize: StabilizeArg,
    /// Baumgarte's position gain (1/s).
    #[arg(long, default_value_t = 10.0, value_parser = positive, allow_negative_numbers = true)]
    alpha: f64,
    /// Baumgarte's velocity gain (1/s).
    #[arg(long, default_value_t = 10.0, value_parser = positive, allow_negative_numbers = true)]
    beta: f64,
    /// Samples recorded, evenly spaced from t0 to t_end (at least 2).
    #[arg(long, default_value_t = 101, value_parser = clap::value_parser!(usize))]
    samples: usize,
}

/// `--method`'s values.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum MethodArg {
    /// Classical Runge-Kutta, fixed step --dt.
    Rk4,
    /// Dormand-Prince 5(4), adaptive, --rtol and --atol.
    Dopri5,
}

/// `--stabilize`'s values.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum StabilizeArg {
    /// No stabilization.
    None,
    /// Baumgarte's, gains --alpha and --beta.
    Baumgarte,
    /// Projection onto the constraints after every step.
    Projection,
}

/// A positive, finite number.
pub(super) fn positive(v: &str) -> Result<f64, String> {
    v.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or_else(|| format!("needs a positive number, got `{v}`"))
}

impl Args {
    /// The method and stabilization asked for; a missing `--dt` or too few samples are usage errors.
    fn run_options(&self) -> Result<(Method, Stabilization), Failure> {
        if self.samples < 2 {
            return Err(Failure::usage(format!("--samples needs a whole number >= 2, got `{}`", self.samples)));
        }
        let method = match self.method {
            MethodArg::Rk4 => Method::Rk4 { dt: self.dt.ok_or(Failure::usage("--method rk4 needs --dt"))? },
            MethodArg::Dopri5 => Method::Dopri5 { rtol: self.rtol, atol: self.atol },
        };
        let stabilization = match self.stabilize {
            StabilizeArg::None => Stabilization::None,
            StabilizeArg::Projection => Stabilization::Projection,
            StabilizeArg::Baumgarte => Stabilization::Baumgarte { alpha: self.alpha, beta: self.beta },
        };
        Ok((method, stabilization))
    }
}

/// The run `args` asks for, from the start state on stdin.
fn read_simulation(m: &dyn Model, args: &Args) -> Result<Simulation, Failure> {
    let (method, stabilization) = args.run_options()?;
    let s = crate::input::stdin()?;
    let doc: Value = serde_json::from_str(&s).map_err(|e| format!("malformed JSON on stdin: {e}"))?;
    let obj: &Map<String, Value> = doc.as_object().ok_or("the input must be a JSON object")?;
    let start = parse_state(m, obj, "t0", &["t_end"])?;
    let t_end = number(obj.get("t_end").ok_or("missing `t_end`")?, "`t_end`")?;
    Ok(Simulation {
        params: start.p,
        inputs: start.w,
        q0: start.q,
        u0: start.u,
        t0: start.t,
        t_end,
        samples: args.samples,
        method,
        stabilization,
    })
}

/// A simulation's failure, naming the option behind a size or step the runtime refused.
fn sim_failure(e: SimError, args: &Args) -> Failure {
    let rk4 = matches!(args.method, MethodArg::Rk4);
    Failure::Input(match e {
        SimError::RecordTooLarge { .. } => format!("--samples {}: {e}", args.samples),
        SimError::StepBelowResolution { .. } | SimError::TooManySteps { .. } if rk4 => format!("--dt: {e}"),
        _ => e.to_string(),
    })
}

/// The run's progress on a [`crate::progress::share`] bar over `t0 ..= t_end`, with the
/// simulated time as its message; updated every [`CHECK_EVERY`] calls of the observer.
struct Progress {
    bar: crate::progress::Bar,
    t0: f64,
    t_end: f64,
    calls: u32,
}

/// The bar's resolution.
const STEPS: u64 = crate::progress::PARTS;
/// Calls of the observer between updates: a step is cheap, and the report is not urgent.
const CHECK_EVERY: u32 = 16;

impl Progress {
    fn new(quiet: bool, t0: f64, t_end: f64) -> Self {
        Progress { bar: crate::progress::share(quiet, "kane sim"), t0, t_end, calls: 0 }
    }

    /// The bar's position at time `t`.
    fn position(&self, t: f64) -> u64 {
        let span = self.t_end - self.t0;
        let fraction = if span > 0.0 { ((t - self.t0) / span).clamp(0.0, 1.0) } else { 1.0 };
        (fraction * STEPS as f64).round() as u64
    }

    /// The observer `simulate_with` calls at every step and sample.
    fn observe(&mut self, t: f64) {
        self.calls = self.calls.wrapping_add(1);
        if self.calls.is_multiple_of(CHECK_EVERY) {
            self.bar.set_position(self.position(t));
            self.bar.set_message(format!("t = {t:.3} / {} s", self.t_end));
        }
    }
}

/// Write `rows[.][i]` for each name as `"name":[...]`, a JSON object, without building a
/// `serde_json::Value` tree (a run near the record bound would need several times its size).
fn write_columns(w: &mut dyn Write, rows: &[Vec<f64>], names: &[&str]) -> io::Result<()> {
    w.write_all(b"{")?;
    for (i, n) in names.iter().enumerate() {
        if i > 0 {
            w.write_all(b",")?;
        }
        serde_json::to_writer(&mut *w, n)?;
        w.write_all(b":")?;
        serde_json::to_writer(&mut *w, &rows.iter().map(|r| r[i]).collect::<Vec<f64>>())?;
    }
    w.write_all(b"}")
}

/// The output document (keys in alphabetical order, as before it was streamed).
fn write_json(w: &mut dyn Write, name: &str, m: &dyn Model, rec: &Record, wall: f64) -> io::Result<()> {
    w.write_all(b"{\"energy\":")?;
    if m.has_energy() {
        let column = |f: fn(&[f64]) -> f64| rec.energy.iter().map(|e| f(e)).collect::<Vec<f64>>();
        w.write_all(b"{\"kinetic\":")?;
        serde_json::to_writer(&mut *w, &column(|e| e[0]))?;
        w.write_all(b",\"potential\":")?;
        serde_json::to_writer(&mut *w, &column(|e| e[1]))?;
        w.write_all(b",\"total\":")?;
        serde_json::to_writer(&mut *w, &column(|e| e[0] + e[1]))?;
        w.write_all(b"}")?;
    } else {
        w.write_all(b"null")?;
    }
    w.write_all(b",\"model\":")?;
    serde_json::to_writer(&mut *w, name)?;
    write!(w, ",\"projections\":{},\"q\":", rec.projections)?;
    write_columns(w, &rec.q, m.coordinates())?;
    w.write_all(b",\"residual_position\":")?;
    serde_json::to_writer(&mut *w, &rec.residual_position)?;
    w.write_all(b",\"residual_velocity\":")?;
    serde_json::to_writer(&mut *w, &rec.residual_velocity)?;
    write!(w, ",\"rhs_calls\":{},\"t\":", rec.rhs_calls)?;
    serde_json::to_writer(&mut *w, &rec.t)?;
    w.write_all(b",\"u\":")?;
    write_columns(w, &rec.u, m.speeds())?;
    w.write_all(b",\"wall_seconds\":")?;
    serde_json::to_writer(&mut *w, &wall)?;
    w.write_all(b"}\n")
}

/// Run `kane sim`: read the start, simulate (its progress on stderr), write the record.
pub fn run(args: Args, quiet: bool) -> Result<(), Failure> {
    let partitioned;
    let m: &dyn Model = match partitions(&args.model) {
        Some(p) => {
            partitioned = Partitioned::new(p)?;
            &partitioned
        }
        None => kane_zoo::by_name(&args.model).ok_or_else(|| {
            let names: Vec<&str> = kane_zoo::ALL.iter().map(|m| m.name()).collect();
            Failure::usage(format!("unknown model `{}`; known: {}", args.model, names.join(", ")))
        })?,
    };
    let sim = read_simulation(m, &args)?;
    let start = Instant::now();
    let mut progress = Progress::new(quiet, sim.t0, sim.t_end);
    let shown = !progress.bar.is_hidden();
    let mut observe = |t: f64| progress.observe(t);
    let result =
        simulate_with(m, &sim, &|_, _| {}, if shown { Some(&mut observe as &mut dyn FnMut(f64)) } else { None });
    let wall = start.elapsed().as_secs_f64();
    drop(progress);
    let rec = result.map_err(|e| sim_failure(e, &args))?;
    exit::to_stdout(|w| write_json(w, &args.model, m, &rec, wall))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_follows_the_simulated_time() {
        let p = Progress::new(true, 0.0, 200.0);
        assert_eq!(p.position(0.0), 0);
        assert_eq!(p.position(12.3), 62);
        assert_eq!(p.position(200.0), STEPS);
        assert_eq!(p.position(250.0), STEPS, "clamped");
        assert_eq!(Progress::new(true, 1.0, 1.0).position(1.0), STEPS);
    }
}
