//! Solo-12 dropped onto its feet from 5 cm, standing, then stepping in place: kane-runtime's
//! hybrid simulation (`kane_runtime::hybrid`) over the generated modules of kane-robots, the
//! robot free in flight (`solo12_floating`) and held by the feet on the ground: four
//! (`solo12_floating_four_feet`), three (`_without_fl`, ...) or a diagonal pair (`_diagonal`,
//! `_diagonal_fr_hl`).
//!
//! Touchdowns and lift-offs are located by bisection to 1e-12 s; a landing is a plastic
//! impact (the feet stop, the legs give: `u+ = C (C^T M C)^{-1} C^T M u-`), whose
//! kinetic-energy loss is reported. The controller is a joint PD to the standing posture
//! plus, on each grounded leg, its share of the static balance's joint torques (gravity
//! compensation: the efforts that, with the feet's minimum-norm forces, hold the posture
//! against gravity on four feet, scaled by 4 / the feet grounded), no effort on the base.
//! From 0.6 s the diagonal pairs take turns folding their knees for 0.25 s (a trot in place):
//! each fold lifts a pair off and puts it down again. RK4 at 0.5 ms, every step checked for
//! events, every step and sample projected onto the active set's constraints.
//!
//! usage: cargo run --release -p kane-examples --bin solo12-drop [-- --out <dir>]
//! (default `out/solo12-drop`: `solo12_drop.csv`, `base_height.svg`, `normal_forces.svg`,
//! `energy.svg`; stderr: the events and a summary).

use kane_robots::{
    solo12_floating as free, solo12_floating_diagonal as diagonal, solo12_floating_diagonal_fr_hl as other,
    solo12_floating_four_feet as four, solo12_floating_without_fl as without_fl,
    solo12_floating_without_fr as without_fr, solo12_floating_without_hl as without_hl,
    solo12_floating_without_hr as without_hr,
};
use kane_runtime::Method;
use kane_runtime::hybrid::{ContactSet, Family, FreeModel, HybridRecord, HybridRun, simulate_hybrid};
use nalgebra::{DMatrix, DVector};
use std::path::{Path, PathBuf};

const FEET: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];
const KP: f64 = 8.0;
const KD: f64 = 0.15;
const DROP: f64 = 0.05;
const STEPS_FROM: f64 = 0.6;
const STEP: f64 = 0.25;
const FOLDS: f64 = 2.0;

/// The standing posture: knees bent, hind legs mirrored, the base level at height `z`.
fn posture(z: f64) -> [f64; free::NQ] {
    let mut q = [0.0; free::NQ];
    (q[2], q[6]) = (z, 1.0);
    for leg in 0..4 {
        let sign = if leg < 2 { 1.0 } else { -1.0 };
        (q[7 + 3 * leg + 1], q[7 + 3 * leg + 2]) = (0.8 * sign, -1.6 * sign);
    }
    q
}

/// The feet's frame indices in the free module's kinematics.
fn foot_frames() -> [usize; 4] {
    FEET.map(|n| free::FRAMES.iter().position(|f| *f == n).expect("a frame of the robot"))
}

/// The feet's heights at `q`.
fn foot_heights(q: &[f64; free::NQ]) -> Result<[f64; 4], kane_runtime::EvalError> {
    let mut poses = [0.0; 12 * free::NF];
    free::forward_kinematics(0.0, q, &[], &mut poses)?;
    Ok(foot_frames().map(|f| poses[12 * f + 2]))
}

/// The joint torques of the static balance at `q`: `g = tau + J^T f` with no effort on the
/// base, `f` the feet's minimum-norm forces carrying the base's share of gravity `g`.
fn balance_torques(q: &[f64; free::NQ]) -> Result<[f64; 12], String> {
    let mut gravity = [0.0; free::NU];
    free::gravity(0.0, q, &[], &mut gravity).map_err(|e| e.to_string())?;
    let mut jac = [0.0; 6 * free::NU * free::NF];
    free::frame_jacobian(0.0, q, &[], &mut jac).map_err(|e| e.to_string())?;
    let (nu, frames) = (free::NU, foot_frames());
    let j = DMatrix::from_fn(12, nu, |r, c| jac[(6 * frames[r / 3] + r % 3) * nu + c]);
    let jb = j.columns(0, 6).into_owned();
    let share = (jb.transpose() * &jb).lu().solve(&DVector::from_column_slice(&gravity[..6]));
    let lambda = &jb * share.ok_or("the feet do not carry the base")?;
    let tau = DVector::from_column_slice(&gravity) - j.transpose() * lambda;
    Ok(std::array::from_fn(|k| tau[6 + k]))
}

fn family() -> Result<Family, kane_runtime::hybrid::HybridError> {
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

/// How far the knees of each leg are folded at `t` (rad): the pairs FL–HR and FR–HL in turn,
/// 0.25 s each from 0.6 s, four folds.
fn fold(t: f64) -> [f64; 4] {
    let phase = (t - STEPS_FROM) / STEP;
    if !(0.0..FOLDS).contains(&phase) {
        return [0.0; 4];
    }
    let lift = 0.6 * (std::f64::consts::PI * phase.fract()).sin().powi(2);
    if (phase as usize).is_multiple_of(2) { [lift, 0.0, 0.0, lift] } else { [0.0, lift, lift, 0.0] }
}

fn run() -> Result<(HybridRecord, PathBuf), String> {
    let args: Vec<String> = std::env::args().collect();
    let out = match args.as_slice() {
        [_] => PathBuf::from("out/solo12-drop"),
        [_, flag, dir] if flag == "--out" => PathBuf::from(dir),
        _ => return Err("usage: solo12-drop [--out <dir>]".into()),
    };
    let reference = posture(0.0);
    let lowest = foot_heights(&reference).map_err(|e| e.to_string())?.into_iter().fold(f64::INFINITY, f64::min);
    let standing = posture(-lowest);
    let feedforward = balance_torques(&standing)?;
    let control = move |t: f64, q: &[f64], u: &[f64], w: &mut [f64]| {
        let q: &[f64; free::NQ] = q.try_into().expect("the family's coordinates");
        let grounded = foot_heights(q).map_or([false; 4], |h| h.map(|z| z <= 1e-9));
        let n = grounded.iter().filter(|g| **g).count().max(1) as f64;
        let folded = fold(t);
        for j in 0..12 {
            let leg = j / 3;
            let mut target = reference[7 + j];
            if j % 3 == 2 {
                // The knee: the front legs fold towards negative angles, the hind ones positive.
                target += if leg < 2 { -folded[leg] } else { folded[leg] };
            }
            let ff = if grounded[leg] { feedforward[j] * 4.0 / n } else { 0.0 };
            w[6 + j] = KP * (target - q[7 + j]) - KD * u[6 + j] + ff;
        }
    };
    let mut q0 = standing;
    q0[2] += DROP;
    let run = HybridRun {
        q0: q0.to_vec(),
        u0: vec![0.0; free::NU],
        t_end: 2.0,
        samples: 2001,
        method: Method::Rk4 { dt: 5e-4 },
        event_gap: 5e-4,
        event_tol: 1e-12,
        ..HybridRun::new("flight")
    };
    let family = family().map_err(|e| e.to_string())?;
    let started = std::time::Instant::now();
    let rec = simulate_hybrid(&family, &run, &control).map_err(|e| e.to_string())?;
    eprintln!(
        "simulated {} s in {:.2} s ({} right-hand sides)",
        run.t_end,
        started.elapsed().as_secs_f64(),
        rec.rhs_calls
    );
    Ok((rec, out))
}

fn write_outputs(rec: &HybridRecord, out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(out)?;
    let mut csv = String::from("t,set,base_z,fn_FL,fn_FR,fn_HL,fn_HR,kinetic,potential,total\n");
    for k in 0..rec.t.len() {
        let f = |c: usize| rec.forces[k][3 * c + 2];
        let (kin, pot) = (rec.kinetic[k], rec.potential[k]);
        csv += &format!(
            "{:.4},{},{:.6},{:.5},{:.5},{:.5},{:.5},{:.6},{:.6},{:.6}\n",
            rec.t[k],
            rec.set_names[rec.set[k]],
            rec.q[k][2],
            f(0),
            f(1),
            f(2),
            f(3),
            kin,
            pot,
            kin + pot
        );
    }
    std::fs::write(out.join("solo12_drop.csv"), csv)?;
    let column = |g: &dyn Fn(usize) -> f64| (0..rec.t.len()).map(g).collect::<Vec<f64>>();
    let base = [("base height [m]", column(&|k| rec.q[k][2]))];
    let title = "Solo-12 dropped from 5 cm, standing, trotting in place: base height";
    kane_examples::plot::lines(&out.join("base_height.svg"), title, &rec.t, &base)?;
    let forces: Vec<(&str, Vec<f64>)> = (0..4).map(|c| (FEET[c], column(&|k| rec.forces[k][3 * c + 2]))).collect();
    kane_examples::plot::lines(&out.join("normal_forces.svg"), "Normal contact forces [N]", &rec.t, &forces)?;
    let v0 = rec.potential[0];
    let energy = [
        ("kinetic [J]", rec.kinetic.clone()),
        ("potential - V(0) [J]", column(&|k| rec.potential[k] - v0)),
        ("total - V(0) [J]", column(&|k| rec.kinetic[k] + rec.potential[k] - v0)),
    ];
    kane_examples::plot::lines(&out.join("energy.svg"), "Energy (the impact takes a step out of it)", &rec.t, &energy)?;
    Ok(())
}

fn main() -> std::process::ExitCode {
    let (rec, out) = match run() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("solo12-drop: {e}");
            return std::process::ExitCode::FAILURE;
        }
    };
    for e in &rec.events {
        eprintln!(
            "t = {:.12} s: {} -> {} (touchdown {:?}, lift-off {:?}), kinetic energy {:.5} -> {:.5} J, {:.5} J lost",
            e.t,
            e.from,
            e.to,
            e.touchdown,
            e.liftoff,
            e.kinetic_before,
            e.kinetic_after,
            e.energy_lost()
        );
    }
    let last = rec.t.len() - 1;
    let least = (0..rec.t.len())
        .filter(|&k| rec.set_names[rec.set[k]] != "flight")
        .flat_map(|k| (0..4).map(move |c| (k, c)))
        .map(|(k, c)| rec.forces[k][3 * c + 2])
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "at t = {} s: set {}, base at {:.4} m, normal forces {:.3?} N; least normal force in stance {least:.3} N",
        rec.t[last],
        rec.set_names[rec.set[last]],
        rec.q[last][2],
        (0..4).map(|c| rec.forces[last][3 * c + 2]).collect::<Vec<_>>()
    );
    if let Err(e) = write_outputs(&rec, &out) {
        eprintln!("solo12-drop: writing {}: {e}", out.display());
        return std::process::ExitCode::from(3);
    }
    eprintln!("wrote {}", out.display());
    std::process::ExitCode::SUCCESS
}
