//! Time (and peak heap) to derive and emit models: every zoo model; the benchmark scenes
//! against the same models without them; and the sweep `pendulum_cart_<n>`, n = 1..40, with
//! the fitted growth exponent. Writes `target/bench-summary/derive.json` and
//! `target/bench-summary/derive_sweep.svg`.
//! `cargo bench -p kane-examples --features bench --bench derive`

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use kane_sym::generate::{Generated, Options, derive_and_emit};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::{Duration, Instant};
use xtask::bench_scene;

/// The system allocator, counting live bytes and their high-water mark, so each derivation's
/// peak heap is measured on its own (the process's peak RSS would only grow).
struct Counting;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(l) };
        if !p.is_null() {
            let now = LIVE.fetch_add(l.size(), Relaxed) + l.size();
            PEAK.fetch_max(now, Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) };
        LIVE.fetch_sub(l.size(), Relaxed);
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, l, new) };
        if !q.is_null() {
            if new >= l.size() {
                let now = LIVE.fetch_add(new - l.size(), Relaxed) + new - l.size();
                PEAK.fetch_max(now, Relaxed);
            } else {
                LIVE.fetch_sub(l.size() - new, Relaxed);
            }
        }
        q
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

const ZOO: [&str; 12] = [
    "paper_ex1",
    "paper_ex2",
    "paper_ex3",
    "four_bar",
    "chaplygin_sleigh",
    "rolling_disc",
    "pendulum_cart_1",
    "pendulum_cart_2",
    "pendulum_cart_5",
    "pendulum_cart_10",
    "pendulum_cart_20",
    "whipple_bicycle",
];
const SCENES: [&str; 3] = ["pendulum_cart_5", "pendulum_cart_10", "whipple_bicycle"];
const SWEEP: std::ops::RangeInclusive<usize> = 1..=40;

/// The chain lengths criterion also times (ten samples each, with confidence intervals): the
/// ones BENCHMARKS.md tabulates. The summary times every n of [`SWEEP`]; with all 40 under
/// criterion as well, the whole `cargo bench -p kane-examples` took 26 min on a 2-core machine
/// (2026-12-16), against issue 4's 20.
const CRITERION_SWEEP: [usize; 11] = [1, 2, 5, 10, 12, 15, 20, 25, 30, 35, 40];

fn scene_options(name: &str) -> Options {
    Options { scene: bench_scene(name).expect("a benchmark scene"), constraint_forces: false, ..Options::default() }
}

fn run(name: &str, options: &Options) -> Generated {
    let s = kane_sym::models::by_name(name).expect("zoo").expect("builds");
    derive_and_emit(&s, options).expect("derives")
}

fn u_dot_ops(g: &Generated) -> usize {
    g.counts.iter().filter(|(f, _)| f.starts_with("u_dot")).map(|(_, c)| c.total()).sum()
}

fn derive(c: &mut Criterion) {
    let mut g = c.benchmark_group("derive_and_emit");
    g.sample_size(10);
    for name in ZOO {
        g.bench_function(name, |b| b.iter(|| std::hint::black_box(run(name, &Options::default()))));
    }
    g.finish();

    // The same models under their scene (xtask::bench_scene): parameters fixed,
    // an input absent, no constraint forces (what a controller with known hardware links).
    let mut g = c.benchmark_group("derive_and_emit_scene");
    g.sample_size(10);
    for name in SCENES {
        let options = scene_options(name);
        g.bench_function(name, |b| b.iter(|| std::hint::black_box(run(name, &options))));
    }
    g.finish();

    let mut g = c.benchmark_group("derive_sweep");
    g.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for n in CRITERION_SWEEP {
        let name = format!("pendulum_cart_{n}");
        g.bench_function(n.to_string(), |b| b.iter(|| std::hint::black_box(run(&name, &Options::default()))));
    }
    g.finish();
    write_summary();
}

/// Best of `k` wall times of `f` (k shrinks for slow cases so the sweep stays short), and the
/// peak heap above the starting level during the first run.
fn measure(f: impl Fn() -> Generated) -> (f64, usize, Generated) {
    let base = LIVE.load(Relaxed);
    PEAK.store(base, Relaxed);
    let t = Instant::now();
    let g = f();
    let first = t.elapsed().as_secs_f64();
    let peak = PEAK.load(Relaxed) - base;
    let reps = if first < 0.05 {
        9
    } else if first < 0.5 {
        4
    } else {
        2
    };
    let best = (0..reps)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64()
        })
        .fold(first, f64::min);
    (best, peak, g)
}

/// Least-squares slope of `ln y` against `ln x`.
fn exponent(pts: &[(f64, f64)]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = pts.iter().map(|(x, y)| (x.ln(), y.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / lx.len() as f64, ly.iter().sum::<f64>() / ly.len() as f64);
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// `target/bench-summary/derive.json`: seconds (best of several runs), peak heap bytes and
/// u' operation counts for the zoo, the scenes and the sweep, with the sweep's fitted
/// exponents (n = 10..40, where the leading term dominates).
fn write_summary() {
    let row = |(secs, peak, g): (f64, usize, Generated)| serde_json::json!({"seconds": secs, "derive_seconds": g.derive_seconds, "emit_seconds": g.emit_seconds, "peak_heap_bytes": peak, "u_dot_ops": u_dot_ops(&g), "closed_form": g.closed_form});
    let mut zoo = serde_json::Map::new();
    for name in ZOO {
        zoo.insert(name.into(), row(measure(|| run(name, &Options::default()))));
    }
    let mut scenes = serde_json::Map::new();
    for name in SCENES {
        let options = scene_options(name);
        scenes.insert(name.into(), row(measure(|| run(name, &options))));
    }
    let mut sweep = Vec::new();
    let (mut time_pts, mut mem_pts) = (Vec::new(), Vec::new());
    for n in SWEEP {
        let name = format!("pendulum_cart_{n}");
        let m = measure(|| run(&name, &Options::default()));
        eprintln!(
            "pendulum_cart_{n:<3} {:>9.4} s {:>8.1} MiB {:>7} ops",
            m.0,
            m.1 as f64 / (1 << 20) as f64,
            u_dot_ops(&m.2)
        );
        if n >= 10 {
            time_pts.push((n as f64, m.0));
            mem_pts.push((n as f64, m.1 as f64));
        }
        let mut r = row(m);
        r["n"] = n.into();
        sweep.push(r);
    }
    let (te, me) = (exponent(&time_pts), exponent(&mem_pts));
    eprintln!("fitted exponents (n = 10..40): time n^{te:.2}, peak heap n^{me:.2}");
    let doc = serde_json::json!({
        "bench": "derive",
        "what": "derive + solve + lower + emit, best of several runs; peak heap above the starting level (counting allocator)",
        "zoo": zoo, "scenes": scenes, "sweep": sweep,
        "sweep_fit": {"range": "n = 10..40", "time_exponent": te, "peak_heap_exponent": me},
    });
    let dir = kane_examples::workspace_root().join("target/bench-summary");
    std::fs::create_dir_all(&dir).expect("target is writable");
    let path = dir.join("derive.json");
    std::fs::write(&path, serde_json::to_string_pretty(&doc).expect("json") + "\n").expect("writes");
    let pts = |k: &str| sweep.iter().map(|r| (r["n"].as_f64().unwrap(), r[k].as_f64().unwrap())).collect::<Vec<_>>();
    let mib: Vec<(f64, f64)> = pts("peak_heap_bytes").into_iter().map(|(n, b)| (n, b / (1 << 20) as f64)).collect();
    kane_examples::plot::loglog(
        &dir.join("derive_sweep.svg"),
        "pendulum_cart_<n>: derive + emit",
        "n (links)",
        "seconds / MiB",
        &[("seconds", pts("seconds")), ("peak heap [MiB]", mib)],
    )
    .expect("plot");
    eprintln!("summary: {}", path.display());
}

criterion_group!(benches, derive);
criterion_main!(benches);
