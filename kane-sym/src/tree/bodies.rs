//! The tree as rigid bodies: links welded by fixed joints merged into one body (their
//! inertias by the parallel-axis theorem, exactly), movable joint `k` carrying body `k + 1`.
//!
//! Each joint of the recursion has one speed. A spherical joint is three of them, one per
//! axis of its child, in a row: the first turns the child's axes by the joint's quaternion
//! (`R_pj R(Q)`), the other two are the identity, and the two bodies between them are
//! massless. The three together have the motion subspace `S = [1; 0]` of one ball joint
//! (the unit twists about the child's axes), so the composite inertias, the subtree wrenches
//! and the articulated-body elimination over the three are those of the one joint (the
//! articulated form's three scalar pivots are the `L D L^T` of its `3 × 3` one). Only the
//! velocity-product acceleration is the joint's, not each step's: `(X V_parent) ×m S ω`,
//! from the twist the joint's first step receives ([`Joint::continues`], `kinematics::Received`).

use super::mass::{MassProperties, Matrix, Vector, add, apply, identity, matmul, zero};
use super::model::{JointType, Tree};
use crate::exact::Exact;

/// A movable joint as the recursion needs it: where it sits in its parent body, how it moves.
pub(crate) struct Joint {
    pub(crate) kind: JointType,
    /// The body it is mounted on (0: the ground).
    pub(crate) parent: usize,
    /// The joint frame's axes and origin in the parent body's axes.
    pub(crate) rotation: Matrix,
    pub(crate) offset: Vector,
    /// Its unit axis, in the joint frame.
    pub(crate) axis: Vector,
    pub(crate) damping: Option<Exact>,
    /// Which of a spherical joint's three speeds it is (about its child's `x`, `y`, `z`);
    /// 0 for a one-speed joint.
    pub(crate) column: usize,
    /// Its coordinates' names (a spherical joint's four on its first step, none on the two
    /// after), and the name its speed and effort are formed from (`u_<speed>`, `tau_<speed>`).
    pub(crate) coordinates: Vec<String>,
    pub(crate) speed: String,
    /// Where its joint's first coordinate stands among the joints' (after a free root's).
    pub(crate) q_at: usize,
}

impl Joint {
    /// A spherical joint's second or third step: its speed's twist added to the first's,
    /// its velocity-product acceleration from the twist the first received.
    pub(crate) fn continues(&self) -> bool {
        self.column > 0
    }
}

/// The tree as bodies: movable joint `k` carries body `k + 1`; body 0 is the root link (the
/// ground, or the free base).
pub(crate) struct Bodies {
    /// The root floats free: six base speeds come first.
    pub(crate) floating: bool,
    /// Gravity's opposite `-g`, the upward acceleration that stands for gravity at the root.
    pub(crate) up: Vector,
    pub(crate) joints: Vec<Joint>,
    pub(crate) mass: Vec<MassProperties>,
    /// Every link in the frames' order (root, then depth-first): its body and its pose in it.
    pub(crate) links: Vec<(String, usize, Matrix, Vector)>,
    /// Every massive link that moves and whose inertial element is named
    /// ([`Tree::name_inertial_parameters`], [`Tree::name_inertial_parameters_of`]), its own
    /// mass properties (in its axes), by index into `links`: the unmerged inertial elements.
    pub(crate) link_masses: Vec<(usize, MassProperties)>,
    /// Each body's mass properties from its links whose numbers are folded in (all but the
    /// named ones): what the named parameters are added to.
    pub(crate) folded: Vec<MassProperties>,
}

impl Tree {
    /// The tree's bodies, joints and links, welded links merged into their bodies: the one
    /// welded-link merge every form and check uses.
    pub(crate) fn bodies(&self) -> Bodies {
        let floating = self.floating;
        let mut at: Vec<(usize, Matrix, Vector)> = vec![(0, identity(), zero())];
        let (mut joints, mut q_at) = (Vec::new(), 0);
        for (j, joint) in self.joints.iter().enumerate() {
            let (body, r, p) = at[joint.parent].clone();
            let moved = apply(&r, &joint.origin.xyz.clone().map(|v| v.exact));
            let rotation = matmul(&r, &self.rotation(j));
            let offset = add(&p, &moved);
            if joint.kind == JointType::Fixed {
                at.push((body, rotation, offset));
                continue;
            }
            let damping = joint.damping.as_ref().map(|v| v.exact.clone());
            let (coordinates, speeds) = (joint.coordinates(), joint.speed_names());
            for (column, speed) in speeds.into_iter().enumerate() {
                let first = column == 0;
                let kind = joint.kind;
                let (parent, rotation, offset) =
                    if first { (body, rotation.clone(), offset.clone()) } else { (joints.len(), identity(), zero()) };
                let axis = if joint.kind == JointType::Spherical { unit(column) } else { joint.axis.clone() };
                let coordinates = if first { coordinates.clone() } else { vec![] };
                let damping = damping.clone();
                joints.push(Joint { kind, parent, rotation, offset, axis, damping, column, coordinates, speed, q_at });
            }
            q_at += coordinates.len();
            at.push((joints.len(), identity(), zero()));
        }
        let mut mass = vec![MassProperties::none(); joints.len() + 1];
        let mut folded = mass.clone();
        let (mut placed, mut link_masses) = (Vec::new(), Vec::new());
        for (l, link) in self.links.iter().enumerate() {
            let (body, r, p) = at[l].clone();
            if let Some(inertial) = &link.inertial {
                let own = MassProperties::of(inertial);
                let moved = own.moved(&r, &p);
                mass[body] = mass[body].merged(&moved);
                // The ground's links do not move: their parameters would change nothing.
                if self.named(l) && !own.mass.is_zero() && (body > 0 || floating) {
                    link_masses.push((placed.len(), own));
                } else {
                    folded[body] = folded[body].merged(&moved);
                }
            }
            placed.push((link.name.clone(), body, r, p));
        }
        let up = self.gravity.clone().map(|v| -v.exact);
        Bodies { floating, up, joints, mass, links: placed, link_masses, folded }
    }
}

/// The unit vector along axis `i`.
fn unit(i: usize) -> Vector {
    std::array::from_fn(|k| Exact::int(i64::from(k == i)))
}

impl Bodies {
    /// The mass properties of the root's body and of each movable joint's child body (a
    /// spherical joint's last step's: the two bodies between its steps are massless).
    #[cfg(feature = "cas")]
    pub(crate) fn joint_masses(&self) -> Vec<MassProperties> {
        let last = |b: &usize| *b == 0 || self.joints.get(*b).is_none_or(|next| !next.continues());
        (0..self.mass.len()).filter(last).map(|b| self.mass[b].clone()).collect()
    }

    /// Move the joints' coordinates `q` (after a free root's) by the joints' speeds `step`
    /// for unit time: `q + step` for a one-speed joint, `Q ⊗ exp(δ)` for a spherical one
    /// (`δ` its three, in the child's axes: the quaternion stays unit). Newton's steps on
    /// closed loops take this path (`closure.rs`).
    pub(crate) fn retract(&self, q: &mut [f64], step: &[f64]) {
        for (k, j) in self.joints.iter().enumerate() {
            match j.kind {
                JointType::Spherical if j.continues() => {}
                JointType::Spherical => {
                    let turned = super::quaternion::exp_times(&q[j.q_at..j.q_at + 4], &step[k..k + 3]);
                    q[j.q_at..j.q_at + 4].copy_from_slice(&turned);
                }
                _ => q[j.q_at] += step[k],
            }
        }
    }

    /// Where each unit quaternion stands among the coordinates (its `x`; `y z w` follow): a
    /// free root's, then each spherical joint's, in order. What the module's
    /// `normalize_coordinates` keeps unit.
    pub(crate) fn quaternions(&self) -> Vec<usize> {
        let nq_base = super::local::base_sizes(self).1;
        let base = self.floating.then_some(super::quaternion::BASE_QUATERNION);
        let joints = self.joints.iter().filter(|j| j.kind == JointType::Spherical && !j.continues());
        base.into_iter().chain(joints.map(|j| nq_base + j.q_at)).collect()
    }

    /// The unit quaternions' coordinates, four to a group ([`Bodies::quaternions`]): the
    /// module's unit-norm groups.
    pub(crate) fn unit_norm(&self) -> Vec<Vec<usize>> {
        self.quaternions().into_iter().map(|i| (i..i + 4).collect()).collect()
    }
}
