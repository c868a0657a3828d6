//! Computed-torque control of the Franka Panda: the arm tracks a joint-space trajectory with
//! the generated inverse dynamics as its feedforward and feedback linearization,
//!
//! ```text
//! tau = inverse_dynamics(q, u, q_d'' + Kd (q_d' - u) + Kp (q_d - q))
//! ```
//!
//! and the plant is the generated forward dynamics `u_dot`, integrated by classical RK4 at
//! 1 kHz (the controller's rate, torques held between samples). The arm starts 0.1 rad off
//! the trajectory in every joint. With the model exact, the error obeys
//! `e'' + Kd e' + Kp e = 0` (critically damped at `Kp = ω²`, `Kd = 2ω`, ω = 20 rad/s), so it
//! decays as `(1 + ω t) e^{-ω t}`: printed beside the simulated error as the check.
//!
//! The controller and the integrator are written once over kane-runtime's typed traits
//! (`InverseDynamics`, `Dynamics`) with nalgebra vectors, so they run on any generated robot
//! with `NQ = NU = NW`: `computed_torque::<kane_robots::ur5::Model, 6>` is the same code.
//!
//! The error settles at 8e-5 rad, not zero: the torques are held for a whole 1 ms sample
//! while the trajectory moves on (a zero-order hold); at 2 kHz it is 4e-5 rad.
//!
//! usage: cargo run --release -p kane-examples --bin panda-tracking [-- --plot <file.svg>]
//! (stdout: `t, |e|_max, bound` every 10 ms as CSV; stderr: the summary).

use kane_robots::panda as m;
use kane_runtime::EvalError;
use kane_runtime::typed::{Dynamics, InverseDynamics, Precision};
use nalgebra::SVector;

const OMEGA: f64 = 20.0;
const DT: f64 = 1e-3;
const SECONDS: f64 = 2.0;

/// Where a joint trajectory is at one instant: positions, rates, accelerations.
struct Reference<const N: usize> {
    q: SVector<f64, N>,
    v: SVector<f64, N>,
    a: SVector<f64, N>,
}

/// The desired joint trajectory: a slow sine per joint around a bent posture (fingers held
/// still).
fn desired(t: f64) -> Reference<{ m::NU }> {
    let home = SVector::from([0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8, 0.02, 0.02]);
    let (mut q, mut v, mut a) = (home, SVector::zeros(), SVector::zeros());
    for j in 0..7 {
        let (amp, w) = (0.3, 1.0 + 0.2 * j as f64);
        q[j] += amp * (w * t).sin();
        v[j] = amp * w * (w * t).cos();
        a[j] = -amp * w * w * (w * t).sin();
    }
    Reference { q, v, a }
}

/// The computed-torque law, written once for any generated robot whose coordinates are its
/// joint angles (`NQ = NU`) and whose inputs are the joints' efforts (`NW = NU`): the
/// efforts that give `a_d + Kd (v_d - u) + Kp (q_d - q)`, critically damped at `ω`.
fn computed_torque<M, const N: usize>(
    robot: &M,
    t: f64,
    (q, u): (&SVector<f64, N>, &SVector<f64, N>),
    d: &Reference<N>,
) -> Result<SVector<f64, N>, EvalError>
where
    M: InverseDynamics<N, N, 0, N> + Precision<Real = f64>,
{
    let command = d.a + (d.v - u) * (2.0 * OMEGA) + (d.q - q) * (OMEGA * OMEGA);
    robot.inverse_dynamics(t, q, u, &command, &SVector::zeros())
}

/// The plant: `(q', u') = (u, u'(q, u, τ))` of any such robot.
fn rate<M, const N: usize>(
    robot: &M,
    t: f64,
    (q, u): (&SVector<f64, N>, &SVector<f64, N>),
    tau: &SVector<f64, N>,
) -> Result<(SVector<f64, N>, SVector<f64, N>), EvalError>
where
    M: Dynamics<N, N, 0, N> + Precision<Real = f64>,
{
    Ok((*u, Dynamics::u_dot(robot, t, q, u, &SVector::zeros(), tau)?))
}

/// One classical RK4 step of `h` under the held efforts `tau`.
fn rk4_step<M, const N: usize>(
    robot: &M,
    t: f64,
    (q, u): (SVector<f64, N>, SVector<f64, N>),
    tau: &SVector<f64, N>,
    h: f64,
) -> Result<(SVector<f64, N>, SVector<f64, N>), EvalError>
where
    M: Dynamics<N, N, 0, N> + Precision<Real = f64>,
{
    let k1 = rate(robot, t, (&q, &u), tau)?;
    let k2 = rate(robot, t + h / 2.0, (&(q + k1.0 * (h / 2.0)), &(u + k1.1 * (h / 2.0))), tau)?;
    let k3 = rate(robot, t + h / 2.0, (&(q + k2.0 * (h / 2.0)), &(u + k2.1 * (h / 2.0))), tau)?;
    let k4 = rate(robot, t + h, (&(q + k3.0 * h), &(u + k3.1 * h)), tau)?;
    let step = |x: SVector<f64, N>, k: [SVector<f64, N>; 4]| x + (k[0] + k[1] * 2.0 + k[2] * 2.0 + k[3]) * (h / 6.0);
    Ok((step(q, [k1.0, k2.0, k3.0, k4.0]), step(u, [k1.1, k2.1, k3.1, k4.1])))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let plot = match args.as_slice() {
        [_] => None,
        [_, flag, path] if flag == "--plot" => Some(std::path::PathBuf::from(path)),
        _ => {
            eprintln!("usage: panda-tracking [--plot <file.svg>]");
            std::process::exit(2);
        }
    };
    let mut rows: Vec<[f64; 3]> = Vec::new();
    let start = desired(0.0);
    let offset = SVector::from_fn(|j, _| if j < 7 { 0.1 } else { 0.0 });
    let mut x = (start.q + offset, start.v);
    let mut worst_excess: f64 = 0.0;
    let steps = (SECONDS / DT).round() as usize;
    println!("t,error_max,bound");
    for k in 0..=steps {
        let t = k as f64 * DT;
        let d = desired(t);
        let error = (x.0 - d.q).amax();
        let bound = 0.1 * (1.0 + OMEGA * t) * (-OMEGA * t).exp();
        worst_excess = worst_excess.max(error - bound);
        if k % 10 == 0 {
            println!("{t:.3},{error:.3e},{bound:.3e}");
            rows.push([t, error, bound]);
        }
        if k == steps {
            eprintln!(
                "panda, computed torque at {:.0} Hz, ω = {OMEGA} rad/s: tracking error {error:.2e} rad after \
                 {SECONDS} s (from 0.1 rad); worst excess over the exact decay 0.1 (1 + ω t) e^(-ω t): {worst_excess:.2e} rad",
                1.0 / DT
            );
            break;
        }
        let stepped =
            computed_torque(&m::Model, t, (&x.0, &x.1), &d).and_then(|tau| rk4_step(&m::Model, t, x, &tau, DT));
        x = match stepped {
            Ok(x) => x,
            Err(e) => {
                eprintln!("panda-tracking: at t = {t}: {e}");
                std::process::exit(1);
            }
        };
    }
    if let Some(path) = plot {
        let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        let series = [
            ("max joint error [rad]", rows.iter().map(|r| r[1]).collect()),
            ("exact decay 0.1 (1 + ω t) e^(-ω t)", rows.iter().map(|r| r[2]).collect()),
        ];
        let title = "Panda, computed-torque tracking (generated inverse dynamics, 1 kHz)";
        if let Err(e) = kane_examples::plot::lines(&path, title, &t, &series) {
            eprintln!("plotting {}: {e}", path.display());
            std::process::exit(1);
        }
    }
}
