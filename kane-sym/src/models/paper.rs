//! The paper's three examples, with its symbols and conventions.

use crate::error::Result;
use crate::frame::Axis;
use crate::system::System;
use crate::vector::Vector;
use symbolica::atom::{Atom, AtomCore};

/// Example 1: a particle of mass `m` under `F = F_r i + F_theta j + F_phi k`, held on the
/// surface `r phi = c` (spherical coordinates; `phi` is the cone angle from `Z`).
///
/// Speeds `u1 = r'`, `u2 = r theta' sin(phi)`, `u3 = -r phi'` (dependent: `u3 = phi u1`).
/// The triad: frame `A` is `N` turned by `theta` about `Z`; frame `E` is `A` turned by `phi`
/// about `A.y`, so `i = E.z` (radial), `j = E.y`, `k = i × j = -E.x`.
pub fn paper_ex1() -> Result<System> {
    let mut s = System::new("paper_ex1")?;
    s.set_title("Paper Example 1: particle on r*phi = c in spherical coordinates (holonomic)");
    let r = s.coordinate("r")?;
    let theta = s.coordinate("theta")?;
    let phi = s.coordinate("phi")?;
    let u1 = s.speed("u1")?;
    let u2 = s.speed("u2")?;
    let u3 = s.dependent_speed("u3")?;
    let m = s.parameter("m")?;
    let c = s.parameter("c")?;
    let f_r = s.input("F_r")?;
    let f_theta = s.input("F_theta")?;
    let f_phi = s.input("F_phi")?;
    let (r_dot, theta_dot, phi_dot) = (s.rate(&r)?, s.rate(&theta)?, s.rate(&phi)?);
    s.define_speed(&u1, r_dot)?;
    s.define_speed(&u2, &r * &theta_dot * &phi.sin())?;
    s.define_speed(&u3, -(&r * &phi_dot))?;
    let n = s.inertial_frame();
    let a = s.orient_axis("A", n, Axis::Z, &theta)?;
    let e = s.orient_axis("E", a, Axis::Y, &phi)?;
    let (i, j, k) = (Vector::unit(e, Axis::Z), Vector::unit(e, Axis::Y), -Vector::unit(e, Axis::X));
    let o = s.origin();
    let p = s.point_at("P", o, &i * &r)?;
    s.particle("P", p, m)?;
    s.force(p, &i * &f_r + &j * &f_theta + &k * &f_phi)?;
    s.configuration_constraint(&r * &phi - &c)?;
    Ok(s)
}

/// Example 2: a particle of mass `m` in Cartesian `x, y, z` under `F_x, F_y, F_z`, with the
/// nonholonomic, time-varying constraint `y' = z x' + alpha(t)`.
///
/// Speeds `u1 = x'`, `u2 = z'`, `u3 = y'` (dependent). `alpha` and its derivative `alpha_dot`
/// are inputs at each time.
pub fn paper_ex2() -> Result<System> {
    let mut s = System::new("paper_ex2")?;
    s.set_title("Paper Example 2: particle with the nonholonomic constraint y' = z x' + alpha(t)");
    let x = s.coordinate("x")?;
    let y = s.coordinate("y")?;
    let z = s.coordinate("z")?;
    let u1 = s.speed("u1")?;
    let u2 = s.speed("u2")?;
    let u3 = s.dependent_speed("u3")?;
    let m = s.parameter("m")?;
    let f_x = s.input("F_x")?;
    let f_y = s.input("F_y")?;
    let f_z = s.input("F_z")?;
    let alpha = s.prescribed("alpha", 1)?;
    s.kinematic(&x, u1.clone())?;
    s.kinematic(&y, u3.clone())?;
    s.kinematic(&z, u2.clone())?;
    let n = s.inertial_frame();
    let (ex, ey, ez) = (Vector::unit(n, Axis::X), Vector::unit(n, Axis::Y), Vector::unit(n, Axis::Z));
    let o = s.origin();
    let p = s.point_at("P", o, &ex * &x + &ey * &y + &ez * &z)?;
    s.particle("P", p, m)?;
    s.force(p, &ex * &f_x + &ey * &f_y + &ez * &f_z)?;
    s.dependent_speed_equals(&u3, &z * &u1 + &alpha)?;
    Ok(s)
}

/// Example 3: a particle of mass `m` on the frictionless elliptic wire
/// `a (x - x0)^2 + b y^2 = c` in a horizontal plane, pulled to the origin by a spring of
/// stiffness `K` and zero rest length.
///
/// Speeds `u1 = x'`, `u2 = y'` (dependent: `u2 = -eps u1`, `eps = a (x - x0) / (b y)`).
pub fn paper_ex3() -> Result<System> {
    let mut s = System::new("paper_ex3")?;
    s.set_title("Paper Example 3: particle on an elliptic wire with a spring to the origin (holonomic)");
    let x = s.coordinate("x")?;
    let y = s.coordinate("y")?;
    let u1 = s.speed("u1")?;
    let u2 = s.dependent_speed("u2")?;
    let m = s.parameter("m")?;
    let k = s.parameter("K")?;
    let a = s.parameter("a")?;
    let b = s.parameter("b")?;
    let c = s.parameter("c")?;
    let x0 = s.parameter("x0")?;
    s.kinematic(&x, u1)?;
    s.kinematic(&y, u2)?;
    let n = s.inertial_frame();
    let (ex, ey) = (Vector::unit(n, Axis::X), Vector::unit(n, Axis::Y));
    let o = s.origin();
    let p = s.point_at("P", o, &ex * &x + &ey * &y)?;
    s.particle("P", p, m)?;
    s.force(p, (&ex * &x + &ey * &y) * &(-&k))?;
    let xb = &x - &x0;
    s.configuration_constraint(&(&a * &xb.pow(Atom::num(2))) + &(&b * &y.pow(Atom::num(2))) - &c)?;
    Ok(s)
}
