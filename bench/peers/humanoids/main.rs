//! kane's generated humanoids timed at a Pinocchio fixture's first state
//! (`bench/peers/humanoids.sh` builds this in a throwaway crate under `target/peers/`).
//!
//! usage: humanoids <module> <fixture.json>
//!   -> "u_dot <ns> inverse_dynamics <ns> mass_matrix <ns>", then u', then the form Auto chose
//!
//! Timed as `robots/examples/timing.rs` (and `pinocchio_robot.cpp`) time them: iterations
//! doubled past 50 ms, then the best of 5 rounds, inputs through `std::hint::black_box`.

use std::hint::black_box;
use std::time::Instant;

pub struct Entry {
    pub name: &'static str,
    pub form: &'static str,
    pub title: &'static str,
    /// Operation counts of u_dot, inverse_dynamics, mass_matrix.
    pub ops: [usize; 3],
    pub derive_seconds: f64,
    pub emit_seconds: f64,
    pub bytes: usize,
    pub run: fn(&serde_json::Value),
}

fn best_ns(mut f: impl FnMut()) -> f64 {
    let mut iters = 1u64;
    loop {
        let t = Instant::now();
        (0..iters).for_each(|_| f());
        if t.elapsed().as_secs_f64() > 0.05 {
            break;
        }
        iters *= 2;
    }
    (0..5)
        .map(|_| {
            let t = Instant::now();
            (0..iters).for_each(|_| f());
            t.elapsed().as_secs_f64() * 1e9 / iters as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn numbers<const N: usize>(state: &serde_json::Value, key: &str) -> [f64; N] {
    let v: Vec<f64> = state[key].as_array().expect(key).iter().map(|x| x.as_f64().expect("number")).collect();
    v.try_into().unwrap_or_else(|v: Vec<f64>| panic!("{key}: {} numbers, the module takes {N}", v.len()))
}

macro_rules! run {
    ($module:ident) => {{
        fn run(s: &serde_json::Value) {
            use crate::modules::$module as m;
            let (q, u, a, tau) =
                (numbers::<{ m::NQ }>(s, "q"), numbers::<{ m::NU }>(s, "v"), numbers(s, "a"), numbers(s, "tau"));
            let p = [0.0; m::NP];
            let mut out = [0.0; m::NU];
            let mut efforts = [0.0; m::NW];
            let mut mass = [0.0; m::NU * m::NU];
            let fd = best_ns(|| {
                m::u_dot(0.0, black_box(&q), black_box(&u), &p, black_box(&tau), &mut out).unwrap();
                black_box(&out);
            });
            let id = best_ns(|| {
                m::inverse_dynamics(0.0, black_box(&q), black_box(&u), black_box(&a), &p, &mut efforts).unwrap();
                black_box(&efforts);
            });
            let mm = best_ns(|| {
                m::mass_matrix(0.0, black_box(&q), &p, &mut mass).unwrap();
                black_box(&mass);
            });
            m::u_dot(0.0, &q, &u, &p, &tau, &mut out).unwrap();
            println!("u_dot {fd:.1} inverse_dynamics {id:.1} mass_matrix {mm:.1}");
            println!("{}", out.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(" "));
        }
        run as fn(&serde_json::Value)
    }};
}

mod modules {
    use super::*;
    include!(concat!(env!("OUT_DIR"), "/humanoids.rs"));
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, module, fixture] = args.as_slice() else {
        eprintln!("usage: humanoids <module> <fixture.json>");
        std::process::exit(2);
    };
    let entry = modules::ENTRIES.iter().find(|e| e.name == module).unwrap_or_else(|| {
        eprintln!("unknown module `{module}`");
        std::process::exit(2)
    });
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture).expect("fixture")).expect("JSON");
    (entry.run)(&json["states"][0]);
    println!(
        "form {} ops u_dot {} inverse_dynamics {} mass_matrix {} derive {:.1} s emit {:.1} s bytes {} title {}",
        entry.form, entry.ops[0], entry.ops[1], entry.ops[2], entry.derive_seconds, entry.emit_seconds, entry.bytes, entry.title.trim()
    );
}
