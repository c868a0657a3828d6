//! kane's generated contact sets timed over the states of a fixture of
//! tests/reference/contacts_pinocchio.py (`bench/peers/contacts.sh` builds this in a throwaway
//! crate under `target/peers/contacts/`).
//!
//! usage: contacts <module> <fixture.json>
//!   -> "u_dot <ns> contact_forces <ns> manifold_derivatives <ns>" (ns per call, the mean over
//!      the states, best of 5; contact_forces calls u_dot; NaN for a module without
//!      manifold_derivatives), then "ddq_error <e> lambda_error <e>" (the worst over the
//!      states of |x - x_ref| / |x_ref| against the fixture's dense KKT solve), then the title
//!
//! Timed as `pinocchio_contacts.cpp` times Pinocchio: every state in turn is one batch,
//! batches doubled past 50 ms, then the best of 5 rounds, inputs through `std::hint::black_box`.

mod timing;

use serde_json::Value;
use std::hint::black_box;
pub use timing::Entry;
use timing::{best_ns, numbers, position, relative};

/// Pinocchio's speeds and efforts by kane's names: the base's six, then one per joint as the
/// fixture's coordinates list them (tests/contacts.rs maps them so).
fn tree_names(coordinates: &[String], base: [&str; 6], prefix: &str) -> Vec<String> {
    base.into_iter().map(String::from).chain(coordinates[7..].iter().map(|c| format!("{prefix}{c}"))).collect()
}

/// `manifold_derivatives` of module `m`, ns per call over `states` (the module has it).
macro_rules! derivatives_ns {
    ($m:ident, $states:expr, $p:expr) => {{
        let (mut uq, mut uu, mut uw) = ([0.0; $m::NU * $m::N_INDEPENDENT], [0.0; $m::NU * $m::N_INDEPENDENT], [0.0; $m::NU * $m::NW]);
        let (mut fq, mut fu, mut fw) = (
            [0.0; $m::N_CONTACT_FORCES * $m::N_INDEPENDENT],
            [0.0; $m::N_CONTACT_FORCES * $m::N_INDEPENDENT],
            [0.0; $m::N_CONTACT_FORCES * $m::NW],
        );
        best_ns($states.len(), |k| {
            let (q, u, w) = &$states[k];
            let out = (&mut uq, &mut uu, &mut uw, &mut fq, &mut fu, &mut fw);
            $m::manifold_derivatives(0.0, black_box(q), black_box(u), &$p, black_box(w), out.0, out.1, out.2, out.3, out.4, out.5).unwrap();
            black_box((&uq, &fw));
        })
    }};
}

macro_rules! run {
    (@derivatives $m:ident, $states:ident, $p:ident) => { f64::NAN };
    (@derivatives $m:ident, $states:ident, $p:ident, derivatives) => { derivatives_ns!($m, $states, $p) };
    ($module:ident $(, $derivatives:ident)?) => {{
        fn run(f: &Value) {
            use crate::modules::$module as m;
            let coordinates: Vec<String> =
                f["coordinates"].as_array().unwrap().iter().map(|c| c.as_str().unwrap().to_string()).collect();
            assert_eq!(m::COORDINATES.to_vec(), coordinates, "the fixture's coordinates are not the module's");
            let speeds = tree_names(&coordinates, ["base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"], "u_");
            let efforts = tree_names(&coordinates, ["base_fx", "base_fy", "base_fz", "base_mx", "base_my", "base_mz"], "tau_");
            let order: Vec<usize> = m::SPEEDS.iter().map(|s| position(&speeds, s)).collect();
            let inputs: Vec<usize> = m::INPUTS.iter().map(|s| position(&efforts, s)).collect();
            let states: Vec<([f64; m::NQ], [f64; m::NU], [f64; m::NW])> = f["states"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| {
                    let (v, tau) = (numbers(&s["v"]), numbers(&s["tau"]));
                    (
                        numbers(&s["q"]).try_into().expect("NQ coordinates"),
                        std::array::from_fn(|i| v[order[i]]),
                        std::array::from_fn(|i| tau[inputs[i]]),
                    )
                })
                .collect();
            let p = [0.0; m::NP];
            let mut out = [0.0; m::NU];
            let mut forces = [0.0; m::N_CONTACT_FORCES];
            let fd = best_ns(states.len(), |k| {
                let (q, u, w) = &states[k];
                m::u_dot(0.0, black_box(q), black_box(u), &p, black_box(w), &mut out).unwrap();
                black_box(&out);
            });
            let cf = best_ns(states.len(), |k| {
                let (q, u, w) = &states[k];
                m::contact_forces(0.0, black_box(q), black_box(u), &p, black_box(w), &mut forces).unwrap();
                black_box(&forces);
            });
            let (mut e_ddq, mut e_lambda) = (0.0f64, 0.0f64);
            for (s, (q, u, w)) in f["states"].as_array().unwrap().iter().zip(&states) {
                m::u_dot(0.0, q, u, &p, w, &mut out).unwrap();
                let mut ddq = vec![0.0; m::NU];
                order.iter().zip(&out).for_each(|(&i, &a)| ddq[i] = a);
                m::contact_forces(0.0, q, u, &p, w, &mut forces).unwrap();
                e_ddq = e_ddq.max(relative(&ddq, &numbers(&s["ddq"])));
                e_lambda = e_lambda.max(relative(&forces, &numbers(&s["lambda"])));
            }
            let md = run!(@derivatives m, states, p $(, $derivatives)?);
            println!("u_dot {fd:.1} contact_forces {cf:.1} manifold_derivatives {md:.1}");
            println!("ddq_error {e_ddq:.3e} lambda_error {e_lambda:.3e}");
        }
        run as fn(&Value)
    }};
}

mod modules {
    use super::*;
    include!(concat!(env!("OUT_DIR"), "/contacts.rs"));
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, module, fixture] = args.as_slice() else {
        eprintln!("usage: contacts <module> <fixture.json>");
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
