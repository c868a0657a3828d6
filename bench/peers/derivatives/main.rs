//! kane's generated derivative functions timed over the states of a fixture of
//! tests/reference/derivatives_pinocchio.py (`bench/peers/derivatives.sh` builds this in a
//! throwaway crate under `target/peers/derivatives/`).
//!
//! usage: derivatives <module> <fixture.json>
//!   -> "u_dot <ns> u_dot_derivatives <ns> inverse_dynamics_derivatives <ns>
//!      mass_matrix_inverse <ns>" (ns per call, the mean over the states, best of 5; NaN for a
//!      function that did not compile), then "du_dq_error <e> dtau_dq_error <e>" (the worst over
//!      the states of |x - x_ref| / |x_ref|, norm-wise per matrix, against the fixture's
//!      Pinocchio ddq_dq and dtau_dq; `-` for a function not compiled), then the title
//!
//! Timed as `pinocchio_derivatives.cpp` times Pinocchio: every state in turn is one batch,
//! batches doubled past 50 ms, then the best of 5 rounds, inputs through `std::hint::black_box`.
//! `inverse_dynamics_derivatives` is called at the fixture's `a` (as computeRNEADerivatives).

mod timing;

use serde_json::Value;
use std::hint::black_box;
pub use timing::Entry;
use timing::{best_ns, numbers, position, relative};

/// Pinocchio's speeds and efforts by kane's names: a free base's six (when the fixture's
/// coordinates start with the base's seven), then one per joint as the fixture's coordinates
/// list them.
fn tree_names(coordinates: &[String], base: [&str; 6], prefix: &str) -> Vec<String> {
    let (base, joints) = match coordinates.first() {
        Some(c) if c == "base_x" => (&base[..], &coordinates[7..]),
        _ => (&base[..0], coordinates),
    };
    base.iter().map(|b| b.to_string()).chain(joints.iter().map(|c| format!("{prefix}{c}"))).collect()
}

/// kane's `n x n` matrix (row-major, rows and columns in kane's speed order) in Pinocchio's
/// order: `order[i]` is kane's speed `i` among Pinocchio's.
fn reordered(x: &[f64], order: &[usize]) -> Vec<f64> {
    let n = order.len();
    let mut y = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            y[order[i] * n + order[j]] = x[i * n + j];
        }
    }
    y
}

/// The stand-in for a function whose crate did not compile (build.rs): same signature, never
/// timed (`COMPILED` does not list it).
#[allow(unused_macros)]
macro_rules! missing {
    (u_dot) => {
        pub fn u_dot(_: f64, _: &[f64; NQ], _: &[f64; NU], _: &[f64; NP], _: &[f64; NW], _: &mut [f64; NU]) -> Result<(), &'static str> {
            Err("not compiled")
        }
    };
    (u_dot_derivatives) => {
        #[allow(clippy::too_many_arguments)]
        pub fn u_dot_derivatives(
            _: f64, _: &[f64; NQ], _: &[f64; NU], _: &[f64; NP], _: &[f64; NW],
            _: &mut [f64; NU * NU], _: &mut [f64; NU * NU], _: &mut [f64; NU * NW],
        ) -> Result<(), &'static str> {
            Err("not compiled")
        }
    };
    (inverse_dynamics_derivatives) => {
        #[allow(clippy::too_many_arguments)]
        pub fn inverse_dynamics_derivatives(
            _: f64, _: &[f64; NQ], _: &[f64; NU], _: &[f64; NU], _: &[f64; NP],
            _: &mut [f64; NU * NU], _: &mut [f64; NU * NU], _: &mut [f64; NU * NU],
        ) -> Result<(), &'static str> {
            Err("not compiled")
        }
    };
    (mass_matrix_inverse) => {
        pub fn mass_matrix_inverse(_: f64, _: &[f64; NQ], _: &[f64; NP], _: &mut [f64; NU * NU]) -> Result<(), &'static str> {
            Err("not compiled")
        }
    };
}

macro_rules! run {
    ($module:ident) => {{
        fn run(f: &Value) {
            use crate::modules::$module as m;
            let coordinates: Vec<String> =
                f["coordinates"].as_array().unwrap().iter().map(|c| c.as_str().unwrap().to_string()).collect();
            assert_eq!(m::COORDINATES.to_vec(), coordinates, "the fixture's coordinates are not the module's");
            let speeds = tree_names(&coordinates, ["base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"], "u_");
            let efforts = tree_names(&coordinates, ["base_fx", "base_fy", "base_fz", "base_mx", "base_my", "base_mz"], "tau_");
            let order: Vec<usize> = m::SPEEDS.iter().map(|s| position(&speeds, s)).collect();
            let inputs: Vec<usize> = m::INPUTS.iter().map(|s| position(&efforts, s)).collect();
            type State = ([f64; m::NQ], [f64; m::NU], [f64; m::NU], [f64; m::NW]);
            let states: Vec<State> = f["states"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| {
                    let (v, a, tau) = (numbers(&s["v"]), numbers(&s["a"]), numbers(&s["tau"]));
                    (
                        numbers(&s["q"]).try_into().expect("NQ coordinates"),
                        std::array::from_fn(|i| v[order[i]]),
                        std::array::from_fn(|i| a[order[i]]),
                        std::array::from_fn(|i| tau[inputs[i]]),
                    )
                })
                .collect();
            let p = [0.0; m::NP];
            let mut out = [0.0; m::NU];
            let (mut du_dq, mut du_du, mut du_dw) = ([0.0; m::NU * m::NU], [0.0; m::NU * m::NU], [0.0; m::NU * m::NW]);
            let (mut dtau_dq, mut dtau_du, mut dtau_da) = ([0.0; m::NU * m::NU], [0.0; m::NU * m::NU], [0.0; m::NU * m::NU]);
            let mut minv = [0.0; m::NU * m::NU];
            let has = |f: &str| m::COMPILED.contains(&f);
            let timed = |f: &str, run: &mut dyn FnMut(usize)| if has(f) { best_ns(states.len(), run) } else { f64::NAN };
            let fd = timed("u_dot", &mut |k| {
                let (q, u, _, w) = &states[k];
                m::u_dot(0.0, black_box(q), black_box(u), &p, black_box(w), &mut out).unwrap();
                black_box(&out);
            });
            let dfd = timed("u_dot_derivatives", &mut |k| {
                let (q, u, _, w) = &states[k];
                m::u_dot_derivatives(0.0, black_box(q), black_box(u), &p, black_box(w), &mut du_dq, &mut du_du, &mut du_dw)
                    .unwrap();
                black_box((&du_dq, &du_du, &du_dw));
            });
            let did = timed("inverse_dynamics_derivatives", &mut |k| {
                let (q, u, a, _) = &states[k];
                m::inverse_dynamics_derivatives(0.0, black_box(q), black_box(u), black_box(a), &p, &mut dtau_dq, &mut dtau_du, &mut dtau_da)
                    .unwrap();
                black_box((&dtau_dq, &dtau_du, &dtau_da));
            });
            let inv = timed("mass_matrix_inverse", &mut |k| {
                let (q, _, _, _) = &states[k];
                m::mass_matrix_inverse(0.0, black_box(q), &p, &mut minv).unwrap();
                black_box(&minv);
            });
            let (mut e_fd, mut e_id) = (0.0f64, 0.0f64);
            for (s, (q, u, a, w)) in f["states"].as_array().unwrap().iter().zip(&states) {
                if has("u_dot_derivatives") {
                    m::u_dot_derivatives(0.0, q, u, &p, w, &mut du_dq, &mut du_du, &mut du_dw).unwrap();
                    e_fd = e_fd.max(relative(&reordered(&du_dq, &order), &numbers(&s["ddq_dq"])));
                }
                if has("inverse_dynamics_derivatives") {
                    m::inverse_dynamics_derivatives(0.0, q, u, a, &p, &mut dtau_dq, &mut dtau_du, &mut dtau_da).unwrap();
                    e_id = e_id.max(relative(&reordered(&dtau_dq, &order), &numbers(&s["dtau_dq"])));
                }
            }
            let error = |f: &str, e: f64| if has(f) { format!("{e:.3e}") } else { "-".to_string() };
            println!("u_dot {fd:.1} u_dot_derivatives {dfd:.1} inverse_dynamics_derivatives {did:.1} mass_matrix_inverse {inv:.1}");
            println!(
                "du_dq_error {} dtau_dq_error {}",
                error("u_dot_derivatives", e_fd),
                error("inverse_dynamics_derivatives", e_id)
            );
        }
        run as fn(&Value)
    }};
}

mod modules {
    use super::*;
    include!(concat!(env!("OUT_DIR"), "/derivatives.rs"));
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, module, fixture] = args.as_slice() else {
        eprintln!("usage: derivatives <module> <fixture.json>");
        std::process::exit(2);
    };
    let entry = modules::ENTRIES.iter().find(|e| e.name == module).unwrap_or_else(|| {
        eprintln!("unknown module `{module}`");
        std::process::exit(2)
    });
    let json: Value = serde_json::from_str(&std::fs::read_to_string(fixture).expect("fixture")).expect("JSON");
    (entry.run)(&json);
    println!("title {}", entry.title);
}
