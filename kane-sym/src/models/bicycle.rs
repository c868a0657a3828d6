//! The Whipple bicycle in the conventions of the benchmark of Meijaard, Papadopoulos, Ruina and
//! Schwab (2007), "Linearized dynamics equations for the balance and steer of a bicycle: a
//! benchmark and review", Proc. R. Soc. A 463.

use crate::error::Result;
use crate::frame::Axis;
use crate::system::{Inertia, System};
use crate::vector::Vector;
use symbolica::atom::{Atom, AtomCore};

/// `whipple_bicycle`: the benchmark bicycle, nonlinear. Axes as in the benchmark: `x` forward,
/// `y` to the right, `z` down.
///
/// - Coordinates: rear contact `x`, `y`; yaw `psi` about `N.z` (frame `Y`); lean (roll) `phi`
///   about `Y.x` (frame `L`); pitch `theta` of the rear frame about `L.y` (frame `B`; zero in the
///   benchmark's reference configuration); steer `delta` about the steer axis (frame `H`);
///   wheel rotations `thetaR` (about `B.y`, relative to the rear frame) and `thetaF` (about
///   `H.y`, relative to the front frame). Speeds `u_<q> = q'`.
/// - Independent speeds `u_phi`, `u_delta`, `u_thetaR` (forward speed `v = -rR u_thetaR`);
///   `u_x`, `u_y`, `u_psi`, `u_thetaF` follow from rolling without slip of both wheels and
///   `u_theta` from the front wheel touching the ground (the holonomic constraint, whose
///   dependent coordinate is the pitch `theta`).
/// - Parameters as in the benchmark's Table 1: wheelbase `w`, trail `c`, steer-axis tilt
///   `lambda`, `g`; wheels `rR, mR, IRxx, IRyy` and `rF, mF, IFxx, IFyy` (axisymmetric,
///   `Izz = Ixx`); rear frame `xB, zB, mB, IBxx, IByy, IBzz, IBxz` and front frame `xH, zH, mH,
///   IHxx, IHyy, IHzz, IHxz`, positions from the rear contact and inertias about the mass
///   centres, all in the reference configuration's axes.
/// - Inputs: lean torque `T_phi` on the rear frame about `Y.x` (reacting on the ground), steer
///   torque `T_delta` between front and rear frames, rear wheel torque `T_thetaR` between the
///   rear wheel and the rear frame.
pub fn whipple_bicycle() -> Result<System> {
    let mut s = System::new("whipple_bicycle")?;
    s.set_title("Whipple bicycle (Meijaard et al. 2007 benchmark): rolling wheels, rigid rear and front frames");
    // Full simplification of eight angles' trigonometry does not finish; the shared graph
    // of the code generator keeps the unexpanded forms small.
    s.set_simplification(crate::Simplification::Structural);
    let names = ["x", "y", "psi", "phi", "theta", "delta", "thetaR", "thetaF"];
    let q: Vec<Atom> = names.iter().map(|n| s.coordinate(n)).collect::<Result<_>>()?;
    let [x, y, psi, phi, theta, delta, theta_r, theta_f] = [0, 1, 2, 3, 4, 5, 6, 7].map(|i| q[i].clone());
    let u_phi = s.speed("u_phi")?;
    let u_delta = s.speed("u_delta")?;
    let u_theta_r = s.speed("u_thetaR")?;
    let u_x = s.dependent_speed("u_x")?;
    let u_y = s.dependent_speed("u_y")?;
    let u_psi = s.dependent_speed("u_psi")?;
    let u_theta = s.dependent_speed("u_theta")?;
    let u_theta_f = s.dependent_speed("u_thetaF")?;
    for (qi, ui) in q.iter().zip([&u_x, &u_y, &u_psi, &u_phi, &u_theta, &u_delta, &u_theta_r, &u_theta_f]) {
        s.kinematic(qi, (*ui).clone())?;
    }
    let mut p = |n: &str| s.parameter(n);
    let (w, c, lambda, g) = (p("w")?, p("c")?, p("lambda")?, p("g")?);
    let (r_r, m_r, ir_xx, ir_yy) = (p("rR")?, p("mR")?, p("IRxx")?, p("IRyy")?);
    let (x_b, z_b, m_b) = (p("xB")?, p("zB")?, p("mB")?);
    let (ib_xx, ib_yy, ib_zz, ib_xz) = (p("IBxx")?, p("IByy")?, p("IBzz")?, p("IBxz")?);
    let (x_h, z_h, m_h) = (p("xH")?, p("zH")?, p("mH")?);
    let (ih_xx, ih_yy, ih_zz, ih_xz) = (p("IHxx")?, p("IHyy")?, p("IHzz")?, p("IHxz")?);
    let (r_f, m_f, if_xx, if_yy) = (p("rF")?, p("mF")?, p("IFxx")?, p("IFyy")?);
    let t_phi = s.input("T_phi")?;
    let t_delta = s.input("T_delta")?;
    let t_theta_r = s.input("T_thetaR")?;

    let n = s.inertial_frame();
    let yaw = s.orient_axis("Y", n, Axis::Z, &psi)?;
    let lean = s.orient_axis("L", yaw, Axis::X, &phi)?;
    let rear = s.orient_axis("B", lean, Axis::Y, &theta)?;
    let rear_wheel = s.orient_axis("R", rear, Axis::Y, &theta_r)?;
    // The steer axis is B's z axis tilted back by lambda: frame S, then the steer rotation.
    let steer_axis = s.orient_axis("S", rear, Axis::Y, &lambda)?;
    let front = s.orient_axis("H", steer_axis, Axis::Z, &delta)?;
    // H0: fixed in the front frame, aligned with B when delta = 0 (the benchmark's axes).
    let front_ref = s.orient_axis("H0", front, Axis::Y, &(-&lambda))?;
    let front_wheel = s.orient_axis("F", front, Axis::Y, &theta_f)?;
    let unit = |f, a| Vector::unit(f, a);

    // Rear contact on the ground, rear wheel centre above it in the wheel plane.
    let rear_contact = s.point_at("PR", s.origin(), unit(n, Axis::X) * &x + unit(n, Axis::Y) * &y)?;
    let rear_centre = s.point_at("CR", rear_contact, unit(lean, Axis::Z) * &(-&r_r))?;
    // Rear frame mass centre, (xB, zB) from the rear contact in the reference configuration.
    let rear_cm = s.point_at("GB", rear_centre, unit(rear, Axis::X) * &x_b + unit(rear, Axis::Z) * &(&z_b + &r_r))?;
    // The steer axis meets the ground at (w + c, 0) in the reference configuration; D is the
    // foot of the perpendicular from the front wheel centre onto it (fixed in both frames).
    let along = -(&c * &lambda.sin()) - &r_f * &lambda.cos();
    let steer_point = s.point_at(
        "D",
        rear_centre,
        unit(rear, Axis::X) * &(&w + &c) + unit(rear, Axis::Z) * &r_r + unit(steer_axis, Axis::Z) * &along,
    )?;
    // Positions in the front frame, relative to D, from their reference-configuration values.
    let (d_x, d_z) = (&w + &c + &along * &lambda.sin(), &along * &lambda.cos());
    let front_cm = s.point_at(
        "GH",
        steer_point,
        unit(front_ref, Axis::X) * &(&x_h - &d_x) + unit(front_ref, Axis::Z) * &(&z_h - &d_z),
    )?;
    let front_centre = s.point_at(
        "CF",
        steer_point,
        unit(front_ref, Axis::X) * &(&w - &d_x) + unit(front_ref, Axis::Z) * &(-&r_f - &d_z),
    )?;
    // Front contact: from the centre, r_F along the wheel-plane direction closest to N.z.
    let frames = s.frames().clone();
    let axle = unit(front, Axis::Y);
    let tilt = frames.dot(&axle, &unit(n, Axis::Z));
    let down = (unit(n, Axis::Z) - &axle * &tilt) * &(&r_f / &(Atom::num(1) - &tilt * &tilt).sqrt());
    let front_contact = s.point_at("PF", front_centre, down.clone())?;

    s.rigid_body("rear_wheel", rear_wheel, rear_centre, m_r, Inertia::principal(rear, ir_xx.clone(), ir_yy, ir_xx))?;
    let z = || Atom::num(0);
    let ib = [[ib_xx, z(), ib_xz.clone()], [z(), ib_yy, z()], [ib_xz, z(), ib_zz]];
    s.rigid_body("rear_frame", rear, rear_cm, m_b, Inertia::new(rear, ib))?;
    let ih = [[ih_xx, z(), ih_xz.clone()], [z(), ih_yy, z()], [ih_xz, z(), ih_zz]];
    s.rigid_body("front_frame", front, front_cm, m_h, Inertia::new(front_ref, ih))?;
    s.rigid_body(
        "front_wheel",
        front_wheel,
        front_centre,
        m_f,
        Inertia::principal(front, if_xx.clone(), if_yy, if_xx),
    )?;
    s.gravity(unit(n, Axis::Z) * &g)?;
    s.torque(rear, unit(yaw, Axis::X) * &t_phi)?;
    s.torque(front, unit(steer_axis, Axis::Z) * &t_delta)?;
    s.torque(rear, unit(steer_axis, Axis::Z) * &(-&t_delta))?;
    s.torque(rear_wheel, unit(rear, Axis::Y) * &t_theta_r)?;
    s.torque(rear, unit(rear, Axis::Y) * &(-&t_theta_r))?;

    // The front wheel touches the ground (holonomic; its dependent coordinate is the pitch).
    s.set_dependent_coordinates(&["theta"])?;
    let contact_height = frames.dot(&s.position(front_contact, rear_contact)?, &unit(n, Axis::Z));
    s.configuration_constraint(contact_height)?;
    // Both wheels roll without slipping: no velocity of the contact material points along the
    // ground (the vertical component follows from the holonomic constraint). The rear rows
    // along N give u_x and u_y unit coefficients at every heading; the front rows along the
    // heading frame Y are free of the heading.
    s.no_slip(rear_wheel, rear_centre, unit(lean, Axis::Z) * &r_r, &[unit(n, Axis::X), unit(n, Axis::Y)])?;
    s.no_slip(front_wheel, front_centre, down, &[unit(yaw, Axis::X), unit(yaw, Axis::Y)])?;
    Ok(s)
}
