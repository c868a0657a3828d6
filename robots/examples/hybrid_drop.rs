//! Run time of kane-runtime's hybrid simulation on solo12: dropped level from 5 cm onto its
//! four feet (a touchdown, located to 1e-12 s, and a plastic impact), then standing under a
//! joint PD for the rest of one second; RK4 at 0.5 ms, events checked at every step, every
//! step and sample projected. The family is the one `tests/hybrid.rs` and the `solo12-drop`
//! example use (free, four feet, three feet, both diagonal pairs). Prints the best of 5 runs.
//!
//! usage: cargo run --release -p kane-robots --example hybrid_drop

use kane_robots::{
    solo12_floating as free, solo12_floating_diagonal as diagonal, solo12_floating_diagonal_fr_hl as other,
    solo12_floating_four_feet as four, solo12_floating_without_fl as without_fl,
    solo12_floating_without_fr as without_fr, solo12_floating_without_hl as without_hl,
    solo12_floating_without_hr as without_hr,
};
use kane_runtime::Method;
use kane_runtime::hybrid::{ContactSet, Family, FreeModel, HybridError, HybridRun, simulate_hybrid};
use std::time::Instant;

fn family() -> Result<Family, HybridError> {
    macro_rules! set {
        ($name:literal, $m:ident) => {
            ContactSet::new($name, $m::Model, &$m::CONTACTS, &$m::CONTACT_SIZES)?
        };
    }
    let sets = vec![
        set!("four_feet", four),
        set!("without_fl", without_fl),
        set!("without_fr", without_fr),
        set!("without_hl", without_hl),
        set!("without_hr", without_hr),
        set!("diagonal", diagonal),
        set!("diagonal_fr_hl", other),
    ];
    Family::new(FreeModel::new("flight", free::Model, &free::FRAMES)?, sets)
}

fn main() -> Result<(), HybridError> {
    let mut q0 = [0.0; free::NQ];
    q0[6] = 1.0;
    for leg in 0..4 {
        let sign = if leg < 2 { 1.0 } else { -1.0 };
        (q0[7 + 3 * leg + 1], q0[7 + 3 * leg + 2]) = (0.8 * sign, -1.6 * sign);
    }
    let reference = q0;
    let mut poses = [0.0; 12 * free::NF];
    free::forward_kinematics(0.0, &q0, &[], &mut poses).expect("kinematics");
    let lowest = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"]
        .iter()
        .map(|n| poses[12 * free::FRAMES.iter().position(|f| f == n).expect("a foot") + 2])
        .fold(f64::INFINITY, f64::min);
    q0[2] = 0.05 - lowest;
    let control = move |_: f64, q: &[f64], u: &[f64], w: &mut [f64]| {
        for j in 0..12 {
            w[6 + j] = 8.0 * (reference[7 + j] - q[7 + j]) - 0.15 * u[6 + j];
        }
    };
    let run = HybridRun {
        q0: q0.to_vec(),
        u0: vec![0.0; free::NU],
        t_end: 1.0,
        samples: 101,
        method: Method::Rk4 { dt: 5e-4 },
        event_gap: 5e-4,
        event_tol: 1e-12,
        ..HybridRun::new("flight")
    };
    let family = family()?;
    let (mut best, mut calls, mut events) = (f64::INFINITY, 0, 0);
    for _ in 0..5 {
        let started = Instant::now();
        let rec = simulate_hybrid(&family, &run, &control)?;
        best = best.min(started.elapsed().as_secs_f64());
        (calls, events) = (rec.rhs_calls, rec.events.len());
    }
    println!(
        "solo12 hybrid drop, 1 s simulated: best of 5 {:.1} ms, {calls} right-hand sides ({:.2} µs each, all costs included), {events} event(s)",
        best * 1e3,
        best * 1e6 / calls as f64
    );
    Ok(())
}
