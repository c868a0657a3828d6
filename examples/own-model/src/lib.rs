//! An overhead crane derived by this crate's `build.rs` (see there for the model), and a PD
//! controller that moves its load.

/// The generated equations of motion.
pub mod crane {
    include!(concat!(env!("OUT_DIR"), "/crane.rs"));
}

/// `M, m, m_w, J, r, L, g, k1, c1` (SI units): a 50 kg trolley, a 200 kg load on 3 m of cable.
pub const PARAMETERS: [f64; crane::NP] = [50.0, 200.0, 5.0, 0.05, 0.1, 3.0, 9.81, 100.0, 20.0];

/// A state on the constraints: the load hangs at `(x, y)` off the vertical, the trolley at `s`,
/// with independent speeds `v, vx, vy`; `z`, `phi`, `vz`, `omega` from the constraints.
pub fn consistent_state(
    p: &[f64; crane::NP],
    s: f64,
    x: f64,
    y: f64,
    v: f64,
    vx: f64,
    vy: f64,
) -> ([f64; 5], [f64; 5]) {
    let (r, l) = (p[4], p[5]);
    let z = -(l * l - x * x - y * y).sqrt();
    ([s, x, y, z, -s / r], [v, vx, vy, -(x * vx + y * vy) / z, -v / r])
}

/// The trolley's force towards `target`: PD feedback plus the spring's pull at the target
/// (`k1 = p[7]`), so the trolley settles there.
pub fn controller(p: &[f64; crane::NP], q: &[f64; crane::NQ], u: &[f64; crane::NU], target: f64) -> f64 {
    let (kp, kd) = (400.0, 300.0);
    p[7] * target + kp * (target - q[0]) - kd * u[0]
}

/// One classical Runge-Kutta step of the full-order equations `q' = C u + D`, `u'` (Eq. 19).
pub fn rk4_step(
    q: &mut [f64; crane::NQ],
    u: &mut [f64; crane::NU],
    p: &[f64; crane::NP],
    force: f64,
    t: f64,
    dt: f64,
) -> Result<(), crane::EvalError> {
    let w = [force];
    let f = |q: &[f64; crane::NQ],
             u: &[f64; crane::NU]|
     -> Result<([f64; crane::NQ], [f64; crane::NU]), crane::EvalError> {
        let (mut qd, mut ud) = ([0.0; crane::NQ], [0.0; crane::NU]);
        crane::q_dot(t, q, u, p, &w, &mut qd)?;
        crane::u_dot(t, q, u, p, &w, &mut ud)?;
        Ok((qd, ud))
    };
    let shift = |x: &[f64; 5], d: &[f64; 5], h: f64| -> [f64; 5] { std::array::from_fn(|i| x[i] + h * d[i]) };
    let (k1q, k1u) = f(q, u)?;
    let (k2q, k2u) = f(&shift(q, &k1q, dt / 2.0), &shift(u, &k1u, dt / 2.0))?;
    let (k3q, k3u) = f(&shift(q, &k2q, dt / 2.0), &shift(u, &k2u, dt / 2.0))?;
    let (k4q, k4u) = f(&shift(q, &k3q, dt), &shift(u, &k3u, dt))?;
    for i in 0..5 {
        q[i] += dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
        u[i] += dt / 6.0 * (k1u[i] + 2.0 * k2u[i] + 2.0 * k3u[i] + k4u[i]);
    }
    Ok(())
}
