//! Velocities and partial velocities (the paper's Eqs. 1–4): once `q' = C u + D` is known, the
//! angular velocities of the simple rotations, the velocities of points (memoised), and the
//! coefficients of the speeds in each, with the speeds that some velocity moves.

use crate::arith::batch;
use crate::coefficients::linear_coefficients;
use crate::error::{KaneError, Result};
use crate::frame::{Frame, Frames};
use crate::simplify::simplify;
use crate::system::{Point, PointMotion, System};
use crate::vector::Vector;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore, Symbol};

/// The motion of a system: its frames with their angular velocities, and its points'
/// velocities in the inertial frame as they are asked for.
pub(crate) struct Motion<'s> {
    pub(crate) system: &'s System,
    /// The frames, with the angular velocities of simple rotations filled in.
    pub(crate) frames: Frames,
    /// `q'`, one per coordinate.
    pub(crate) q_dot: Vec<Atom>,
    /// `order[k]`: the declared index of the speed at position `k` of `u = [u_I; u_D]`.
    pub(crate) order: Vec<usize>,
    speed_index: HashMap<Symbol, usize>,
    velocities: HashMap<usize, Vector>,
    /// Speeds that some velocity, angular velocity or constraint contains (position in `u`).
    pub(crate) moved: Vec<bool>,
}

impl<'s> Motion<'s> {
    /// The motion of `system` with `q'` (from [`crate::kane`]'s kinematic equations) and the
    /// speed order `[u_I; u_D]`.
    pub(crate) fn new(system: &'s System, q_dot: Vec<Atom>, order: Vec<usize>) -> Result<Self> {
        let sy = &system.symbols;
        let speed_index: HashMap<Symbol, usize> = order.iter().enumerate().map(|(k, &i)| (sy.speeds[i].1, k)).collect();
        let n = order.len();
        let mut m = Motion {
            system,
            frames: system.frames.clone(),
            q_dot,
            order,
            speed_index,
            velocities: HashMap::new(),
            moved: vec![false; n],
        };
        // Angular velocities of the simple rotations, now that q' is known.
        for (i, angle) in system.angles.iter().enumerate() {
            if let Some((axis, angle)) = angle {
                let rate = simplify(&m.dt(angle)?);
                for (w, k) in m.frames.data[i].omega.iter_mut().zip(axis) {
                    *w = if k.is_zero() { Atom::num(0) } else { simplify(&(k * &rate)) };
                }
            }
        }
        Ok(m)
    }

    /// The number of speeds.
    pub(crate) fn n(&self) -> usize {
        self.order.len()
    }

    /// The speed at position `k` of `u`.
    pub(crate) fn speed(&self, k: usize) -> Symbol {
        self.system.symbols.speeds[self.order[k]].1
    }

    /// The time derivative of `e` along the motion (without accelerations).
    pub(crate) fn dt(&self, e: &Atom) -> Result<Atom> {
        self.system.symbols.dt(e, &self.q_dot, false)
    }

    /// The time derivative of `v` in the inertial frame.
    pub(crate) fn dt_vector(&self, v: &Vector) -> Result<Vector> {
        let mut out = Vector::zero();
        for (fi, c) in &v.terms {
            let frame = Frame(*fi);
            let dc = [self.dt(&c[0])?, self.dt(&c[1])?, self.dt(&c[2])?];
            out = out + Vector::from_components(frame, dc);
            let w = self.frames.ang_vel(frame, self.system.inertial);
            if !w.is_zero() {
                out = out + self.frames.cross(&w, &Vector::from_components(frame, c.clone()));
            }
        }
        Ok(out)
    }

    /// The velocity of `p` in the inertial frame (memoised).
    pub(crate) fn velocity(&mut self, p: Point) -> Result<Vector> {
        if let Some(v) = self.velocities.get(&p.0) {
            return Ok(v.clone());
        }
        let v = match &self.system.points[p.0].motion {
            PointMotion::Fixed => Vector::zero(),
            PointMotion::Velocity(v) => v.clone(),
            PointMotion::Tracked(base, _, v) => self.velocity(*base)? + v.clone(),
            PointMotion::From(base, r) => self.velocity(*base)? + self.dt_vector(r)?,
        };
        let v = v.map(simplify);
        self.velocities.insert(p.0, v.clone());
        Ok(v)
    }

    /// The angular velocity of `frame` in the inertial frame, simplified.
    pub(crate) fn angular_velocity(&self, frame: Frame) -> Vector {
        self.frames.ang_vel(frame, self.system.inertial).map(simplify)
    }

    /// The partial velocities of `v` (its coefficients of the speeds, in `u` order), marking
    /// the speeds they move; the remainder must not contain speeds (`context` names `v` in
    /// the error).
    ///
    /// Read off the terms of simplified (expanded) components where they are visibly linear
    /// (`coefficients`), differentiated otherwise; both give the same atoms.
    pub(crate) fn partials(&mut self, v: &Vector, context: &str) -> Result<Vec<Vector>> {
        let n = self.n();
        let mut out = vec![Vector::zero(); n];
        for (frame, c) in &v.terms {
            let mut columns: [Vec<Atom>; 3] = Default::default();
            batch(|ar| {
                for i in 0..3 {
                    columns[i] = match linear_coefficients(ar, &c[i], &self.speed_index) {
                        Some((coefficients, _)) => coefficients,
                        None => (0..n).map(|k| simplify(&c[i].derivative(self.speed(k)))).collect(),
                    };
                }
            });
            // `v` has one term per frame, so the partials' terms are `v`'s, in order.
            for (k, vk) in out.iter_mut().enumerate() {
                let ck: [Atom; 3] = std::array::from_fn(|i| columns[i][k].clone());
                vk.terms.extend(Vector::from_components(Frame(*frame), ck).terms);
            }
        }
        if out.iter().any(|vk| vk.all_components().any(|c| self.system.symbols.has_speed(c))) {
            return Err(KaneError::NotLinearInSpeeds { context: context.into() });
        }
        for (k, vk) in out.iter().enumerate() {
            self.moved[k] |= !vk.is_zero();
        }
        Ok(out)
    }
}
