//! A hand-written family for the examples and unit tests of [`hybrid`](super): a point mass
//! of 1 kg under gravity 9.81 m/s² along `-z`, pushed up by the input `fz`, free (`Free`, one
//! frame `P` at the mass) or held at its anchor `P_x`, `P_y`, `P_z` (`Held`, one point
//! contact). Not a generated module: small enough to check by hand.

use crate::model::{EvalError, Model, Output, Uses};
use crate::typed::{ContactForces, ForwardKinematics, Impact, MassMatrix, Precision};

const G: f64 = 9.81;
const Q: [&str; 3] = ["x", "y", "z"];
const U: [&str; 3] = ["vx", "vy", "vz"];
const W: [&str; 1] = ["fz"];
const NONE: Uses = Uses { parameters: &[], inputs: &[] };

/// The free point mass.
#[derive(Clone, Copy, Debug)]
pub struct Free;
/// The point mass held at its anchor.
#[derive(Clone, Copy, Debug)]
pub struct Held;

fn check(argument: &'static str, s: &[f64], n: usize) -> Result<(), EvalError> {
    if s.len() == n { Ok(()) } else { Err(EvalError::Dimension { argument, expected: n, found: s.len() }) }
}

macro_rules! shared {
    () => {
        fn coordinates(&self) -> &'static [&'static str] {
            &Q
        }
        fn speeds(&self) -> &'static [&'static str] {
            &U
        }
        fn inputs(&self) -> &'static [&'static str] {
            &W
        }
        fn has_constraint_forces(&self) -> bool {
            false
        }
        fn uses(&self, _: Output) -> Uses {
            NONE
        }
        fn q_dot(&self, _: f64, q: &[f64], u: &[f64], _: &[f64], _: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
            check("q", q, 3)?;
            check("out", out, 3)?;
            out.copy_from_slice(u);
            Ok(())
        }
        fn constraint_forces(
            &self,
            _: f64,
            _: &[f64],
            _: &[f64],
            _: &[f64],
            _: &[f64],
            _: &[f64],
            _: &mut [f64],
        ) -> Result<(), EvalError> {
            Err(EvalError::NotGenerated { output: "constraint_forces" })
        }
        fn constraint_matrix(&self, _: f64, _: &[f64], _: &[f64], _: &[f64], _: &mut [f64]) -> Result<(), EvalError> {
            Ok(())
        }
    };
}

impl Model for Free {
    shared!();
    fn name(&self) -> &'static str {
        "ball"
    }
    fn n_independent(&self) -> usize {
        3
    }
    fn parameters(&self) -> &'static [&'static str] {
        &[]
    }
    fn n_position_constraints(&self) -> usize {
        0
    }
    fn u_dot(&self, _: f64, _: &[f64], _: &[f64], _: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        check("w", w, 1)?;
        check("out", out, 3)?;
        out.copy_from_slice(&[0.0, 0.0, w[0] - G]);
        Ok(())
    }
    fn residual_position(&self, _: f64, _: &[f64], _: &[f64], _: &[f64], _: &mut [f64]) -> Result<(), EvalError> {
        Ok(())
    }
    fn residual_velocity(
        &self,
        _: f64,
        _: &[f64],
        _: &[f64],
        _: &[f64],
        _: &[f64],
        _: &mut [f64],
    ) -> Result<(), EvalError> {
        Ok(())
    }
    fn position_jacobian(&self, _: f64, _: &[f64], _: &[f64], _: &[f64], _: &mut [f64]) -> Result<(), EvalError> {
        Ok(())
    }
}

impl Model for Held {
    shared!();
    fn name(&self) -> &'static str {
        "ball_held"
    }
    fn n_independent(&self) -> usize {
        0
    }
    fn parameters(&self) -> &'static [&'static str] {
        &["P_x", "P_y", "P_z"]
    }
    fn n_position_constraints(&self) -> usize {
        3
    }
    fn u_dot(&self, _: f64, _: &[f64], _: &[f64], _: &[f64], _: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        check("out", out, 3)?;
        out.fill(0.0);
        Ok(())
    }
    fn residual_position(&self, _: f64, q: &[f64], p: &[f64], _: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        check("p", p, 3)?;
        check("out", out, 3)?;
        for k in 0..3 {
            out[k] = q[k] - p[k];
        }
        Ok(())
    }
    fn residual_velocity(
        &self,
        _: f64,
        _: &[f64],
        u: &[f64],
        _: &[f64],
        _: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        check("out", out, 3)?;
        out.copy_from_slice(u);
        Ok(())
    }
    fn position_jacobian(&self, _: f64, _: &[f64], _: &[f64], _: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        check("out", out, 9)?;
        out.fill(0.0);
        for k in 0..3 {
            out[4 * k] = 1.0;
        }
        Ok(())
    }
}

impl Precision for Free {
    type Real = f64;
}
impl Precision for Held {
    type Real = f64;
}

impl ForwardKinematics<3, 3, 0, 1, 1> for Free {
    fn forward_kinematics_into(
        &self,
        _: f64,
        q: &[f64; 3],
        _: &[f64; 0],
        out: &mut [[f64; 12]; 1],
    ) -> Result<(), EvalError> {
        out[0] = [q[0], q[1], q[2], 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        Ok(())
    }
}

impl MassMatrix<3, 3, 0, 1> for Free {
    fn mass_matrix_into(&self, _: f64, _: &[f64; 3], _: &[f64; 0], out: &mut [[f64; 3]; 3]) -> Result<(), EvalError> {
        *out = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        Ok(())
    }
}

impl ContactForces<3, 3, 3, 1, 3> for Held {
    fn contact_forces_into(
        &self,
        _: f64,
        _: &[f64; 3],
        _: &[f64; 3],
        _: &[f64; 3],
        w: &[f64; 1],
        out: &mut [f64; 3],
    ) -> Result<(), EvalError> {
        *out = [0.0, 0.0, G - w[0]];
        Ok(())
    }
}

impl Impact<3, 3, 3, 1, 3> for Held {
    fn impact_into(
        &self,
        _: f64,
        _: &[f64; 3],
        _: &[f64; 3],
        _: &[f64; 3],
        out: &mut [f64; 3],
    ) -> Result<(), EvalError> {
        *out = [0.0; 3];
        Ok(())
    }
    fn contact_impulses_into(
        &self,
        _: f64,
        _: &[f64; 3],
        u: &[f64; 3],
        _: &[f64; 3],
        out: &mut [f64; 3],
    ) -> Result<(), EvalError> {
        *out = u.map(|v| -v);
        Ok(())
    }
}
