//! Nanoseconds per call of the generated `u'` for every compiled-in model and every
//! benchmark-only variant (`models/`: the remaining pendulum chains up to n = 20, the other
//! inversion of each small model, the benchmark scenes), at a fixed representative state
//! (constraints satisfied where there are any).
//! `cargo bench -p kane-examples --features bench --bench u_dot`

#[rustfmt::skip]
#[path = "models/mod.rs"]
mod bench_models;

use criterion::{Criterion, criterion_group, criterion_main};
use kane_runtime::Model;

/// A state for `model`: angles and speeds of order one, positive parameters, consistent
/// dependent speeds (from the velocity residual, which is linear in them with unit
/// coefficient).
fn state(model: &dyn Model) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let q: Vec<f64> = (0..model.nq()).map(|i| 0.3 + 0.17 * i as f64).collect();
    let mut u: Vec<f64> = (0..model.nu()).map(|i| 0.5 - 0.11 * i as f64).collect();
    let p: Vec<f64> = (0..model.parameters().len()).map(|i| 1.0 + 0.1 * i as f64).collect();
    let w: Vec<f64> = (0..model.inputs().len()).map(|i| 0.2 * i as f64).collect();
    let n_ind = model.n_independent();
    u[n_ind..].iter_mut().for_each(|x| *x = 0.0);
    let mut r = vec![0.0; model.nu() - n_ind];
    model.residual_velocity(0.0, &q, &u, &p, &w, &mut r).expect("finite residual");
    for (k, x) in r.iter().enumerate() {
        u[n_ind + k] = -x;
    }
    (q, u, p, w)
}

fn u_dot(c: &mut Criterion) {
    let mut g = c.benchmark_group("u_dot");
    // Calls take 15 ns .. 20 µs: 3 s of measurement is 10^5 .. 10^8 calls per model, enough
    // for a stable estimate, and keeps the whole `cargo bench` of ~50 models inside 20 min.
    g.warm_up_time(std::time::Duration::from_secs(1)).measurement_time(std::time::Duration::from_secs(3));
    for model in every_model() {
        let (q, u, p, w) = state(model);
        let mut out = vec![0.0; model.nu()];
        model.u_dot(0.0, &q, &u, &p, &w, &mut out).expect("the benchmark state is regular");
        g.bench_function(model.name(), |b| {
            b.iter(|| {
                model
                    .u_dot(0.0, std::hint::black_box(&q), std::hint::black_box(&u), &p, &w, &mut out)
                    .expect("regular");
                std::hint::black_box(&out);
            })
        });
    }
    g.finish();
    write_summary();
}

/// kane-runtime's models, then the benchmark-only variants.
fn every_model() -> impl Iterator<Item = &'static dyn Model> {
    kane_zoo::ALL.iter().chain(bench_models::ALL).copied()
}

/// ns per lane and iteration of `step` applied to eight independent lanes for `n`
/// iterations, the best of 5 runs: a throughput, free of dependency stalls between lanes.
fn lanes_ns<T: Copy>(n: usize, start: [T; 8], step: impl Fn(&mut T)) -> f64 {
    (0..5)
        .map(|_| {
            let mut lanes = std::hint::black_box(start);
            let t = std::time::Instant::now();
            for _ in 0..n {
                lanes.iter_mut().for_each(&step);
            }
            std::hint::black_box(lanes);
            t.elapsed().as_secs_f64() * 1e9 / (8 * n) as f64
        })
        .fold(f64::INFINITY, f64::min)
}

/// The machine's scalar f64 arithmetic rate in operations per nanosecond: eight independent
/// multiply-add chains (no dependency stalls, no FMA contraction at the default target), the
/// best of 5 runs. The floor of a generated function is its operation count at this rate.
fn arithmetic_rate() -> f64 {
    let (m, c) = (std::hint::black_box(1.000_000_1f64), std::hint::black_box(1e-9f64));
    // Two operations (a multiply and an add) per lane and iteration.
    2.0 / lanes_ns(20_000_000, [1.0f64; 8], |x| *x = *x * m + c)
}

/// What one division and one call of each libm function the generated code can emit cost on
/// this machine, in ns: eight independent operations per iteration (as in
/// [`arithmetic_rate`], so these are throughputs, the cheapest each can be), best of 5 runs.
/// A call's figure includes the adds that consume its result. Arguments stay in 0.3..2.3,
/// where the angles of the benchmark states are.
fn op_costs() -> (f64, std::collections::BTreeMap<&'static str, f64>) {
    // Each lane is (accumulated results, argument); generic so each function is called directly.
    fn per_op(f: impl Fn(f64) -> f64) -> f64 {
        let start = [0.3f64, 0.55, 0.8, 1.05, 1.3, 1.55, 1.8, 2.05].map(|x| (0.0f64, x));
        lanes_ns(1_000_000, start, |(acc, x): &mut (f64, f64)| {
            *acc += f(*x);
            *x += 2.5e-7;
        })
    }
    let m = std::hint::black_box(1.000_000_1f64);
    let div = lanes_ns(20_000_000, [1.0f64, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7], |x| *x = m / *x);
    let calls = [
        (
            "sincos",
            per_op(|x| {
                let (s, c) = libm::sincos(x);
                s + c
            }),
        ),
        ("sin", per_op(libm::sin)),
        ("cos", per_op(libm::cos)),
        ("tan", per_op(libm::tan)),
        ("exp", per_op(libm::exp)),
        ("log", per_op(libm::log)),
        ("sqrt", per_op(libm::sqrt)),
        ("pow", per_op(|x| libm::pow(x, 1.5))),
    ];
    (div, calls.into_iter().collect())
}

/// Adds + muls, divisions, and calls by function.
type HeaderCounts = (usize, usize, Vec<(String, usize)>);

/// The operation counts of a model's `u'` as its generated file's header prints them
/// (`//   u_dot: 5 adds, 20 muls, 3 divs, 1 sincos (29 total)`): adds + muls, divisions,
/// and calls by function. The file is the committed one the model was compiled from.
fn header_counts(name: &str) -> Option<HeaderCounts> {
    let root = kane_examples::workspace_root();
    let text = [kane_examples::COMMITTED_DIR, xtask::BENCH_MODELS_DIR]
        .iter()
        .find_map(|d| std::fs::read_to_string(root.join(d).join(format!("{name}.rs"))).ok())?;
    let line = text.lines().find(|l| l.starts_with("//   u_dot:") || l.starts_with("//   u_dot ("))?;
    let list = line.split_once("): ").or_else(|| line.split_once(": "))?.1;
    let list = list.split(" (").next()?;
    let (mut arith, mut divs, mut calls) = (0, 0, Vec::new());
    for item in list.split(", ") {
        let (k, what) = item.split_once(' ')?;
        let k: usize = k.parse().ok()?;
        match what {
            "adds" | "muls" => arith += k,
            "divs" => divs += k,
            f => calls.push((f.to_string(), k)),
        }
    }
    Some((arith, divs, calls))
}

/// ns per call of `f`: batches doubled until one takes 50 ms, then the best of 5 batches.
fn best_ns(mut f: impl FnMut()) -> f64 {
    let mut n = 1usize;
    loop {
        let t = std::time::Instant::now();
        for _ in 0..n {
            f();
        }
        if t.elapsed().as_secs_f64() > 0.05 {
            break;
        }
        n *= 2;
    }
    (0..5)
        .map(|_| {
            let t = std::time::Instant::now();
            for _ in 0..n {
                f();
            }
            t.elapsed().as_secs_f64() * 1e9 / n as f64
        })
        .fold(f64::INFINITY, f64::min)
}

/// ns per call of the generated `u_dot` itself (fixed-size arrays, as a no_std controller
/// links it: no `Model` trait, no slice checks) for the chains kane-runtime compiles in, at
/// the same state: the figure comparable with a peer's C function.
fn direct_chain_ns() -> serde_json::Map<String, serde_json::Value> {
    use kane_zoo::{
        pendulum_cart_1, pendulum_cart_2, pendulum_cart_3, pendulum_cart_5, pendulum_cart_10, pendulum_cart_20,
    };
    let mut rows = serde_json::Map::new();
    macro_rules! direct {
        ($m:ident) => {{
            let (q, u, p, w) = state(&$m::Model);
            let (q, u, p, w): ([f64; $m::NQ], [f64; $m::NU], [f64; $m::NP], [f64; $m::NW]) =
                (q.try_into().unwrap(), u.try_into().unwrap(), p.try_into().unwrap(), w.try_into().unwrap());
            let mut out = [0.0; $m::NU];
            let ns = best_ns(|| {
                $m::u_dot(0.0, std::hint::black_box(&q), std::hint::black_box(&u), &p, &w, &mut out).expect("regular");
                std::hint::black_box(&out);
            });
            rows.insert($m::NAME.to_string(), ns.into());
        }};
    }
    direct!(pendulum_cart_1);
    direct!(pendulum_cart_2);
    direct!(pendulum_cart_3);
    direct!(pendulum_cart_5);
    direct!(pendulum_cart_10);
    direct!(pendulum_cart_20);
    rows
}

/// A machine-readable summary of this run: ns per call of every model's `u'`, timed here with
/// a plain loop (best of 5 batches of ~50 ms) so the file does not depend on criterion's
/// internal layout. Written to `target/bench-summary/u_dot.json`.
fn write_summary() {
    let mut rows = serde_json::Map::new();
    let rate = arithmetic_rate();
    let (div_ns, call_ns) = op_costs();
    for model in every_model() {
        let (q, u, p, w) = state(model);
        let mut out = vec![0.0; model.nu()];
        let best = best_ns(|| {
            model.u_dot(0.0, std::hint::black_box(&q), std::hint::black_box(&u), &p, &w, &mut out).expect("regular");
        });
        let ops = model.u_dot_ops();
        let floor = ops.map(|o| o as f64 / rate);
        // Every operation at the add/mul rate is the plain floor; pricing divisions and libm
        // calls at their own measured costs gives the floor by class.
        let counts = header_counts(model.name());
        if let (Some((arith, divs, calls)), Some(o)) = (&counts, ops) {
            assert_eq!(
                arith + divs + calls.iter().map(|c| c.1).sum::<usize>(),
                o,
                "{}: header and U_DOT_OPS disagree",
                model.name()
            );
        }
        let by_class = counts.map(|(arith, divs, calls)| {
            arith as f64 / rate
                + divs as f64 * div_ns
                + calls.iter().map(|(f, k)| *k as f64 * call_ns[f.as_str()]).sum::<f64>()
        });
        rows.insert(
            model.name().to_string(),
            serde_json::json!({"ns_per_call": best, "speeds": model.nu(), "independent": model.n_independent(), "ops": ops, "u_dot": out,
                "floor_ns": floor, "times_floor": floor.map(|f| best / f),
                "floor_by_class_ns": by_class, "times_floor_by_class": by_class.map(|f| best / f)}),
        );
        eprintln!(
            "{:32} {:>12.1} ns {:>8} ops  {:>6.2} x floor  {:>6.2} x floor by class",
            model.name(),
            best,
            ops.unwrap_or(0),
            floor.map_or(f64::NAN, |f| best / f),
            by_class.map_or(f64::NAN, |f| best / f)
        );
    }
    let doc = serde_json::json!({"bench": "u_dot", "unit": "ns per call, best of 5 batches",
        "arithmetic_rate_ops_per_ns": rate, "floor": "ops / arithmetic_rate (scalar f64 add and mul; divisions and libm calls cost more, so the floor is optimistic)",
        "division_ns": div_ns, "call_ns": call_ns,
        "floor_by_class": "(adds + muls) / arithmetic_rate + divisions * division_ns + sum of calls * call_ns (each a throughput: still a lower bound)",
        "models": rows.clone(), "direct_ns_per_call": direct_chain_ns()});
    let dir = kane_examples::workspace_root().join("target/bench-summary");
    std::fs::create_dir_all(&dir).expect("target is writable");
    let path = dir.join("u_dot.json");
    std::fs::write(&path, serde_json::to_string_pretty(&doc).expect("json") + "\n").expect("writes");
    let chain = |k: &str| -> Vec<(f64, f64)> {
        (1..=20)
            .filter_map(|n| rows.get(&format!("pendulum_cart_{n}")).and_then(|r| r[k].as_f64()).map(|v| (n as f64, v)))
            .collect()
    };
    kane_examples::plot::loglog(
        &dir.join("u_dot_chain.svg"),
        "pendulum_cart_<n>: one call of u'",
        "n (links)",
        "ns",
        &[
            ("ns per call", chain("ns_per_call")),
            ("floor (ops at the arithmetic rate)", chain("floor_ns")),
            ("floor by class", chain("floor_by_class_ns")),
        ],
    )
    .expect("plot");
    eprintln!("summary: {}", path.display());
}

criterion_group!(benches, u_dot);
criterion_main!(benches);
