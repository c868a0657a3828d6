//! The hybrid runtime on the hand-written point mass ([`super::doc_ball`]), whose events and
//! impacts are known in closed form.

use super::doc_ball::{Free, Held};
use super::*;

const G: f64 = 9.81;

fn ball() -> Family {
    Family::new(
        FreeModel::new("flight", Free, &["P"]).unwrap(),
        vec![ContactSet::new("held", Held, &["P"], &[3]).unwrap()],
    )
    .unwrap()
}

fn run(start: &str, z0: f64, t_end: f64) -> HybridRun {
    HybridRun { q0: vec![0.3, -0.2, z0], u0: vec![0.5, 0.0, 0.0], t_end, samples: 21, ..HybridRun::new(start) }
}

/// Dropped from 1 m with 0.5 m/s sideways: the height is quadratic in time, which RK4
/// integrates exactly (to rounding), so the touchdown must be at sqrt(2 h / g) to the
/// bracket (1e-12 s) plus rounding (1e-15 s: heights of order 1 over speeds of order 4 m/s);
/// the plastic impact stops the mass (the held set has no speed left) and takes all of its
/// kinetic energy, ½ (0.5² + (g t)²) at t = sqrt(2 h / g), to 1e-11 relative (the located
/// time is up to 1e-12 s late, where the speed 4.4 m/s has grown by 1e-11 m/s, 2e-12 of it,
/// so of the energy 5e-12). Held, it stays exactly where it landed (no speed, no
/// acceleration: 1e-15 m allows for nothing but rounding).
#[test]
fn a_dropped_mass_lands_when_free_fall_says_and_loses_its_kinetic_energy() {
    let rec = simulate_hybrid(&ball(), &run("flight", 1.0, 1.0), &|_, _, _, _| {}).unwrap();
    assert_eq!(rec.events.len(), 1, "{:?}", rec.events);
    let e = &rec.events[0];
    let t_star = (2.0 / G).sqrt();
    assert!((e.t - t_star).abs() <= 1e-12 + 1e-15 && e.bracket <= 1e-12, "{} vs {t_star}", e.t);
    assert_eq!((e.from, e.to, e.touchdown.as_slice(), e.liftoff.len()), ("flight", "held", &["P"][..], 0));
    let expected = 0.5 * (0.25 + (G * t_star).powi(2));
    assert!((e.kinetic_before - expected).abs() <= 1e-11 * expected, "{} vs {expected}", e.kinetic_before);
    assert_eq!((e.u_after.clone(), e.kinetic_after), (vec![0.0; 3], 0.0));
    // Held after: every later sample at the landing point, at rest.
    let last = rec.q.len() - 1;
    assert_eq!(rec.set_names[rec.set[last]], "held");
    for k in 0..3 {
        assert!((rec.q[last][k] - e.q[k]).abs() <= 1e-15, "{:?} vs {:?}", rec.q[last], e.q);
    }
    assert!(rec.forces[last][2] == G && rec.kinetic[last] == 0.0);
}

/// Held at the ground and pushed up by `fz = 2 g t`: the normal force `g - fz` crosses zero
/// at t = 0.5 s exactly, where the mass lifts off with its speed unchanged (zero) and no
/// energy lost; then `z'' = 2 g (t - 1/2)` from rest takes it to `z = g (t - 1/2)^3 / 3`,
/// which RK4 integrates exactly (a cubic) up to rounding: 1e-12 m at t = 1, where the event's
/// own 1e-12 s moves `z` by far less (`z' = 0` at the event).
#[test]
fn a_mass_pushed_off_the_ground_lifts_when_its_normal_force_vanishes() {
    let mut r = run("held", 0.0, 1.0);
    r.u0 = vec![0.0; 3];
    let rec = simulate_hybrid(&ball(), &r, &|t, _, _, w| w[0] = 2.0 * G * t).unwrap();
    assert_eq!(rec.events.len(), 1, "{:?}", rec.events);
    let e = &rec.events[0];
    assert!((e.t - 0.5).abs() <= 1e-12 + 1e-15, "{}", e.t);
    assert_eq!((e.from, e.to, e.liftoff.as_slice(), e.energy_lost()), ("held", "flight", &["P"][..], 0.0));
    let z1 = G * 0.5f64.powi(3) / 3.0;
    let last = rec.q.len() - 1;
    assert!((rec.q[last][2] - z1).abs() <= 1e-12, "{} vs {z1}", rec.q[last][2]);
    assert!(rec.forces[last] == [0.0; 3], "no force in flight");
}

#[test]
fn bad_runs_and_families_are_refused_by_name() {
    let f = ball();
    let bad = |r: HybridRun| simulate_hybrid(&f, &r, &|_, _, _, _| {}).unwrap_err();
    assert_eq!(bad(run("hopping", 1.0, 1.0)), HybridError::UnknownSet { name: "hopping".into() });
    let mut r = run("flight", 1.0, 1.0);
    r.q0.pop();
    assert_eq!(bad(r), HybridError::Size { what: "q0", expected: 3, found: 2 });
    let mut r = run("flight", 1.0, 1.0);
    r.u0[1] = f64::NAN;
    assert!(matches!(bad(r), HybridError::Invalid { what, .. } if what == "u0[1]"));
    let r = HybridRun { event_tol: 0.0, ..run("flight", 1.0, 1.0) };
    assert!(matches!(bad(r), HybridError::Invalid { what, .. } if what == "event_tol"));
    assert_eq!(bad(run("flight", -0.1, 1.0)), HybridError::StartsBelowGround { contact: "P", height: -0.1 });
    let set = || ContactSet::new("held", Held, &["P"], &[3]).unwrap();
    let free = || FreeModel::new("flight", Free, &["P"]).unwrap();
    assert_eq!(Family::new(free(), vec![set(), set()]).err(), Some(HybridError::DuplicateSet { set: "held" }));
    let elsewhere = ContactSet::new("elsewhere", Held, &["Q"], &[3]).unwrap();
    assert_eq!(
        Family::new(free(), vec![elsewhere]).err(),
        Some(HybridError::UnknownFrame { set: "elsewhere", contact: "Q" })
    );
    assert_eq!(
        ContactSet::new("sole", Held, &["P"], &[6]).err().map(|e| e.to_string()),
        Some("contact `P` of set `sole` has 6 force components; only point contacts (3) are handled".into())
    );
    assert_eq!(
        FreeModel::new("flight", Free, &["P", "Q"]).err(),
        Some(HybridError::Size { what: "frames", expected: 1, found: 2 })
    );
}

/// The same drop under Dormand–Prince (checked every 10 ms, its steps its own): order five is
/// exact on the quadratic fall too, so the touchdown is at the free-fall time to the bracket
/// plus rounding, as under RK4.
#[test]
fn the_adaptive_integrator_locates_the_touchdown_as_well() {
    let r = HybridRun {
        method: crate::Method::Dopri5 { rtol: 1e-10, atol: 1e-12 },
        event_gap: 1e-2,
        ..run("flight", 1.0, 1.0)
    };
    let rec = simulate_hybrid(&ball(), &r, &|_, _, _, _| {}).unwrap();
    let t_star = (2.0 / G).sqrt();
    assert_eq!(rec.events.len(), 1);
    assert!((rec.events[0].t - t_star).abs() <= 1e-12 + 1e-15, "{} vs {t_star}", rec.events[0].t);
}

/// Held but pulled up by `fz = 2 g` from the start, the mass pulls the ground at once: it
/// lifts off at t0 (a zero-width event, no energy lost) and rises at `z'' = g`, so
/// `z(1) = g / 2` (RK4 exact on the quadratic, to 1e-12).
#[test]
fn a_start_set_whose_foot_already_pulls_lets_it_go_at_once() {
    let r = HybridRun { u0: vec![0.0; 3], ..run("held", 0.0, 1.0) };
    let rec = simulate_hybrid(&ball(), &r, &|_, _, _, w| w[0] = 2.0 * G).unwrap();
    assert_eq!(rec.events.len(), 1, "{:?}", rec.events);
    let e = &rec.events[0];
    assert_eq!((e.t, e.bracket, e.to, e.energy_lost()), (0.0, 0.0, "flight", 0.0));
    assert!((rec.q.last().unwrap()[2] - G / 2.0).abs() <= 1e-12, "{:?}", rec.q.last());
}

/// Kicked up by `fz = 1.5 g` for the first 20 ms of every 0.1 s, the mass hops: it lifts off
/// when a kick starts (the first at t0, where the held mass already pulls), rises, falls and
/// lands (a plastic touchdown) before the next. Two events a hop: a bound of 5 events stops
/// the run with the named error at the sixth, the third hop's landing, after 0.2 s.
#[test]
fn a_chattering_motion_is_stopped_at_its_event_bound() {
    let r = HybridRun { u0: vec![0.0; 3], max_events: 5, ..run("held", 0.0, 1.0) };
    let kick = |t: f64, _: &[f64], _: &[f64], w: &mut [f64]| w[0] = if (t / 0.1).fract() < 0.2 { 1.5 * G } else { 0.0 };
    let err = simulate_hybrid(&ball(), &r, &kick).unwrap_err();
    assert!(matches!(err, HybridError::TooManyEvents { events: 6, t } if t > 0.2 && t < 0.3), "{err:?}");
    // Unbounded, it hops on: eleven kicks (the last at t_end) and ten landings between.
    let rec = simulate_hybrid(&ball(), &HybridRun { max_events: MAX_EVENTS, ..r }, &kick).unwrap();
    assert_eq!(rec.events.len(), 21, "{:?}", rec.events.iter().map(|e| e.t).collect::<Vec<_>>());
}
