//! Reference frames: orientation relative to a parent by a direction cosine matrix, angular
//! velocity relative to the parent, and re-expression of vectors between frames.

use crate::arith::{Arith, batch};
use crate::error::{KaneError, Result};
use crate::simplify::simplify;
use crate::vector::Vector;
use std::cell::RefCell;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore};

/// A handle to a frame of one [`System`](crate::System).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Frame(pub(crate) usize);

/// An axis of a frame's basis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// The first basis vector.
    X = 0,
    /// The second basis vector.
    Y = 1,
    /// The third basis vector.
    Z = 2,
}

#[derive(Clone, Debug)]
pub(crate) struct FrameData {
    pub(crate) name: String,
    pub(crate) parent: Option<usize>,
    /// Rows: this frame's basis vectors in the parent's basis (`b_i = sum_j dcm[i][j] a_j`).
    pub(crate) dcm: [[Atom; 3]; 3],
    /// Angular velocity relative to the parent, expressed in this frame.
    pub(crate) omega: [Atom; 3],
    /// `Some((axis, angle))` for a simple rotation from the parent.
    pub(crate) rotation: Option<(Axis, Atom)>,
}

/// All frames of a system, as a tree rooted at the inertial frame.
#[derive(Debug, Default)]
pub struct Frames {
    pub(crate) data: Vec<FrameData>,
    /// Direction cosine matrices already composed, by `(from, to, simplification level)`: a
    /// chain's dot products ask for the same pairs O(n^3) times. Cleared whenever `data`
    /// changes hands (a clone starts empty).
    dcm_cache: RefCell<HashMap<(usize, usize, crate::Simplification), Dcm>>,
}

/// A direction cosine matrix.
type Dcm = [[Atom; 3]; 3];

impl Clone for Frames {
    fn clone(&self) -> Self {
        Frames { data: self.data.clone(), dcm_cache: RefCell::default() }
    }
}

pub(crate) fn identity() -> [[Atom; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| Atom::num(if i == j { 1 } else { 0 })))
}

fn zero3() -> [Atom; 3] {
    std::array::from_fn(|_| Atom::num(0))
}

/// The direction cosines of a rotation by `angle` about `axis`.
fn simple_dcm(axis: Axis, angle: &Atom) -> [[Atom; 3]; 3] {
    if angle.is_zero() {
        return identity();
    }
    let (c, s) = (angle.cos(), angle.sin());
    let (o, z) = (Atom::num(1), Atom::num(0));
    let ns = -&s;
    match axis {
        Axis::X => [[o, z.clone(), z.clone()], [z.clone(), c.clone(), s], [z, ns, c]],
        Axis::Y => [[c.clone(), z.clone(), ns], [z.clone(), o, z.clone()], [s, z, c]],
        Axis::Z => [[c.clone(), s, z.clone()], [ns, c, z.clone()], [z.clone(), z, o]],
    }
}

/// The direction cosines of a rotation by `angle` about the unit vector `k` (Rodrigues):
/// `R^T = cos I - sin [k]x + (1 - cos) k k^T`, written per entry as `a cos + b sin + c` with
/// the constant coefficients folded, so an axis along a basis vector gives [`simple_dcm`]'s
/// entries.
fn axis_angle_dcm(k: &[Atom; 3], angle: &Atom) -> [[Atom; 3]; 3] {
    let (c, s) = (angle.cos(), angle.sin());
    // [k]x[i][j]: the matrix of `k x`.
    let skew = |i: usize, j: usize| -> Atom {
        match (i, j) {
            (0, 1) => -&k[2],
            (0, 2) => k[1].clone(),
            (1, 0) => k[2].clone(),
            (1, 2) => -&k[0],
            (2, 0) => -&k[1],
            (2, 1) => k[0].clone(),
            _ => Atom::num(0),
        }
    };
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let kk = &k[i] * &k[j];
            let delta = Atom::num(if i == j { 1 } else { 0 });
            let a = (&delta - &kk).expand();
            let b = -skew(i, j);
            let terms: Vec<Atom> = [&a * &c, &b * &s, kk].into_iter().filter(|t| !t.is_zero()).collect();
            batch(|ar| ar.sum(&terms))
        })
    })
}

pub(crate) fn matmul(a: &[[Atom; 3]; 3], b: &[[Atom; 3]; 3]) -> [[Atom; 3]; 3] {
    batch(|ar| {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let products: Vec<Atom> = (0..3).map(|k| ar.mul(&a[i][k], &b[k][j])).filter(|p| !p.is_zero()).collect();
                ar.sum(&products)
            })
        })
    })
}

pub(crate) fn transpose(a: &[[Atom; 3]; 3]) -> [[Atom; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i].clone()))
}

impl Frames {
    pub(crate) fn add_root(&mut self, name: &str) -> Frame {
        self.data.push(FrameData { name: name.into(), parent: None, dcm: identity(), omega: zero3(), rotation: None });
        Frame(self.data.len() - 1)
    }

    pub(crate) fn check(&self, f: Frame) -> Result<()> {
        if f.0 < self.data.len() { Ok(()) } else { Err(KaneError::undefined(format!("frame #{}", f.0))) }
    }

    /// The frame's name.
    pub fn name(&self, f: Frame) -> &str {
        &self.data[f.0].name
    }

    /// A new frame rotated from `parent` by `angle` about `axis` (a simple rotation); its
    /// angular velocity relative to `parent` is `angle' * axis`, given by `angle_rate`.
    pub(crate) fn add_simple(
        &mut self,
        name: &str,
        parent: Frame,
        axis: Axis,
        angle: &Atom,
        angle_rate: Atom,
    ) -> Frame {
        let dcm = simple_dcm(axis, angle);
        let mut omega = zero3();
        omega[axis as usize] = angle_rate;
        self.data.push(FrameData {
            name: name.into(),
            parent: Some(parent.0),
            dcm,
            omega,
            rotation: Some((axis, angle.clone())),
        });
        Frame(self.data.len() - 1)
    }

    /// A new frame whose basis vectors are the rows of `dcm` in `parent`'s basis (`b_i = sum_j
    /// dcm[i][j] a_j`), fixed relative to `parent`: a constant rotation.
    pub(crate) fn add_constant(&mut self, name: &str, parent: Frame, dcm: [[Atom; 3]; 3]) -> Frame {
        self.data.push(FrameData { name: name.into(), parent: Some(parent.0), dcm, omega: zero3(), rotation: None });
        Frame(self.data.len() - 1)
    }

    /// A new frame rotated from `parent` by `angle` about the unit vector with components
    /// `axis` (the same in both frames); its angular velocity is filled in at derivation.
    pub(crate) fn add_about(&mut self, name: &str, parent: Frame, axis: &[Atom; 3], angle: &Atom) -> Frame {
        let dcm = axis_angle_dcm(axis, angle);
        self.data.push(FrameData { name: name.into(), parent: Some(parent.0), dcm, omega: zero3(), rotation: None });
        Frame(self.data.len() - 1)
    }

    /// Path from `f` up to the root, `f` first.
    fn path(&self, f: Frame) -> Vec<usize> {
        let mut p = vec![f.0];
        while let Some(parent) = self.data[*p.last().expect("nonempty")].parent {
            p.push(parent);
        }
        p
    }

    /// `M` with `b_i = sum_j M[i][j] a_j` for `b` in frame `from` and `a` in frame `to`,
    /// composed through the nearest common ancestor so no needless trig products appear.
    pub fn dcm(&self, from: Frame, to: Frame) -> [[Atom; 3]; 3] {
        let level = crate::simplify::level();
        let key = (from.0, to.0, level);
        if let Some(m) = self.dcm_cache.borrow().get(&key) {
            return m.clone();
        }
        // The way back is the transpose: composing it would give the same atoms (each entry
        // the same products, in Symbolica's canonical order) after as many sines, cosines and
        // products.
        let back = self.dcm_cache.borrow().get(&(to.0, from.0, level)).map(transpose);
        let m = match back {
            Some(m) => m,
            None => self.compose_dcm(from, to),
        };
        self.dcm_cache.borrow_mut().insert(key, m.clone());
        m
    }

    /// Forget composed matrices (after frame data changed in place).
    pub(crate) fn invalidate(&mut self) {
        self.dcm_cache.get_mut().clear();
    }

    fn compose_dcm(&self, from: Frame, to: Frame) -> [[Atom; 3]; 3] {
        let (pf, pt) = (self.path(from), self.path(to));
        let common = *pf.iter().find(|x| pt.contains(x)).expect("frames share the root");
        // Rotations about parallel axes (planar chains) compose into one rotation by the net
        // angle: cos(q1 - q2) instead of cos(q1) cos(q2) + sin(q1) sin(q2).
        let below = |path: &[usize]| path.iter().take_while(|&&i| i != common).copied().collect::<Vec<_>>();
        let (bf, bt) = (below(&pf), below(&pt));
        let axes: Vec<Option<Axis>> =
            bf.iter().chain(&bt).map(|&i| self.data[i].rotation.as_ref().map(|r| r.0)).collect();
        if let Some(Some(axis)) = axes.first()
            && axes.iter().all(|a| *a == Some(*axis))
        {
            let angles = |path: &[usize]| {
                path.iter().map(|&i| self.data[i].rotation.as_ref().expect("checked").1.clone()).collect::<Vec<_>>()
            };
            let net =
                |plus: &[usize], minus: &[usize]| batch(|ar| ar.sub(&ar.sum(&angles(plus)), &ar.sum(&angles(minus))));
            // Always compose from the later-created frame towards the earlier one and
            // transpose otherwise: no angle is ever negated (Symbolica does not identify
            // sin(-x) with -sin(x)), and cos(q2 - q1) is always written the same way.
            let forward = bt.is_empty() || (!bf.is_empty() && bf[0] > bt[0]);
            return if forward {
                simple_dcm(*axis, &net(&bf, &bt))
            } else {
                transpose(&simple_dcm(*axis, &net(&bt, &bf)))
            };
        }
        let up = |path: &[usize]| {
            let mut m = identity();
            for &i in path.iter().take_while(|&&i| i != common) {
                // m currently maps `from` into frame i; map on into i's parent.
                m = matmul(&m, &self.data[i].dcm);
            }
            m
        };
        let m_from = up(&pf);
        let m_to = up(&pt);
        let m = matmul(&m_from, &transpose(&m_to));
        std::array::from_fn(|i| std::array::from_fn(|j| simplify(&m[i][j])))
    }

    /// Re-express `v` entirely in `frame`.
    pub fn express(&self, v: &Vector, frame: Frame) -> Vector {
        batch(|ar| self.express_in(ar, v, frame))
    }

    /// [`Frames::express`] inside a batch of arithmetic.
    fn express_in(&self, ar: &Arith<'_>, v: &Vector, frame: Frame) -> Vector {
        // Gather every product first and add once (an n-way merge, not repeated
        // re-normalization of a growing sum); zero entries of the DCMs are skipped.
        let mut terms: [Vec<Atom>; 3] = Default::default();
        for (f, c) in &v.terms {
            if *f == frame.0 {
                for i in 0..3 {
                    if !c[i].is_zero() {
                        terms[i].push(c[i].clone());
                    }
                }
            } else {
                let m = self.dcm(Frame(*f), frame);
                for i in 0..3 {
                    if c[i].is_zero() {
                        continue;
                    }
                    for j in 0..3 {
                        if !m[i][j].is_zero() {
                            terms[j].push(ar.mul(&c[i], &m[i][j]));
                        }
                    }
                }
            }
        }
        Vector::from_components(frame, terms.map(|t| ar.sum(&t)))
    }

    /// `a · b`.
    pub fn dot(&self, a: &Vector, b: &Vector) -> Atom {
        batch(|ar| self.dot_in(ar, a, b))
    }

    /// [`Frames::dot`] inside a batch of arithmetic.
    pub(crate) fn dot_in(&self, ar: &Arith<'_>, a: &Vector, b: &Vector) -> Atom {
        let Some(frame) = a.terms.first().map(|t| Frame(t.0)) else { return Atom::num(0) };
        let (x, y) = (self.express_in(ar, a, frame), self.express_in(ar, b, frame));
        let (cx, cy) = (x.components_in(ar, frame), y.components_in(ar, frame));
        ar.sum(&(0..3).map(|i| ar.mul(&cx[i], &cy[i])).filter(|p| !p.is_zero()).collect::<Vec<_>>())
    }

    /// `a × b`, expressed in the frame of `a`'s first term.
    pub fn cross(&self, a: &Vector, b: &Vector) -> Vector {
        let Some(frame) = a.terms.first().map(|t| Frame(t.0)) else { return Vector::zero() };
        if b.is_zero() {
            return Vector::zero();
        }
        let c = batch(|ar| {
            let (x, y) = (self.express_in(ar, a, frame), self.express_in(ar, b, frame));
            let (p, q) = (x.components_in(ar, frame), y.components_in(ar, frame));
            let minor = |i: usize, j: usize| ar.sub(&ar.mul(&p[i], &q[j]), &ar.mul(&p[j], &q[i]));
            [minor(1, 2), minor(2, 0), minor(0, 1)]
        });
        Vector::from_components(frame, c)
    }

    /// Angular velocity of `f` in `base` (sum of the relative angular velocities on the path).
    pub fn ang_vel(&self, f: Frame, base: Frame) -> Vector {
        let mut w = Vector::zero();
        for i in self.path(f) {
            if self.data[i].parent.is_some() {
                w = w + Vector::from_components(Frame(i), self.data[i].omega.clone());
            }
        }
        for i in self.path(base) {
            if self.data[i].parent.is_some() {
                w = w - Vector::from_components(Frame(i), self.data[i].omega.clone());
            }
        }
        w
    }
}
