//! A configuration that closes a contact set's loops, for the checks where the set is declared
//! ([`super::partition`]): Newton's method on the closures' position residuals, from generic
//! configurations, in `f64`.
//!
//! Each closure's residual pairs with its velocity rows ([`super::contact::constraint_rows`]),
//! whose rates they are at the closed configuration: the origins' offset `p_a - p_b` (the
//! linear rows); for a rigid closure `½ Σ_i b_i × a_i` over the frames' axes (rate
//! `ω_a - ω_b`); for a revolute one `e · (z_b × z_a)` for the first frame's `x` and `y` axes
//! `e` (rate `e · (ω_a - ω_b)`). So the rows are the residuals' Jacobian there, and each
//! Newton step is the minimum-norm joint motion `δ = J^T (J J^T)^{-1} r` over the joints (a free
//! base stays put: moving it moves both frames alike).

use super::bodies::Bodies;
use super::contact::{Contact, ContactKind};
use super::kinematics::{poses, world};
use super::local::Local;
use super::partition::NO_MOTION;
use super::spatial::{V3, add3, cross};
use crate::error::Result;
use kane_codegen::{Graph, NodeId, Var, VarKind};

/// The closures' residuals on the graph, each with the index of the velocity row it pairs with.
pub(crate) struct Closure {
    residual: Vec<NodeId>,
    rows: Vec<usize>,
}

/// Newton steps from one start before the next is tried, and starts tried.
const STEPS: usize = 60;
const STARTS: u64 = 12;

/// Closed when every residual is below this (metres, radians): round-off of O(1) poses.
const CLOSED: f64 = 1e-13;

/// The largest joint step (radians, metres): a step beyond it is scaled down.
const LARGEST_STEP: f64 = 0.5;

/// Where a ground contact is held: its origin and, for a rigid or revolute contact, its axes
/// (a unit quaternion `x y z w`, frame to world), as graph nodes (the module's parameters).
pub(crate) struct Anchor {
    pub(crate) origin: V3,
    pub(crate) quaternion: Option<[NodeId; 4]>,
}

/// The position residuals of `contacts` (each with the index of the velocity row it pairs
/// with, into every row of the set): a loop closure's always, a ground contact's where
/// `anchors` gives where it is held.
pub(crate) fn residuals(
    g: &mut Graph,
    bodies: &Bodies,
    kin: &Local,
    contacts: &[Contact],
    links: &[(usize, Option<usize>)],
    anchors: &[Option<Anchor>],
) -> Result<(Vec<NodeId>, Vec<usize>)> {
    let (rotation, origin) = world(g, bodies, kin);
    let (mut residual, mut rows, mut at) = (vec![], vec![], 0);
    for (k, (c, &(a, b))) in contacts.iter().zip(links).enumerate() {
        let pa = poses(g, bodies, &[a], &rotation, &origin)?;
        let axis = |p: &[NodeId], j: usize| -> V3 { [p[3 + j], p[6 + j], p[9 + j]] };
        // The holder's origin and axes: the other frame's, or the anchor's.
        let holder: Option<(V3, Option<[V3; 3]>)> = match (b, anchors.get(k).and_then(Option::as_ref)) {
            (Some(b), _) => {
                let pb = poses(g, bodies, &[b], &rotation, &origin)?;
                Some(([pb[0], pb[1], pb[2]], Some([axis(&pb, 0), axis(&pb, 1), axis(&pb, 2)])))
            }
            (None, Some(anchor)) => {
                let axes = anchor.quaternion.map(|q| {
                    let r = super::quaternion::rotation(g, &q);
                    std::array::from_fn(|j| [r[0][j], r[1][j], r[2][j]])
                });
                Some((anchor.origin, axes))
            }
            (None, None) => None,
        };
        if let Some((ob, axes_b)) = holder {
            for i in 0..3 {
                let minus = g.neg(ob[i]);
                residual.push(g.add([pa[i], minus]));
                rows.push(at + i);
            }
            match (c.kind, axes_b) {
                (ContactKind::Rigid, Some(eb)) => {
                    let mut sum = [g.int(0); 3];
                    for (j, e) in eb.iter().enumerate() {
                        let term = cross(g, e, &axis(&pa, j));
                        sum = add3(g, &sum, &term);
                    }
                    for (i, s) in sum.into_iter().enumerate() {
                        residual.push(g.scale(kane_codegen::Rational::new(1, 2).expect("a half"), s));
                        rows.push(at + 3 + i);
                    }
                }
                (ContactKind::Revolute, Some(eb)) => {
                    let misaligned = cross(g, &eb[2], &axis(&pa, 2));
                    for j in 0..2 {
                        let e = axis(&pa, j);
                        let terms: Vec<NodeId> = (0..3).map(|i| g.mul([e[i], misaligned[i]])).collect();
                        residual.push(g.add(terms));
                        rows.push(at + 3 + j);
                    }
                }
                _ => {}
            }
        }
        at += c.kind.rows();
    }
    Ok((residual, rows))
}

impl Closure {
    /// The residuals of the set's loop closures, or `None` without any.
    pub(crate) fn new(
        g: &mut Graph,
        bodies: &Bodies,
        kin: &Local,
        contacts: &[Contact],
        links: &[(usize, Option<usize>)],
    ) -> Result<Option<Closure>> {
        if links.iter().all(|(_, b)| b.is_none()) {
            return Ok(None);
        }
        let (residual, rows) = residuals(g, bodies, kin, contacts, links, &[])?;
        Ok(Some(Closure { residual, rows }))
    }

    /// A configuration near `start` (or near another generic one) where every closure holds:
    /// `jacobian(q)` gives every velocity row of the set at `q`; a free base stays put.
    pub(crate) fn close(
        &self,
        g: &Graph,
        start: Vec<f64>,
        jacobian: &dyn Fn(&[f64]) -> Vec<Vec<f64>>,
        bodies: &Bodies,
    ) -> Option<Vec<f64>> {
        let quaternions = bodies.quaternions();
        for seed in 0..STARTS {
            let q = if seed == 0 {
                start.clone()
            } else {
                super::partition::configuration(start.len(), &quaternions, seed)
            };
            if let Some(q) = self.newton(g, q, jacobian, bodies) {
                return Some(q);
            }
        }
        None
    }

    fn newton(
        &self,
        g: &Graph,
        mut q: Vec<f64>,
        jacobian: &dyn Fn(&[f64]) -> Vec<Vec<f64>>,
        bodies: &Bodies,
    ) -> Option<Vec<f64>> {
        let (nb, nqb) = super::local::base_sizes(bodies);
        for _ in 0..STEPS {
            let r = g.eval(&self.residual, &|v: Var| if v.kind == VarKind::Coordinate { q[v.index] } else { 0.0 });
            if r.iter().all(|x| x.abs() < CLOSED) {
                return Some(q);
            }
            let all = jacobian(&q);
            // A row no joint moves (a planar loop's out-of-plane ones) is no constraint: its
            // residual is what the mechanism's geometry makes it, and Newton cannot change it.
            let largest = all.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
            let moved = |i: usize| all[i][nb..].iter().any(|x| x.abs() > NO_MOTION * largest);
            let (mut j, mut rm) = (vec![], vec![]);
            for (k, &i) in self.rows.iter().enumerate() {
                if moved(i) {
                    j.push(&all[i][nb..]);
                    rm.push(r[k]);
                } else if !(r[k].abs() < CLOSED) {
                    return None;
                }
            }
            let step = minimum_norm_step(&j, &rm)?;
            let largest = step.iter().fold(0.0f64, |s, x| s.max(x.abs()));
            let scale = if largest > LARGEST_STEP { LARGEST_STEP / largest } else { 1.0 };
            let step: Vec<f64> = step.iter().map(|d| -scale * d).collect();
            bodies.retract(&mut q[nqb..], &step);
        }
        None
    }
}

/// `J^T (J J^T)^{-1} r`, by Gaussian elimination with partial pivoting on `J J^T` (`None` where
/// it is singular: rows that lose rank along the way; the next start is tried).
fn minimum_norm_step(j: &[&[f64]], r: &[f64]) -> Option<Vec<f64>> {
    let m = j.len();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut a: Vec<Vec<f64>> = (0..m).map(|i| (0..m).map(|k| dot(j[i], j[k])).collect()).collect();
    let mut y = r.to_vec();
    let scale = a.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
    for col in 0..m {
        let pivot = (col..m).max_by(|&x, &z| a[x][col].abs().total_cmp(&a[z][col].abs()))?;
        if !(a[pivot][col].abs() > 1e-14 * scale) {
            return None;
        }
        a.swap(col, pivot);
        y.swap(col, pivot);
        for row in col + 1..m {
            let f = a[row][col] / a[col][col];
            for k in col..m {
                a[row][k] -= f * a[col][k];
            }
            y[row] -= f * y[col];
        }
    }
    for row in (0..m).rev() {
        let s: f64 = (row + 1..m).map(|k| a[row][k] * y[k]).sum();
        y[row] = (y[row] - s) / a[row][row];
    }
    let n = j.first().map_or(0, |row| row.len());
    Some((0..n).map(|k| (0..m).map(|i| j[i][k] * y[i]).sum()).collect())
}
