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
//! The error settles at 8e-5 rad, not zero: the torques are held for a whole 1 ms sample
//! while the trajectory moves on (a zero-order hold); at 2 kHz it is 4e-5 rad.
//!
//! usage: cargo run --release -p kane-examples --bin panda-tracking [-- --plot <file.svg>]
//! (stdout: `t, |e|_max, bound` every 10 ms as CSV; stderr: the summary).

use kane_robots::panda as m;

const OMEGA: f64 = 20.0;
const DT: f64 = 1e-3;
const SECONDS: f64 = 2.0;

/// The desired joint trajectory and its first two derivatives: a slow sine per joint around
/// a bent posture (fingers held still).
fn desired(t: f64) -> ([f64; m::NQ], [f64; m::NU], [f64; m::NU]) {
    let home = [0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8, 0.02, 0.02];
    let (mut q, mut v, mut a) = (home, [0.0; m::NU], [0.0; m::NU]);
    for j in 0..7 {
        let (amp, w) = (0.3, 1.0 + 0.2 * j as f64);
        q[j] += amp * (w * t).sin();
        v[j] = amp * w * (w * t).cos();
        a[j] = -amp * w * w * (w * t).sin();
    }
    (q, v, a)
}

fn control(t: f64, q: &[f64; m::NQ], u: &[f64; m::NU]) -> [f64; m::NW] {
    let (qd, vd, ad) = desired(t);
    let command: [f64; m::NU] =
        std::array::from_fn(|j| ad[j] + 2.0 * OMEGA * (vd[j] - u[j]) + OMEGA * OMEGA * (qd[j] - q[j]));
    let mut tau = [0.0; m::NW];
    m::inverse_dynamics(t, q, u, &command, &[], &mut tau).expect("finite torques");
    tau
}

/// `x' = (u, u')` of the state `x = (q, u)` under the torques `tau`.
fn rate(t: f64, x: &[f64; 2 * m::NU], tau: &[f64; m::NW]) -> [f64; 2 * m::NU] {
    let (q, u): ([f64; m::NQ], [f64; m::NU]) = (x[..m::NQ].try_into().unwrap(), x[m::NQ..].try_into().unwrap());
    let mut a = [0.0; m::NU];
    m::u_dot(t, &q, &u, &[], tau, &mut a).expect("finite accelerations");
    std::array::from_fn(|k| if k < m::NQ { u[k] } else { a[k - m::NQ] })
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
    let (q0, v0, _) = desired(0.0);
    let mut x = [0.0; 2 * m::NU];
    for j in 0..m::NU {
        x[j] = q0[j] + if j < 7 { 0.1 } else { 0.0 };
        x[m::NQ + j] = v0[j];
    }
    let mut worst_excess: f64 = 0.0;
    let steps = (SECONDS / DT).round() as usize;
    println!("t,error_max,bound");
    for k in 0..=steps {
        let t = k as f64 * DT;
        let (qd, _, _) = desired(t);
        let error = (0..m::NQ).map(|j| (x[j] - qd[j]).abs()).fold(0.0, f64::max);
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
        let (q, u) = (x[..m::NQ].try_into().unwrap(), x[m::NQ..].try_into().unwrap());
        let tau = control(t, &q, &u);
        let add = |x: &[f64; 2 * m::NU], k: &[f64; 2 * m::NU], h: f64| std::array::from_fn(|i| x[i] + h * k[i]);
        let k1 = rate(t, &x, &tau);
        let k2 = rate(t + DT / 2.0, &add(&x, &k1, DT / 2.0), &tau);
        let k3 = rate(t + DT / 2.0, &add(&x, &k2, DT / 2.0), &tau);
        let k4 = rate(t + DT, &add(&x, &k3, DT), &tau);
        x = std::array::from_fn(|i| x[i] + DT / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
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
