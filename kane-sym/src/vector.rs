//! Vectors as sums of components in frames' bases, kept in the frames they were written in
//! until an operation needs a common frame (as sympy.physics.vector does).

use crate::arith::{Arith, batch};
use crate::frame::{Axis, Frame};
use std::ops::{Add, Mul, Neg, Sub};
use symbolica::atom::Atom;

/// A vector: `sum over frames F of (c_x F.x + c_y F.y + c_z F.z)`.
#[derive(Clone, Debug, Default)]
pub struct Vector {
    pub(crate) terms: Vec<(usize, [Atom; 3])>,
}

impl Vector {
    /// The zero vector.
    pub fn zero() -> Self {
        Vector { terms: vec![] }
    }

    /// `c[0] F.x + c[1] F.y + c[2] F.z`.
    pub fn from_components(frame: Frame, c: [Atom; 3]) -> Self {
        if c.iter().all(|x| x.is_zero()) {
            return Self::zero();
        }
        Vector { terms: vec![(frame.0, c)] }
    }

    /// The unit vector along `axis` of `frame`.
    pub fn unit(frame: Frame, axis: Axis) -> Self {
        let mut c = [Atom::num(0), Atom::num(0), Atom::num(0)];
        c[axis as usize] = Atom::num(1);
        Vector { terms: vec![(frame.0, c)] }
    }

    /// Whether no term remains (structurally).
    pub fn is_zero(&self) -> bool {
        self.terms.iter().all(|(_, c)| c.iter().all(|x| x.is_zero()))
    }

    /// The components in `frame` of the terms written in `frame` (others are ignored; use
    /// [`Frames::express`](crate::Frames::express) first).
    pub fn components(&self, frame: Frame) -> [Atom; 3] {
        batch(|ar| self.components_in(ar, frame))
    }

    /// `self * s` inside a batch of arithmetic.
    pub(crate) fn scaled_in(&self, ar: &Arith<'_>, s: &Atom) -> Vector {
        self.map(|x| ar.mul(x, s))
    }

    /// [`Vector::components`] inside a batch of arithmetic.
    pub(crate) fn components_in(&self, ar: &Arith<'_>, frame: Frame) -> [Atom; 3] {
        let mut out = [Atom::num(0), Atom::num(0), Atom::num(0)];
        for (f, c) in &self.terms {
            if *f == frame.0 {
                for i in 0..3 {
                    out[i] = ar.add(&out[i], &c[i]);
                }
            }
        }
        out
    }

    /// Apply `f` to every component.
    pub fn map(&self, f: impl Fn(&Atom) -> Atom) -> Self {
        let terms = self.terms.iter().map(|(fr, c)| (*fr, [f(&c[0]), f(&c[1]), f(&c[2])])).collect();
        Vector { terms }.compact()
    }

    /// Every component, for inspection.
    pub(crate) fn all_components(&self) -> impl Iterator<Item = &Atom> {
        self.terms.iter().flat_map(|(_, c)| c.iter())
    }

    fn compact(mut self) -> Self {
        self.terms.retain(|(_, c)| !c.iter().all(|x| x.is_zero()));
        self
    }
}

impl Add for Vector {
    type Output = Vector;
    fn add(mut self, o: Vector) -> Vector {
        batch(|ar| {
            for (f, c) in o.terms {
                if let Some((_, mine)) = self.terms.iter_mut().find(|(g, _)| *g == f) {
                    for i in 0..3 {
                        mine[i] = ar.add(&mine[i], &c[i]);
                    }
                } else {
                    self.terms.push((f, c));
                }
            }
        });
        self.compact()
    }
}

impl Neg for Vector {
    type Output = Vector;
    fn neg(self) -> Vector {
        batch(|ar| self.map(|x| ar.neg(x)))
    }
}

impl Sub for Vector {
    type Output = Vector;
    fn sub(self, o: Vector) -> Vector {
        self + (-o)
    }
}

impl Mul<&Atom> for Vector {
    type Output = Vector;
    fn mul(self, s: &Atom) -> Vector {
        &self * s
    }
}

impl Add for &Vector {
    type Output = Vector;
    fn add(self, o: &Vector) -> Vector {
        self.clone() + o.clone()
    }
}

impl Mul<&Atom> for &Vector {
    type Output = Vector;
    fn mul(self, s: &Atom) -> Vector {
        batch(|ar| self.scaled_in(ar, s))
    }
}
