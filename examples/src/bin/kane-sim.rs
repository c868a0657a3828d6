//! `kane-sim <model> --method <rk4|dopri5> [--rtol x] [--atol y] [--dt h]
//! [--stabilize none|baumgarte|projection] [--alpha a] [--beta b] [--samples k] [--quiet]`:
//! simulate a compiled model. Baumgarte's gains `--alpha`, `--beta` (1/s) default to 10: larger
//! gains pull drift down faster and make the equations stiffer (more steps for an explicit
//! method).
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
//! A run longer than a second shows its progress on stderr, one line redrawn at most ten times
//! a second and cleared at the end, when stderr is a terminal and `--quiet` is not given.
//!
//! Bad input: one line on stderr, a non-zero exit, nothing on stdout. Exit codes
//! (`kane_examples::exit`): 0 success; 1 the input was refused or the model failed; 2 usage;
//! 3 writing the output failed (a full disk), reported as one line; 141 stdout was closed
//! before the output was written (a broken pipe), quietly. Never runs Symbolica.

use kane_examples::eval::{number, parse_state};
use kane_examples::exit::{self, CODES_HELP, Failure};
use kane_runtime::{Method, Model, Partitioned, Record, SimError, Simulation, Stabilization, simulate_with};
use serde_json::{Map, Value};
use std::io::{self, IsTerminal, Write};
use std::process::ExitCode;
use std::time::{Duration, Instant};

const USAGE: &str = "usage: kane-sim <model> --method <rk4|dopri5> [--rtol x] [--atol y] [--dt h] [--stabilize none|baumgarte|projection] [--alpha a] [--beta b] [--samples k] [--quiet] < start.json | --help";

/// The model's partitions, where it has alternatives to switch between at toggle positions.
fn partitions(name: &str) -> Option<&'static [&'static dyn Model]> {
    match name {
        "chaplygin_sleigh" => Some(kane_runtime::models::CHAPLYGIN_SLEIGH_PARTITIONS),
        "four_bar" => Some(kane_runtime::models::FOUR_BAR_PARTITIONS),
        _ => None,
    }
}

/// The command line, parsed.
struct Args {
    name: String,
    method: Method,
    samples: usize,
    stabilization: Stabilization,
    quiet: bool,
}

/// Parse the command line (`None`: `--help` was asked for). Every problem is a usage error.
fn parse_args(mut args: impl Iterator<Item = String>) -> Result<Option<Args>, Failure> {
    let (mut name, mut method, mut rtol, mut atol, mut dt, mut samples, mut stabilize) =
        (None, None, 1e-8, 1e-10, None, 101usize, "none".to_string());
    let (mut alpha, mut beta, mut quiet) = (10.0, 10.0, false);
    while let Some(a) = args.next() {
        let mut val = |flag: &str| args.next().ok_or_else(|| Failure::usage(format!("{flag} needs a value\n{USAGE}")));
        let num = |flag: &str, v: String| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| Failure::usage(format!("{flag} needs a positive number, got `{v}`")))
        };
        match a.as_str() {
            "--help" | "-h" => return Ok(None),
            "--quiet" => quiet = true,
            "--method" => method = Some(val("--method")?),
            "--rtol" => rtol = num("--rtol", val("--rtol")?)?,
            "--atol" => atol = num("--atol", val("--atol")?)?,
            "--dt" => dt = Some(num("--dt", val("--dt")?)?),
            "--samples" => {
                let v = val("--samples")?;
                samples = v.parse().ok().filter(|k| *k >= 2).ok_or_else(|| {
                    Failure::usage(format!("--samples needs a whole number >= 2 (at most {}), got `{v}`", usize::MAX))
                })?
            }
            "--stabilize" => stabilize = val("--stabilize")?,
            "--alpha" => alpha = num("--alpha", val("--alpha")?)?,
            "--beta" => beta = num("--beta", val("--beta")?)?,
            s if s.starts_with('-') => {
                return Err(Failure::usage(format!("unknown option `{s}` (kane-sim --help lists them)")));
            }
            s if name.is_none() => name = Some(s.to_string()),
            s => return Err(Failure::usage(format!("unexpected argument `{s}` (kane-sim --help lists the usage)"))),
        }
    }
    let name = name.ok_or(Failure::usage(USAGE))?;
    let method = match method.as_deref() {
        Some("rk4") => Method::Rk4 { dt: dt.ok_or(Failure::usage("--method rk4 needs --dt"))? },
        Some("dopri5") => Method::Dopri5 { rtol, atol },
        Some(other) => return Err(Failure::usage(format!("unknown method `{other}` (rk4, dopri5)"))),
        None => return Err(Failure::usage(format!("--method is required\n{USAGE}"))),
    };
    let stabilization = match stabilize.as_str() {
        "none" => Stabilization::None,
        "projection" => Stabilization::Projection,
        "baumgarte" => Stabilization::Baumgarte { alpha, beta },
        other => return Err(Failure::usage(format!("unknown --stabilize `{other}` (none, baumgarte, projection)"))),
    };
    Ok(Some(Args { name, method, samples, stabilization, quiet }))
}

/// The run `args` asks for, from the start state on stdin.
fn read_simulation(m: &dyn Model, args: &Args) -> Result<Simulation, Failure> {
    let s = kane_examples::input::stdin()?;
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
        method: args.method.clone(),
        stabilization: args.stabilization,
    })
}

/// A simulation's failure, naming the option behind a size or step the runtime refused.
fn sim_failure(e: SimError, args: &Args) -> Failure {
    let rk4 = matches!(args.method, Method::Rk4 { .. });
    Failure::Input(match e {
        SimError::RecordTooLarge { .. } => format!("--samples {}: {e}", args.samples),
        SimError::StepBelowResolution { .. } | SimError::TooManySteps { .. } if rk4 => format!("--dt: {e}"),
        _ => e.to_string(),
    })
}

/// A one-line progress report on stderr: shown once a run has taken [`Progress::AFTER`],
/// redrawn at most every [`Progress::EVERY`], cleared at the end.
struct Progress {
    t0: f64,
    t_end: f64,
    start: Instant,
    last: Option<Instant>,
    calls: u32,
    drawn: bool,
}

impl Progress {
    const AFTER: Duration = Duration::from_secs(1);
    const EVERY: Duration = Duration::from_millis(100);
    /// Steps between looks at the clock: a step is cheap, and the report is not urgent.
    const CHECK_EVERY: u32 = 16;

    fn new(t0: f64, t_end: f64, start: Instant) -> Self {
        Progress { t0, t_end, start, last: None, calls: 0, drawn: false }
    }

    /// Whether to draw at `now`: after the first second, and not within 100 ms of the last.
    fn due(&self, now: Instant) -> bool {
        now.duration_since(self.start) >= Self::AFTER && self.last.is_none_or(|l| now.duration_since(l) >= Self::EVERY)
    }

    /// The report at time `t`, e.g. `kane-sim: t = 12.300 / 200 s (6 %)`.
    fn line(&self, t: f64) -> String {
        let span = self.t_end - self.t0;
        let percent = if span > 0.0 { 100.0 * (t - self.t0) / span } else { 100.0 };
        format!("kane-sim: t = {t:.3} / {} s ({percent:.0} %)", self.t_end)
    }

    /// The observer `simulate_with` calls at every step and sample.
    fn observe(&mut self, t: f64) {
        self.calls = self.calls.wrapping_add(1);
        if !self.calls.is_multiple_of(Self::CHECK_EVERY) {
            return;
        }
        let now = Instant::now();
        if self.due(now) {
            self.last = Some(now);
            self.drawn = true;
            // Progress is a courtesy: a stderr that cannot be written to is not an error.
            let _ = write!(io::stderr().lock(), "\r{}\x1b[K", self.line(t));
        }
    }

    /// Erase the report, if one was drawn.
    fn clear(&self) {
        if self.drawn {
            let _ = write!(io::stderr().lock(), "\r\x1b[K");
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

fn run() -> Result<(), Failure> {
    let Some(args) = parse_args(kane_examples::input::args().map_err(Failure::usage)?.into_iter())? else {
        return exit::to_stdout(|w| writeln!(w, "{USAGE}\n{CODES_HELP}"));
    };
    let partitioned;
    let m: &dyn Model = match partitions(&args.name) {
        Some(p) => {
            partitioned = Partitioned::new(p)?;
            &partitioned
        }
        None => kane_runtime::models::by_name(&args.name).ok_or_else(|| {
            let names: Vec<&str> = kane_runtime::models::ALL.iter().map(|m| m.name()).collect();
            Failure::usage(format!("unknown model `{}`; known: {}", args.name, names.join(", ")))
        })?,
    };
    let sim = read_simulation(m, &args)?;
    let start = Instant::now();
    let mut progress = Progress::new(sim.t0, sim.t_end, start);
    let show = !args.quiet && io::stderr().is_terminal();
    let mut observe = |t: f64| progress.observe(t);
    let result =
        simulate_with(m, &sim, &|_, _| {}, if show { Some(&mut observe as &mut dyn FnMut(f64)) } else { None });
    let wall = start.elapsed().as_secs_f64();
    progress.clear();
    let rec = result.map_err(|e| sim_failure(e, &args))?;
    exit::to_stdout(|w| write_json(w, &args.name, m, &rec, wall))
}

fn main() -> ExitCode {
    exit::finish("kane-sim", run())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_waits_a_second_then_redraws_at_most_ten_times_a_second() {
        let start = Instant::now();
        let mut p = Progress::new(0.0, 200.0, start);
        assert!(!p.due(start + Duration::from_millis(999)), "quiet for the first second");
        assert!(p.due(start + Duration::from_secs(1)));
        p.last = Some(start + Duration::from_secs(1));
        assert!(!p.due(start + Duration::from_millis(1099)), "not within 100 ms of the last");
        assert!(p.due(start + Duration::from_millis(1100)));
        assert_eq!(p.line(12.3), "kane-sim: t = 12.300 / 200 s (6 %)");
        assert_eq!(Progress::new(1.0, 1.0, start).line(1.0), "kane-sim: t = 1.000 / 1 s (100 %)");
    }
}
