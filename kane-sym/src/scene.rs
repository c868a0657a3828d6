//! Scenes: one use of a model, so that only what it needs is derived and emitted.
//!
//! A scene fixes some parameters to exact numbers (folded into the equations before they are
//! derived, so simplification sees them) and declares some inputs absent (zero: dropped before
//! derivation). Fixed parameters and absent inputs disappear from the generated functions'
//! arguments. Which outputs are emitted is the [`crate::generate::Options`]' business.

use crate::error::{KaneError, Result};
use crate::number::{IntoNumber, Number};
#[cfg(feature = "cas")]
use crate::substitute::substitute;
#[cfg(feature = "cas")]
use crate::system::{Body, Constraint, Kinematic, Load, PointMotion, System};
#[cfg(feature = "cas")]
use crate::vector::Vector;
#[cfg(feature = "cas")]
use std::collections::HashMap;
#[cfg(feature = "cas")]
use symbolica::atom::{Atom, Symbol};

/// What one use of a model needs.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// Parameters fixed to exact numbers.
    pub fixed: Vec<(String, Number)>,
    /// Inputs that are always zero.
    pub absent_inputs: Vec<String>,
}

impl Scene {
    /// No fixed parameters, every input present.
    pub fn new() -> Self {
        Self::default()
    }
    /// Fix parameter `name` to an exact `value`: an integer, `(numerator, denominator)`, a
    /// decimal string (`"9.80665"`) or an `f64` (the exact decimal it prints as: `0.1` is
    /// 1/10). A value that is not a finite number, or a name that breaks the name rule, is
    /// refused here; a name the model does not have is refused by [`Scene::apply`].
    ///
    /// ```
    /// let scene = kane_sym::Scene::new().fix("g", 9.80665)?.fix("m", (3, 2))?.fix("l", "0.0731")?;
    /// assert!(kane_sym::Scene::new().fix("g", f64::NAN).is_err());
    /// # Ok::<(), kane_sym::KaneError>(())
    /// ```
    pub fn fix(mut self, name: &str, value: impl IntoNumber) -> Result<Self> {
        if !kane_codegen::is_valid_name(name) {
            return Err(KaneError::BadName { name: name.into(), what: "parameter" });
        }
        let n = value.into_number().map_err(|(value, why)| KaneError::BadValue { name: name.into(), value, why })?;
        self.fixed.push((name.into(), n));
        Ok(self)
    }
    /// Input `name` is always zero.
    pub fn without_input(mut self, name: &str) -> Self {
        self.absent_inputs.push(name.into());
        self
    }

    /// `system` with this scene applied: fixed parameters replaced by their values, absent
    /// inputs by zero, both removed from the model's arguments.
    #[cfg(feature = "cas")]
    pub fn apply(&self, system: &System) -> Result<System> {
        let mut s = system.clone();
        let mut map: HashMap<Symbol, Atom> = HashMap::new();
        let not_declared =
            |name: &str, role| KaneError::NotDeclared { name: name.into(), role, model: system.name.clone() };
        for (name, value) in &self.fixed {
            let k = s
                .symbols
                .parameters
                .iter()
                .position(|(n, _)| n == name)
                .ok_or_else(|| not_declared(name, "parameter"))?;
            let (_, sym) = s.symbols.parameters.remove(k);
            map.insert(sym, value.to_atom());
        }
        for name in &self.absent_inputs {
            let k = s.symbols.inputs.iter().position(|(n, _)| n == name).ok_or_else(|| not_declared(name, "input"))?;
            if s.symbols.prescribed.iter().any(|p| p.orders.contains(&s.symbols.inputs[k].1)) {
                return Err(KaneError::unsupported(format!(
                    "`{name}` is a prescribed function of time; it cannot be absent"
                )));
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
                PointMotion::Tracked(b, r, x) => PointMotion::Tracked(*b, v(r), v(x)),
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
                Constraint::NoSlip { frame, center, offset, direction } => {
                    Constraint::NoSlip { frame, center, offset: v(&offset), direction: v(&direction) }
                }
            };
        }
        for d in &mut s.symbols.definitions {
            d.2 = e(&d.2);
        }
        for a in s.angles.iter_mut().flatten() {
            a.0 = a.0.clone().map(|c| e(&c));
            a.1 = e(&a.1);
        }
        for f in &mut s.frames.data {
            if let Some(r) = &mut f.rotation {
                r.1 = e(&r.1);
            }
            for c in f.omega.iter_mut() {
                *c = e(c);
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
