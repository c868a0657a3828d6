//! Move the crane's load 2 m along the rail under PD control and report the sway, the cable
//! tension's generalized constraint force and how well the constraints hold.

use kane_example_own_model::{PARAMETERS, consistent_state, controller, crane, rk4_step};

fn main() -> Result<(), crane::EvalError> {
    let p = PARAMETERS;
    // Start at rest, the load pushed 0.3 m sideways (y) so the swing is 3D.
    let (mut q, mut u) = consistent_state(&p, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0);
    let (dt, target) = (1e-3, 2.0);
    let mut max_sway: f64 = 0.0;
    for step in 0..20_000 {
        let t = step as f64 * dt;
        let force = controller(&p, &q, &u, target);
        rk4_step(&mut q, &mut u, &p, force, t, dt)?;
        max_sway = max_sway.max((q[1] * q[1] + q[2] * q[2]).sqrt());
        if step % 2_000 == 1_999 {
            let mut fc = [0.0; crane::NU];
            let mut u_dot = [0.0; crane::NU];
            crane::u_dot(t, &q, &u, &p, &[force], &mut u_dot)?;
            crane::constraint_forces(t, &q, &u, &u_dot, &p, &[force], &mut fc)?;
            println!(
                "t = {:5.2} s  s = {:+.4} m  load (x, y) = ({:+.4}, {:+.4}) m  F = {:+9.3} N  F^c_vx = {:+9.3} N",
                t + dt,
                q[0],
                q[1],
                q[2],
                force,
                fc[1]
            );
        }
    }
    let mut residual = [0.0; crane::N_POSITION_CONSTRAINTS];
    crane::residual_position(20.0, &q, &p, &[0.0], &mut residual)?;
    println!(
        "largest swing radius {max_sway:.4} m; constraint residuals after 20 s: {:.1e} m^2, {:.1e} m",
        residual[0], residual[1]
    );
    Ok(())
}
