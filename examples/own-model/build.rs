//! An overhead crane, derived from scratch the way a user writes their own machine.
//!
//! A trolley of mass `M` runs along the rail (`N.x`), held by a spring `k1` to the rail's end
//! and a damper `c1`, driven by the force `F`. Its wheel (radius `r`, inertia `J` about the
//! axle) rolls without slipping: `s + r phi = 0`. A load of mass `m` hangs from the trolley on
//! a cable of length `L`, free to swing in 3D: `x^2 + y^2 + z^2 = L^2` for its position
//! `(x, y, z)` relative to the trolley. Gravity `g` along `-N.z`.
//!
//! Speeds: `v = s'`, `vx = x'`, `vy = y'` independent; `vz = z'` and `omega = phi'` follow
//! from the two constraints (`vz` is regular while the load hangs below the trolley, z < 0).

use kane_sym::prelude::*;

fn crane() -> Result<System, KaneError> {
    let mut s = System::new("crane")?;
    s.set_title("overhead crane: trolley on a spring and damper, rolling wheel, 3D swinging load");
    let [q_s, x, y, z, phi] = ["s", "x", "y", "z", "phi"].map(|n| s.coordinate(n).expect("a new name"));
    let (v, vx, vy) = (s.speed("v")?, s.speed("vx")?, s.speed("vy")?);
    let (vz, omega) = (s.dependent_speed("vz")?, s.dependent_speed("omega")?);
    for (q, u) in [(&q_s, &v), (&x, &vx), (&y, &vy), (&z, &vz), (&phi, &omega)] {
        s.kinematic(q, u.clone())?;
    }
    let [big_m, m, m_w, j, r, l, g, k1, c1] =
        ["M", "m", "m_w", "J", "r", "L", "g", "k1", "c1"].map(|n| s.parameter(n).expect("a new name"));
    let f = s.input("F")?;

    let n = s.inertial_frame();
    let (ex, ey, ez) = (Vector::unit(n, Axis::X), Vector::unit(n, Axis::Y), Vector::unit(n, Axis::Z));
    let trolley = s.point_at("trolley", s.origin(), ex.clone() * &q_s)?;
    s.particle("trolley", trolley, big_m)?;
    let wheel = s.orient_axis("wheel", n, Axis::Y, &phi)?;
    let half_j = &j / &number(2)?;
    s.rigid_body("wheel", wheel, trolley, m_w, Inertia::principal(wheel, half_j.clone(), j, half_j))?;
    let load = s.point_at("load", trolley, ex.clone() * &x + ey * &y + ez.clone() * &z)?;
    s.particle("load", load, m)?;

    s.gravity(ez * &(-g))?;
    s.force(trolley, ex * &(f - &k1 * &q_s - &c1 * &v))?;
    s.configuration_constraint(&x * &x + &y * &y + &z * &z - &l * &l)?;
    s.configuration_constraint(&q_s + &r * &phi)?;
    Ok(s)
}

fn main() -> Result<(), KaneError> {
    let mut code = Config::new();
    code.math(MathBackend::Std).command("examples/own-model/build.rs");
    Generator::new().system(crane()?).codegen(code).generate()?;
    println!("cargo::rerun-if-changed=build.rs");
    Ok(())
}
