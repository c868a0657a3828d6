//! Kinetic and potential energy `[T, V]`: `T = 1/2 sum (m v·v + w·I·w)`, `V = -sum f·r` for the
//! uniform gravity forces `f`. Defined when every other load vanishes with the inputs (then
//! `T + V` is conserved in unforced motion with workless, scleronomic constraints) and every
//! weighed point has a position from the origin.

use crate::error::Result;
use crate::forces::dyadic_dot;
use crate::motion::Motion;
use crate::simplify::simplify;
use crate::substitute::substitute;
use crate::system::{Body, Load};
use crate::vector::Vector;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore, Symbol};

/// `[T, V]`, or `None` where they are not defined.
pub(crate) fn energies(m: &mut Motion<'_>) -> Result<Option<[Atom; 2]>> {
    let system = m.system;
    let no_inputs: HashMap<Symbol, Atom> = system.symbols.inputs.iter().map(|(_, s)| (*s, Atom::num(0))).collect();
    let vanishes = |v: &Vector| v.all_components().all(|c| substitute(c, &no_inputs).expand().is_zero());
    let others_vanish =
        system.loads.iter().enumerate().filter(|(i, _)| !system.gravity_loads.contains(i)).all(|(_, l)| match l {
            Load::Force { force, .. } => vanishes(force),
            Load::Torque { torque, .. } => vanishes(torque),
        });
    if !others_vanish {
        return Ok(None);
    }
    let mut ke = Atom::num(0);
    let mut pe = Atom::num(0);
    for body in &system.bodies {
        let (_, point, mass) = body.mass_point();
        let v = m.velocity(point)?;
        ke += &m.frames.dot(&v, &v) * mass;
        if let Body::Rigid { frame, inertia, .. } = body {
            let w = m.frames.ang_vel(*frame, system.inertial);
            ke += m.frames.dot(&w, &dyadic_dot(&m.frames, inertia, &w));
        }
    }
    for (_, load) in system.loads.iter().enumerate().filter(|(i, _)| system.gravity_loads.contains(i)) {
        if let Load::Force { point, force } = load {
            match system.position(*point, system.origin) {
                Ok(r) => pe -= m.frames.dot(force, &r),
                Err(_) => return Ok(None),
            }
        }
    }
    Ok(Some([simplify(&(ke / Atom::num(2))), simplify(&pe)]))
}
