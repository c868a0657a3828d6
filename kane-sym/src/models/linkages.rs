//! Closed-chain and nonholonomic classics: the four-bar linkage, the Chaplygin sleigh, the
//! rolling disc.

use crate::error::Result;
use crate::frame::Axis;
use crate::system::{Inertia, System};
use crate::vector::Vector;
use symbolica::atom::{Atom, AtomCore};

/// `four_bar`: a planar four-bar linkage with massless links and ground pivots `O = (0, 0)` and
/// `(ln, 0)`. The crank (length `la`) at `O` has absolute angle `q1`; the coupler (`lb`) from the
/// crank's end has absolute angle `q2`; the rocker (`lc`) at `(ln, 0)` has absolute angle `q3`.
/// Particles `m1` at the crank–coupler joint and `m2` at the coupler–rocker joint; gravity `g`
/// along `-y`. Two loop-closure constraints; `u_i = q_i'`, `u1` independent.
pub fn four_bar() -> Result<System> {
    let mut s = System::new("four_bar")?;
    s.set_title("Planar four-bar linkage: massless links, point masses at the two moving joints");
    let q: Vec<Atom> = (1..=3).map(|i| s.coordinate(&format!("q{i}"))).collect::<Result<_>>()?;
    let u1 = s.speed("u1")?;
    let u2 = s.dependent_speed("u2")?;
    let u3 = s.dependent_speed("u3")?;
    let [la, lb, lc, ln, m1, m2, g] = ["la", "lb", "lc", "ln", "m1", "m2", "g"].map(|n| s.parameter(n));
    let (la, lb, lc, ln, m1, m2, g) = (la?, lb?, lc?, ln?, m1?, m2?, g?);
    for (qi, ui) in q.iter().zip([u1, u2, u3]) {
        s.kinematic(qi, ui)?;
    }
    let n = s.inertial_frame();
    let crank = s.orient_axis("crank", n, Axis::Z, &q[0])?;
    let coupler = s.orient_axis("coupler", n, Axis::Z, &q[1])?;
    let p1 = s.point_at("P1", s.origin(), Vector::unit(crank, Axis::X) * &la)?;
    let p2 = s.point_at("P2", p1, Vector::unit(coupler, Axis::X) * &lb)?;
    s.particle("m1", p1, m1)?;
    s.particle("m2", p2, m2)?;
    s.gravity(Vector::unit(n, Axis::Y) * &(-&g))?;
    // Loop closure: crank + coupler = ground + rocker.
    s.configuration_constraint(&la * &q[0].cos() + &lb * &q[1].cos() - &ln - &lc * &q[2].cos())?;
    s.configuration_constraint(&la * &q[0].sin() + &lb * &q[1].sin() - &lc * &q[2].sin())?;
    Ok(s)
}

/// `chaplygin_sleigh`: a rigid body on the horizontal plane with a knife edge at `P = (x, y)`,
/// heading `theta`; mass centre at distance `a` ahead of `P` along the body axis; mass `m`,
/// central moment of inertia `I`. No lateral velocity at `P`. `u1 = x'`, `u2 = y'`,
/// `u3 = theta'`, `u2` dependent (singular at `theta = ±90°`).
pub fn chaplygin_sleigh() -> Result<System> {
    let mut s = System::new("chaplygin_sleigh")?;
    s.set_title("Chaplygin sleigh: knife edge at P, mass centre a ahead of it");
    let x = s.coordinate("x")?;
    let y = s.coordinate("y")?;
    let theta = s.coordinate("theta")?;
    let u1 = s.speed("u1")?;
    let u3 = s.speed("u3")?;
    let u2 = s.dependent_speed("u2")?;
    let m = s.parameter("m")?;
    let inertia = s.parameter("I")?;
    let a = s.parameter("a")?;
    s.kinematic(&x, u1.clone())?;
    s.kinematic(&y, u2.clone())?;
    s.kinematic(&theta, u3)?;
    let n = s.inertial_frame();
    let b = s.orient_axis("B", n, Axis::Z, &theta)?;
    let p = s.point_at("P", s.origin(), Vector::unit(n, Axis::X) * &x + Vector::unit(n, Axis::Y) * &y)?;
    let g = s.point_at("G", p, Vector::unit(b, Axis::X) * &a)?;
    s.rigid_body("sleigh", b, g, m, Inertia::principal(b, Atom::num(0), Atom::num(0), inertia))?;
    // The knife edge: the velocity of P has no component along B.y.
    s.velocity_constraint(-(&u1 * &theta.sin()) + &u2 * &theta.cos())?;
    Ok(s)
}

/// `rolling_disc`: a uniform thin disc (mass `m`, radius `r`) rolling without slip on `z = 0`,
/// gravity `g` along `-z`. `Y` = `N` turned `q1` about `N.z` (yaw), `L` = `Y` turned `q2` about
/// `Y.x` (lean), disc `R` = `L` turned `q3` about `L.y` (spin, the disc axis). Contact point at
/// `q4 N.x + q5 N.y`, centre at contact `+ r L.z`. `u_i = q_i'`; `u4`, `u5` dependent.
pub fn rolling_disc() -> Result<System> {
    let mut s = System::new("rolling_disc")?;
    s.set_title("Uniform thin disc rolling without slip on a plane (yaw q1, lean q2, spin q3)");
    let q: Vec<Atom> = (1..=5).map(|i| s.coordinate(&format!("q{i}"))).collect::<Result<_>>()?;
    let mut u: Vec<Atom> = (1..=3).map(|i| s.speed(&format!("u{i}"))).collect::<Result<_>>()?;
    u.push(s.dependent_speed("u4")?);
    u.push(s.dependent_speed("u5")?);
    let m = s.parameter("m")?;
    let r = s.parameter("r")?;
    let g = s.parameter("g")?;
    for (qi, ui) in q.iter().zip(&u) {
        s.kinematic(qi, ui.clone())?;
    }
    let n = s.inertial_frame();
    let yaw = s.orient_axis("Y", n, Axis::Z, &q[0])?;
    let lean = s.orient_axis("L", yaw, Axis::X, &q[1])?;
    let disc = s.orient_axis("R", lean, Axis::Y, &q[2])?;
    let contact = s.point_at("C", s.origin(), Vector::unit(n, Axis::X) * &q[3] + Vector::unit(n, Axis::Y) * &q[4])?;
    let centre = s.point_at("D", contact, Vector::unit(lean, Axis::Z) * &r)?;
    let mr2 = &m * &(&r * &r);
    let (quarter, half) = (&mr2 / &Atom::num(4), &mr2 / &Atom::num(2));
    s.rigid_body("disc", disc, centre, m, Inertia::principal(lean, quarter.clone(), half, quarter))?;
    s.gravity(Vector::unit(n, Axis::Z) * &(-&g))?;
    // Rolling: the disc's material point at the contact has zero velocity,
    // v_D - w_R x (r L.z) = 0, with v_D = u4 N.x + u5 N.y + w_L x (r L.z) (q' = u).
    let w_l = Vector::unit(n, Axis::Z) * &u[0] + Vector::unit(yaw, Axis::X) * &u[1];
    let w_r = w_l.clone() + Vector::unit(lean, Axis::Y) * &u[2];
    let rz = Vector::unit(lean, Axis::Z) * &r;
    let frames = s.frames().clone();
    let slip = Vector::unit(n, Axis::X) * &u[3] + Vector::unit(n, Axis::Y) * &u[4] + frames.cross(&w_l, &rz)
        - frames.cross(&w_r, &rz);
    for axis in [Axis::X, Axis::Y] {
        s.velocity_constraint(crate::simplify(&frames.dot(&slip, &Vector::unit(n, axis))))?;
    }
    Ok(s)
}
