//! Scenes: one use of a model, so that only what it needs is derived and emitted.
//!
//! A scene fixes some parameters to exact numbers (folded into the equations before they are
//! derived, so simplification sees them), declares some inputs absent (zero: dropped before
//! derivation), and says whether constraint forces are wanted. Fixed parameters and absent
//! inputs disappear from the generated functions' arguments.

use crate::error::{KaneError, Result};
use crate::substitute::substitute;
use crate::system::{Body, Constraint, Kinematic, Load, PointMotion, System};
use crate::vector::Vector;
use std::collections::HashMap;
use symbolica::atom::{Atom, Symbol};

/// What one use of a model needs.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// Parameters fixed to exact rationals `(name, numerator, denominator)`.
    pub fixed: Vec<(String, i64, i64)>,
    /// Inputs that are always zero.
    pub absent_inputs: Vec<String>,
}

impl Scene {
    /// No fixed parameters, every input present.
    pub fn new() -> Self {
        Self::default()
    }
    /// Fix parameter `name` to `num/den`.
    pub fn fix(mut self, name: &str, num: i64, den: i64) -> Self {
        self.fixed.push((name.into(), num, den));
        self
    }
    /// Input `name` is always zero.
    pub fn without_input(mut self, name: &str) -> Self {
        self.absent_inputs.push(name.into());
        self
    }

    /// `system` with this scene applied: fixed parameters replaced by their values, absent
    /// inputs by zero, both removed from the model's arguments.
    pub fn apply(&self, system: &System) -> Result<System> {
        let mut s = system.clone();
        let mut map: HashMap<Symbol, Atom> = HashMap::new();
        for (name, num, den) in &self.fixed {
            if *den == 0 {
                return Err(KaneError::BadName(format!("parameter `{name}` fixed to {num}/0")));
            }
            let k = s.symbols.parameters.iter().position(|(n, _)| n == name).ok_or_else(|| KaneError::Undefined(format!("`{name}` is not a parameter of `{}`", s.name)))?;
            let (_, sym) = s.symbols.parameters.remove(k);
            map.insert(sym, Atom::num(*num) / Atom::num(*den));
        }
        for name in &self.absent_inputs {
            let k = s.symbols.inputs.iter().position(|(n, _)| n == name).ok_or_else(|| KaneError::Undefined(format!("`{name}` is not an input of `{}`", s.name)))?;
            if s.symbols.prescribed.iter().any(|p| p.orders.contains(&s.symbols.inputs[k].1)) {
                return Err(KaneError::Unsupported(format!("`{name}` is a prescribed function of time; it cannot be absent")));
            }
            let (_, sym) = s.symbols.inputs.remove(k);
            map.insert(sym, Atom::num(0));
        }
        let e = |a: &Atom| substitute(a, &map);
        let v = |x: &Vector| x.map(|c| substitute(c, &map));
        for p in &mut s.points {
            p.motion = match &p.motion {
                PointMotion::Fixed => PointMotion::Fixed,
                PointMotion::From(b, r) => PointMotion::From(*b, v(r)),
                PointMotion::Velocity(x) => PointMotion::Velocity(v(x)),
            };
        }
        for b in &mut s.bodies {
            *b = match b.clone() {
                Body::Particle { name, point, mass } => Body::Particle { name, point, mass: e(&mass) },
                Body::Rigid { name, frame, center, mass, mut inertia } => {
                    for row in inertia.matrix.iter_mut() {
                        for c in row.iter_mut() {
                            *c = e(c);
                        }
                    }
                    Body::Rigid { name, frame, center, mass: e(&mass), inertia }
                }
            };
        }
        for l in &mut s.loads {
            *l = match l.clone() {
                Load::Force { point, force } => Load::Force { point, force: v(&force) },
                Load::Torque { frame, torque } => Load::Torque { frame, torque: v(&torque) },
            };
        }
        for k in &mut s.kinematics {
            *k = match k.clone() {
                Kinematic::CoordinateRate { q, rate } => Kinematic::CoordinateRate { q, rate: e(&rate) },
                Kinematic::SpeedDefinition { u, expr } => Kinematic::SpeedDefinition { u, expr: e(&expr) },
            };
        }
        for c in &mut s.constraints {
            *c = match c.clone() {
                Constraint::Configuration(f) => Constraint::Configuration(e(&f)),
                Constraint::Velocity(f) => Constraint::Velocity(e(&f)),
                Constraint::NoSlip { frame, center, offset, direction } => Constraint::NoSlip { frame, center, offset: v(&offset), direction: v(&direction) },
            };
        }
        for a in s.angles.iter_mut().flatten() {
            a.1 = e(&a.1);
        }
        for f in &mut s.frames.data {
            if let Some(r) = &mut f.rotation {
                r.1 = e(&r.1);
            }
            for row in f.dcm.iter_mut() {
                for c in row.iter_mut() {
                    *c = e(c);
                }
            }
        }
        s.frames.invalidate();
        Ok(s)
    }
}
