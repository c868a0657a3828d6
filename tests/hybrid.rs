//! kane-runtime's hybrid simulation on solo12: the floating robot dropped onto its feet,
//! landing, standing, lifting off, each event and impact checked against something the
//! hybrid code does not compute (free fall in closed form, the free module's Jacobians and
//! mass matrix, a bisection of its own over `kane_runtime::simulate`).

use kane_robots::{
    solo12_floating as free, solo12_floating_diagonal as diagonal, solo12_floating_diagonal_fr_hl as other,
    solo12_floating_four_feet as four, solo12_floating_without_fl as without_fl,
    solo12_floating_without_fr as without_fr, solo12_floating_without_hl as without_hl,
    solo12_floating_without_hr as without_hr,
};
use kane_runtime::hybrid::{
    ContactSet, Control, Family, FreeModel, HybridError, HybridRecord, HybridRun, simulate_hybrid,
};
use kane_runtime::{Method, Model};
use nalgebra::{DMatrix, DVector};

const G: f64 = 9.81;
const FEET: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];
/// RK4's step, checked for events at every step.
const DT: f64 = 5e-4;

/// solo12 free, on four feet, on three (each foot lifted in turn) and on each diagonal pair.
fn family() -> Family {
    macro_rules! set {
        ($name:literal, $m:ident) => {
            ContactSet::new($name, $m::Model, &$m::CONTACTS, &$m::CONTACT_SIZES).unwrap()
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
    Family::new(FreeModel::new("flight", free::Model, &free::FRAMES).unwrap(), sets).unwrap()
}

/// The family without the three-foot sets: a foot landing alone asks for a set it lacks.
fn pairs_only() -> Family {
    let sets = vec![
        ContactSet::new("four_feet", four::Model, &four::CONTACTS, &four::CONTACT_SIZES).unwrap(),
        ContactSet::new("diagonal", diagonal::Model, &diagonal::CONTACTS, &diagonal::CONTACT_SIZES).unwrap(),
    ];
    Family::new(FreeModel::new("flight", free::Model, &free::FRAMES).unwrap(), sets).unwrap()
}

/// The standing posture (knees bent, hind legs mirrored) with the base level, its origin at
/// height `z`.
fn posture(z: f64) -> [f64; free::NQ] {
    let mut q = [0.0; free::NQ];
    q[2] = z;
    q[6] = 1.0;
    for leg in 0..4 {
        let front = leg < 2;
        q[7 + 3 * leg + 1] = if front { 0.8 } else { -0.8 };
        q[7 + 3 * leg + 2] = if front { -1.6 } else { 1.6 };
    }
    q
}

/// The feet's world positions at `q` (the free module's forward kinematics).
fn feet(q: &[f64]) -> [[f64; 3]; 4] {
    let mut poses = [0.0; 12 * free::NF];
    free::forward_kinematics(0.0, q.try_into().unwrap(), &[], &mut poses).unwrap();
    FEET.map(|name| {
        let f = free::FRAMES.iter().position(|n| *n == name).unwrap();
        [poses[12 * f], poses[12 * f + 1], poses[12 * f + 2]]
    })
}

/// Joint PD to the standing posture (the base unactuated): zero effort while the robot keeps
/// that posture at rest, so a free fall from it stays rigid.
fn pd(kp: f64, kd: f64) -> impl Fn(f64, &[f64], &[f64], &mut [f64]) {
    let reference = posture(0.0);
    move |_, q, u, w| {
        for j in 0..12 {
            w[6 + j] = kp * (reference[7 + j] - q[7 + j]) - kd * u[6 + j];
        }
    }
}

/// The base dropped so that its feet start `height` above the ground, at rest.
fn drop_from(height: f64, base: [f64; 4], t_end: f64) -> HybridRun {
    let mut q0 = posture(0.0);
    q0[3..7].copy_from_slice(&base);
    let lowest = feet(&q0).iter().map(|f| f[2]).fold(f64::INFINITY, f64::min);
    q0[2] = height - lowest;
    HybridRun {
        q0: q0.to_vec(),
        u0: vec![0.0; free::NU],
        t_end,
        samples: 201,
        method: Method::Rk4 { dt: DT },
        event_gap: DT,
        event_tol: 1e-12,
        ..HybridRun::new("flight")
    }
}

/// The flat Jacobian rows of the feet's velocities (`3 × 4` rows, world axes) at `q`.
fn feet_jacobian(q: &[f64]) -> DMatrix<f64> {
    let mut jac = [0.0; 6 * free::NU * free::NF];
    free::frame_jacobian(0.0, q.try_into().unwrap(), &[], &mut jac).unwrap();
    let frames = FEET.map(|n| free::FRAMES.iter().position(|f| *f == n).unwrap());
    DMatrix::from_fn(12, free::NU, |r, c| jac[(6 * frames[r / 3] + r % 3) * free::NU + c])
}

fn mass_matrix(q: &[f64]) -> DMatrix<f64> {
    let mut m = [0.0; free::NU * free::NU];
    free::mass_matrix(0.0, q.try_into().unwrap(), &[], &mut m).unwrap();
    DMatrix::from_row_slice(free::NU, free::NU, &m)
}

fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Dropped level from 5 cm with zero joint effort in the posture, the robot falls rigidly
/// (uniform gravity moves no joint), so its feet reach the ground together at the free-fall
/// time `sqrt(2 h / g)`: the located touchdown must be within the bracket (1e-12 s) plus
/// rounding (heights of 0.05 m to 1e-16 over a landing speed near 1 m/s: 1e-15 s) of it, and
/// be one event of all four feet (their heights agree to rounding).
///
/// The impact is checked by [`check_impact`] (Pinocchio's `impulseDynamics` with restitution
/// 0 gives the same `u+` to 3.1e-16 relative: `tests/reference/hybrid_impact_pinocchio.py`,
/// optional), and the energy before it against free fall.
///
/// Then, standing under the PD: at every sample the normal forces are non-negative (bound:
/// 0, none may pull) and each foot is where it landed to 1e-9 m (projection at every sample,
/// as `simulate` does); the feet that landed never lift.
#[test]
fn solo12_dropped_onto_its_feet_lands_at_the_free_fall_time_and_stands() {
    let run = drop_from(0.05, [0.0, 0.0, 0.0, 1.0], 1.0);
    let family = family();
    let rec = simulate_hybrid(&family, &run, &pd(8.0, 0.15)).unwrap();
    assert_eq!(
        rec.events.len(),
        1,
        "{:#?}",
        rec.events.iter().map(|e| (e.t, &e.touchdown, &e.liftoff)).collect::<Vec<_>>()
    );
    let e = &rec.events[0];
    let t_star = (2.0 * 0.05 / G).sqrt();
    eprintln!("touchdown at {:.15} s, free fall {t_star:.15} s, bracket {:.1e}", e.t, e.bracket);
    assert!((e.t - t_star).abs() <= 1e-12 + 1e-15, "touchdown {} vs free fall {t_star}", e.t);
    assert_eq!((e.from, e.to, e.touchdown.as_slice()), ("flight", "four_feet", &FEET[..]));

    if let Some(path) = std::env::var_os("KANE_HYBRID_IMPACT_JSON") {
        // For tests/reference/hybrid_impact_pinocchio.py: Pinocchio's impulseDynamics here.
        let json = serde_json::json!({ "q": e.q, "u_minus": e.u_before, "u_plus": e.u_after });
        std::fs::write(path, json.to_string()).unwrap();
    }
    check_impact(e, &[0, 1, 2, 3]);
    // In rigid free fall every point moves at g t: the energy just before the impact, at the
    // located time, is ½ m (g t)², m the URDF's masses summed (the mass matrix's total mass
    // being checked against Pinocchio elsewhere): to 1e-12 relative, round-off of the sums.
    let free_fall = 0.5 * total_mass() * (G * e.t).powi(2);
    assert!((e.kinetic_before - free_fall).abs() <= 1e-12 * free_fall, "{} vs {free_fall}", e.kinetic_before);
    eprintln!(
        "kinetic energy {:.6} J before (free fall: {free_fall:.6} J, {:.1e} relative off), {:.6} J after: {:.6} J lost",
        e.kinetic_before,
        (e.kinetic_before - free_fall).abs() / free_fall,
        e.kinetic_after,
        e.energy_lost()
    );
    check_stance(&rec, e.t, &feet(&e.q));
}

/// The plastic impact of a touchdown `e` onto a set holding the feet `held` (indices into
/// [`FEET`]), checked with the free module's Jacobians and mass matrix (not the set's
/// `impact`): the held feet still after it (`J u+ = 0`), the change of momentum an impulse at
/// them (in the range of `J^T`: the least-squares residual), and the energy lost
/// `½ |u- - u+|_M^2 ≥ 0` (the plastic impact is the inertia metric's orthogonal projection
/// onto `J u = 0`). These three determine `u+`. Each to 1e-13 of its scale (`|u-|`, the
/// impulse, the energy before): round-off, measured 4e-18 to 1.4e-15, the bound leaving a
/// few hundred ulps for the solve through `C^T M C` (light legs on a heavy base) to round
/// differently elsewhere.
fn check_impact(e: &kane_runtime::hybrid::Event, held: &[usize]) {
    let rows: Vec<usize> = held.iter().flat_map(|&f| 3 * f..3 * f + 3).collect();
    let j = feet_jacobian(&e.q).select_rows(&rows);
    let (um, up) = (DVector::from_column_slice(&e.u_before), DVector::from_column_slice(&e.u_after));
    let m = mass_matrix(&e.q);
    let impulse = &m * (&up - &um);
    let lambda = (&j * j.transpose()).lu().solve(&(&j * &impulse)).unwrap();
    let (foot_speed, off_feet) = ((&j * &up).amax(), (&impulse - j.transpose() * lambda).amax());
    let lost = 0.5 * (&um - &up).dot(&(&m * (&um - &up)));
    eprintln!(
        "touchdown of {:?} at {:.9} s into {}: feet at {:.1e} of |u-|, momentum off the feet {:.1e} of the impulse, \
         energy lost {:.3e} J, off ½|Δu|²_M by {:.1e} of the energy",
        e.touchdown,
        e.t,
        e.to,
        foot_speed / um.amax(),
        off_feet / impulse.amax(),
        e.energy_lost(),
        (e.energy_lost() - lost).abs() / e.kinetic_before
    );
    assert!(foot_speed <= 1e-13 * um.amax(), "feet move after the impact: {foot_speed:e}");
    assert!(off_feet <= 1e-13 * impulse.amax(), "momentum changed off the feet: {off_feet:e}");
    assert!(e.energy_lost() >= 0.0, "{}", e.energy_lost());
    assert!((e.energy_lost() - lost).abs() <= 1e-13 * e.kinetic_before, "{} vs {lost}", e.energy_lost());
}

/// The normal forces non-negative and the stance feet at their landing points, at every
/// sample after `t_land`.
fn check_stance(rec: &HybridRecord, t_land: f64, anchors: &[[f64; 3]; 4]) {
    let (mut drift, mut least) = (0.0f64, f64::INFINITY);
    for k in (0..rec.t.len()).filter(|&k| rec.t[k] > t_land) {
        assert_eq!(rec.set_names[rec.set[k]], "four_feet", "t = {}", rec.t[k]);
        let at = feet(&rec.q[k]);
        for f in 0..4 {
            drift = drift.max(max_abs((0..3).map(|i| at[f][i] - anchors[f][i])));
            least = least.min(rec.forces[k][3 * f + 2]);
        }
    }
    eprintln!("stance: feet within {drift:.1e} m of where they landed, least normal force {least:.4} N");
    assert!(drift <= 1e-9, "a stance foot moved {drift:e} m");
    assert!(least >= 0.0, "a foot pulls the ground: {least} N");
}

/// The robot's mass from the URDF's `<mass value=..>` entries (read here, not by kane).
fn total_mass() -> f64 {
    let urdf = std::fs::read_to_string(xtask::workspace_root().join("robots/urdf/solo12.urdf")).unwrap();
    urdf.split("<mass value=\"").skip(1).map(|s| s.split('"').next().unwrap().parse::<f64>().unwrap()).sum()
}

/// Tilted (roll 0.1 rad, pitch 0.05 rad), one foot is lowest and lands alone: the family
/// (here four feet and one diagonal pair) has no set of one foot, so the run stops at that touchdown with `NoContactSet` naming it, at
/// the lowest foot's free-fall time (within the bracket plus rounding, as above).
#[test]
fn a_tilted_drop_lands_on_one_foot_and_names_the_set_it_lacks() {
    let (roll, pitch) = (0.1f64, 0.05f64);
    let (sr, cr, sp, cp) = ((roll / 2.0).sin(), (roll / 2.0).cos(), (pitch / 2.0).sin(), (pitch / 2.0).cos());
    let base = [sr * cp, cr * sp, -sr * sp, cr * cp]; // x y z w of Ry(pitch) Rx(roll)
    let run = drop_from(0.02, base, 0.5);
    let heights = feet(&run.q0).map(|f| f[2]);
    let lowest = (0..4).min_by(|&a, &b| heights[a].total_cmp(&heights[b])).unwrap();
    let err = simulate_hybrid(&pairs_only(), &run, &pd(8.0, 0.15)).unwrap_err();
    let t_star = (2.0 * 0.02 / G).sqrt();
    match err {
        HybridError::NoContactSet { t, contacts } => {
            assert_eq!(contacts, [FEET[lowest]]);
            assert!((t - t_star).abs() <= 1e-12 + 1e-15, "{t} vs {t_star}");
        }
        other => panic!("{other:?}"),
    }
}

/// Standing on four feet, the robot folds the knees of its FL and HR legs (the PD's reference
/// moves 0.6 rad over 0.1–0.3 s): those feet unload and lift off, one after the other (the
/// robot is nearly but not exactly symmetric under the half turn about the vertical that
/// swaps them: its shoulders' products of inertia are mirrored left to right), through the
/// three-foot set without the first, to the other diagonal pair, which keeps its feet where
/// they stood. A lift-off is no impact: the speeds pass unchanged (exactly), no energy lost.
///
/// The first lift-off's time is checked against a bisection of the test's own, to 1e-13 s,
/// on the smallest normal force of the four-foot module's `contact_forces` along an RK4
/// integration of its own (the module's `q_dot`, `u_dot`, the same steps, projected before
/// each as the runtime does): both bracket one crossing of one function of one motion, so
/// they agree to the hybrid run's bracket, 1e-12 s, plus the functions' rounding (1e-12 N
/// over a rate of some N/s: 1e-12 s). Every recorded normal force is non-negative; the
/// stance feet stay within 1e-9 m of where they stood; the lifted feet are off the ground at
/// the end.
#[test]
fn folding_a_diagonal_pair_of_legs_lifts_those_feet_when_their_normal_forces_vanish() {
    let q0 = posture(0.0);
    let z = -feet(&q0).iter().map(|f| f[2]).fold(f64::INFINITY, f64::min);
    let q0 = posture(z);
    let control = {
        let pd = pd(8.0, 0.15);
        move |t: f64, q: &[f64], u: &[f64], w: &mut [f64]| {
            pd(t, q, u, w);
            let s = ((t - 0.1) / 0.2).clamp(0.0, 1.0);
            let fold = 0.6 * s * s * (3.0 - 2.0 * s);
            // The knees (KFE) of FL (joint 2) and HR (joint 11): further bent, each its way.
            w[6 + 2] -= 8.0 * fold;
            w[6 + 11] += 8.0 * fold;
        }
    };
    let run = HybridRun {
        q0: q0.to_vec(),
        u0: vec![0.0; free::NU],
        t_end: 0.6,
        samples: 121,
        method: Method::Rk4 { dt: DT },
        event_gap: DT,
        ..HybridRun::new("four_feet")
    };
    let rec = simulate_hybrid(&family(), &run, &control).unwrap();
    let steps: Vec<_> = rec.events.iter().map(|e| (e.from, e.to, e.liftoff.clone(), e.touchdown.len())).collect();
    eprintln!("events at {:?}: {steps:?}", rec.events.iter().map(|e| e.t).collect::<Vec<_>>());
    let lifted: Vec<&str> = rec.events.iter().flat_map(|e| e.liftoff.clone()).collect();
    assert!(rec.events.iter().all(|e| e.touchdown.is_empty()), "{steps:?}");
    assert!(lifted.len() == 2 && lifted.contains(&"FL_FOOT") && lifted.contains(&"HR_FOOT"), "{steps:?}");
    assert_eq!((rec.events[0].from, rec.events.last().unwrap().to), ("four_feet", "diagonal_fr_hl"));
    for e in &rec.events {
        assert_eq!((&e.u_after, e.energy_lost()), (&e.u_before, 0.0));
    }
    let (standing, last) = (feet(&q0), rec.t.len() - 1);
    let mut drift = 0.0f64;
    for k in 0..rec.t.len() {
        assert!(rec.forces[k].chunks(3).all(|f| f[2] >= 0.0), "t = {}: {:?}", rec.t[k], rec.forces[k]);
        let at = feet(&rec.q[k]);
        for f in [1, 2] {
            drift = drift.max(max_abs((0..3).map(|i| at[f][i] - standing[f][i])));
        }
    }
    eprintln!(
        "FR and HL within {drift:.1e} m of where they stood; FL, HR at {:?} m at the end",
        [rec.heights[last][0], rec.heights[last][3]]
    );
    assert!(drift <= 1e-9, "{drift:e}");
    assert!(rec.heights[last][0] > 0.0 && rec.heights[last][3] > 0.0, "{:?}", rec.heights[last]);
    let t = rec.events[0].t;

    let reference = Reference {
        anchors: feet(&q0).iter().flatten().copied().collect(),
        perm: free::SPEEDS.iter().map(|s| four::SPEEDS.iter().position(|x| x == s).unwrap()).collect(),
        control: &control,
    };
    let grid = ((t - 10.0 * DT) / DT).floor() * DT;
    let x0: Vec<f64> = q0.iter().copied().chain([0.0; four::NU]).collect();
    let x_grid = reference.integrate(0.0, &x0, grid);
    let least = |tau: f64| reference.least_normal_force(tau, &reference.integrate(grid, &x_grid, tau));
    let (mut lo, mut hi) = (grid, grid + 20.0 * DT);
    assert!(least(lo) > 0.0 && least(hi) <= 0.0, "the reference brackets the crossing");
    while hi - lo > 1e-13 {
        let mid = 0.5 * (lo + hi);
        if least(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    eprintln!("lift-off located at {t:.15} s, the reference's bracket [{lo:.15}, {hi:.15}]");
    assert!((t - hi).abs() <= 1e-12 + 1e-13, "{t} vs {hi}");
}

/// The four-foot module integrated by the test itself: classical RK4 at [`DT`], the state
/// normalized and projected before each step, the controller's inputs at every stage.
struct Reference<'a> {
    anchors: Vec<f64>,
    /// `perm[i]`: where the free model's speed `i` is in the four-foot module's `u`.
    perm: Vec<usize>,
    control: Control<'a>,
}

impl Reference<'_> {
    fn inputs(&self, t: f64, x: &[f64]) -> Vec<f64> {
        let (q, u) = x.split_at(four::NQ);
        let family_u: Vec<f64> = self.perm.iter().map(|&j| u[j]).collect();
        let mut w = vec![0.0; four::NW];
        (self.control)(t, q, &family_u, &mut w);
        w
    }

    fn rate(&self, t: f64, x: &[f64]) -> Vec<f64> {
        let (q, u) = x.split_at(four::NQ);
        let w = self.inputs(t, x);
        let mut dx = vec![0.0; x.len()];
        let (dq, du) = dx.split_at_mut(four::NQ);
        four::Model.q_dot(t, q, u, &self.anchors, &w, dq).unwrap();
        four::Model.u_dot(t, q, u, &self.anchors, &w, du).unwrap();
        dx
    }

    fn integrate(&self, t0: f64, x0: &[f64], t1: f64) -> Vec<f64> {
        let (mut t, mut x) = (t0, x0.to_vec());
        while t < t1 {
            let h = DT.min(t1 - t);
            if !(h > f64::EPSILON * t.abs().max(1.0)) {
                break;
            }
            four::Model.normalize(&mut x[..four::NQ]);
            let w = self.inputs(t, &x);
            kane_runtime::project(&four::Model, t, &mut x, &self.anchors, &w);
            let at = |x: &[f64], k: &[f64], c: f64| x.iter().zip(k).map(|(a, b)| a + c * b).collect::<Vec<_>>();
            let k1 = self.rate(t, &x);
            let k2 = self.rate(t + 0.5 * h, &at(&x, &k1, 0.5 * h));
            let k3 = self.rate(t + 0.5 * h, &at(&x, &k2, 0.5 * h));
            let k4 = self.rate(t + h, &at(&x, &k3, h));
            for i in 0..x.len() {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t = if t1 - (t + h) <= f64::EPSILON * t1.abs().max(1.0) { t1 } else { t + h };
        }
        x
    }

    fn least_normal_force(&self, t: f64, x: &[f64]) -> f64 {
        let (q, u) = x.split_at(four::NQ);
        let w: [f64; four::NW] = self.inputs(t, x).try_into().unwrap();
        let mut f = [0.0; four::N_CONTACT_FORCES];
        let p: [f64; four::NP] = self.anchors.clone().try_into().unwrap();
        four::contact_forces(t, q.try_into().unwrap(), u.try_into().unwrap(), &p, &w, &mut f).unwrap();
        (0..4).map(|k| f[3 * k + 2]).fold(f64::INFINITY, f64::min)
    }
}

/// A step in place: FL and HR fold their knees and unfold them (0.6 rad and back over
/// 0.1–0.5 s), so those feet lift off and land again, one after the other, through the
/// three-foot sets, back onto four feet. Every touchdown's plastic impact is checked by
/// [`check_impact`] over the feet of its new set; every recorded normal force is
/// non-negative.
#[test]
fn a_diagonal_pair_steps_and_lands_through_the_three_foot_sets() {
    let q0 = posture(0.0);
    let z = -feet(&q0).iter().map(|f| f[2]).fold(f64::INFINITY, f64::min);
    let q0 = posture(z);
    let control = {
        let pd = pd(8.0, 0.15);
        move |t: f64, q: &[f64], u: &[f64], w: &mut [f64]| {
            pd(t, q, u, w);
            let s = ((t - 0.1) / 0.4).clamp(0.0, 1.0);
            let fold = 0.6 * (std::f64::consts::PI * s).sin().powi(2);
            w[6 + 2] -= 8.0 * fold;
            w[6 + 11] += 8.0 * fold;
        }
    };
    let run = HybridRun {
        q0: q0.to_vec(),
        u0: vec![0.0; free::NU],
        t_end: 0.9,
        samples: 181,
        method: Method::Rk4 { dt: DT },
        event_gap: DT,
        ..HybridRun::new("four_feet")
    };
    let rec = simulate_hybrid(&family(), &run, &control).unwrap();
    let steps: Vec<_> = rec.events.iter().map(|e| (e.t, e.to, e.touchdown.clone(), e.liftoff.clone())).collect();
    eprintln!("{steps:#?}");
    let landed: Vec<&str> = rec.events.iter().flat_map(|e| e.touchdown.clone()).collect();
    assert!(landed.len() == 2 && landed.contains(&"FL_FOOT") && landed.contains(&"HR_FOOT"), "{steps:?}");
    assert_eq!(rec.set_names[*rec.set.last().unwrap()], "four_feet");
    for e in rec.events.iter().filter(|e| !e.touchdown.is_empty()) {
        let held: Vec<usize> = (0..4).filter(|&f| family_set_holds(e.to, FEET[f])).collect();
        check_impact(e, &held);
    }
    for k in 0..rec.t.len() {
        assert!(rec.forces[k].chunks(3).all(|f| f[2] >= 0.0), "t = {}: {:?}", rec.t[k], rec.forces[k]);
    }
}

/// Whether the family's set `set` holds `foot` (the sets' names say it).
fn family_set_holds(set: &str, foot: &str) -> bool {
    let short = foot.trim_end_matches("_FOOT").to_lowercase();
    match set {
        "four_feet" => true,
        "diagonal" => ["fl", "hr"].contains(&short.as_str()),
        "diagonal_fr_hl" => ["fr", "hl"].contains(&short.as_str()),
        s => s.strip_prefix("without_").is_some_and(|lifted| lifted != short),
    }
}
