//! The joint-space functions of a `System`, from its Kane's equations (the dense form).

use super::{Entries, JointSpace, Quantity, dynamics, kinematics};
use crate::error::{KaneError, Result};
use crate::kane::KaneEquations;
use crate::simplify::is_zero;
use crate::substitute::substitute;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore};

/// The wanted functions of `eqs` (derived from `system`), in the order above.
pub(crate) fn derive(system: &crate::System, eqs: &KaneEquations, wanted: JointSpace) -> Result<Vec<Entries<Atom>>> {
    if !wanted.any() {
        return Ok(Vec::new());
    }
    let n = eqs.n_speeds();
    let zero =
        |syms: Vec<symbolica::atom::Symbol>| -> HashMap<_, _> { syms.into_iter().map(|s| (s, Atom::num(0))).collect() };
    let no_inputs = zero(eqs.symbols.inputs.iter().map(|(_, s)| *s).collect());
    let at_rest = zero((0..n).map(|k| eqs.speed(k).get_symbol().expect("speeds are symbols")).collect());
    // Not simplified: `L` and `F` keep the shape the derivation gave them (products of
    // partial velocities and accelerations), which the code generator shares; expanding them
    // multiplies the operations many times over.
    let bias: Vec<Atom> = (0..n).map(|k| &eqs.l[k] - &substitute(&eqs.f[k], &no_inputs)).collect();
    let inputs: Vec<String> = eqs.symbols.inputs.iter().map(|(n, _)| n.clone()).collect();
    let mut out = dynamics(wanted, &eqs.speed_names(), &inputs, |function| {
        Ok(match function {
            Quantity::MassMatrix => eqs.q_matrix.iter().flatten().cloned().collect(),
            Quantity::Bias => bias.clone(),
            Quantity::Gravity => bias.iter().map(|b| substitute(b, &at_rest)).collect(),
            Quantity::InverseDynamics => {
                check_efforts_are_speeds(eqs)?;
                (0..n)
                    .map(|k| {
                        let terms: Vec<Atom> = (0..n)
                            .filter(|&j| !eqs.q_matrix[k][j].is_zero())
                            .map(|j| &eqs.q_matrix[k][j] * &eqs.u_dot_symbol(j))
                            .chain(std::iter::once(bias[k].clone()))
                            .collect();
                        Atom::add_many(terms.iter())
                    })
                    .collect()
            }
        })
    })?;
    if wanted.kinematics() {
        check(system, wanted)?;
        let poses = crate::simplify::with_level(system.simplification, || poses(system))?;
        let frames: Vec<String> = system.kinematic_frame_names().into_iter().map(String::from).collect();
        out.extend(kinematics(wanted, &frames, &eqs.speed_names(), poses));
    }
    Ok(out)
}

/// Refuse, before any derivation, what `wanted` cannot give for `system`: the derivatives of
/// a constrained one, and kinematics without kinematic frames.
pub(crate) fn check(system: &crate::System, wanted: JointSpace) -> Result<()> {
    let refuse = |what: String| Err(KaneError::Unsupported { what });
    if wanted.any_derivative() && !system.constraints.is_empty() {
        return refuse(format!(
            "`u_dot_derivatives`, `mass_matrix_inverse` and `inverse_dynamics_derivatives` of `{}`: it has constraints, so its speeds are not free to vary one at a time (the mass matrix of all of them need not be invertible, and the constraint forces share the work with the inputs); its linearization (`Options::linearization`) gives the derivatives along the constraints",
            system.name()
        ));
    }
    if wanted.kinematics() && system.kinematic_frames.is_empty() {
        return Err(KaneError::Unsupported {
            what: format!(
                "kinematics of `{}`: it declares no kinematic frames (System::kinematic_frame)",
                system.name()
            ),
        });
    }
    Ok(())
}

/// Per kinematic frame: its origin's position from the system's origin in the inertial frame,
/// then its rotation matrix to the inertial frame (row-major): 12 atoms.
fn poses(system: &crate::System) -> Result<Vec<Atom>> {
    let n = system.inertial_frame();
    let mut out = Vec::with_capacity(12 * system.kinematic_frames.len());
    for (_, frame, origin) in &system.kinematic_frames {
        let r = system.frames.express(&system.position(*origin, system.origin())?, n).components(n);
        out.extend(r.iter().map(crate::simplify::simplify));
        // `dcm(frame, n)` has the frame's axes as rows; the rotation to the world is its transpose.
        let dcm = system.frames.dcm(*frame, n);
        out.extend((0..3).flat_map(|i| (0..3).map(move |j| (i, j))).map(|(i, j)| dcm[j][i].clone()));
    }
    Ok(out)
}

/// Inverse dynamics returns the inputs: it needs as many inputs as speeds, no constraints,
/// and each input the generalized force of its own speed (`dF_k/dw_j` the identity).
fn check_efforts_are_speeds(eqs: &KaneEquations) -> Result<()> {
    let (n, inputs) = (eqs.n_speeds(), &eqs.symbols.inputs);
    let refuse =
        |why: String| Err(KaneError::Unsupported { what: format!("inverse dynamics of `{}`: {why}", eqs.name) });
    if eqs.n_independent < n {
        return refuse("the system has constraints, whose forces share the work with the inputs".into());
    }
    if inputs.len() != n {
        return refuse(format!("it has {} inputs for {n} speeds; it needs one effort per speed", inputs.len()));
    }
    for k in 0..n {
        for (j, (name, w)) in inputs.iter().enumerate() {
            let g = eqs.f[k].derivative(*w);
            let expected = Atom::num(if j == k { 1 } else { 0 });
            if !is_zero(&(&g - &expected)) {
                return refuse(format!(
                    "input `{name}` enters the generalized force of speed `{}` as `{g}`, not as {expected}: \
                     each input must be the effort of its own speed, in the order of the speeds",
                    eqs.speed_names()[k]
                ));
            }
        }
    }
    Ok(())
}
