//! The tree as rigid bodies: links welded by fixed joints merged into one body (their
//! inertias by the parallel-axis theorem, exactly), movable joint `k` carrying body `k + 1`.

use super::mass::{MassProperties, Matrix, Vector, add, apply, identity, matmul, zero};
use super::model::{JointType, Tree};
use crate::exact::Exact;

/// A movable joint as the recursion needs it: where it sits in its parent body, how it moves.
pub(crate) struct Joint {
    pub(crate) name: String,
    pub(crate) kind: JointType,
    /// The body it is mounted on (0: the ground).
    pub(crate) parent: usize,
    /// The joint frame's axes and origin in the parent body's axes.
    pub(crate) rotation: Matrix,
    pub(crate) offset: Vector,
    /// Its unit axis, in the joint frame.
    pub(crate) axis: Vector,
    pub(crate) damping: Option<Exact>,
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
    /// Every massive link that moves, its own mass properties (in its axes), by index into
    /// `links`: the unmerged inertial elements, for named inertial parameters.
    pub(crate) link_masses: Vec<(usize, MassProperties)>,
}

impl Tree {
    /// The tree's bodies, joints and links, welded links merged into their bodies: the one
    /// welded-link merge every form and check uses.
    pub(crate) fn bodies(&self) -> Bodies {
        let floating = self.floating;
        let mut at: Vec<(usize, Matrix, Vector)> = vec![(0, identity(), zero())];
        let mut joints = Vec::new();
        for (j, joint) in self.joints.iter().enumerate() {
            let (body, r, p) = at[joint.parent].clone();
            let moved = apply(&r, &joint.origin.xyz.clone().map(|v| v.exact));
            let rotation = matmul(&r, &self.rotation(j));
            let offset = add(&p, &moved);
            if joint.kind == JointType::Fixed {
                at.push((body, rotation, offset));
                continue;
            }
            let (axis, name) = (joint.axis.clone(), joint.coordinate.clone());
            let damping = joint.damping.as_ref().map(|v| v.exact.clone());
            joints.push(Joint { name, kind: joint.kind, parent: body, rotation, offset, axis, damping });
            at.push((joints.len(), identity(), zero()));
        }
        let mut mass = vec![MassProperties::none(); joints.len() + 1];
        let (mut placed, mut link_masses) = (Vec::new(), Vec::new());
        for (l, link) in self.links.iter().enumerate() {
            let (body, r, p) = at[l].clone();
            if let Some(inertial) = &link.inertial {
                let own = MassProperties::of(inertial);
                mass[body] = mass[body].merged(&own.moved(&r, &p));
                // The ground's links do not move: their parameters would change nothing.
                if !own.mass.is_zero() && (body > 0 || floating) {
                    link_masses.push((placed.len(), own));
                }
            }
            placed.push((link.name.clone(), body, r, p));
        }
        let up = self.gravity.clone().map(|v| -v.exact);
        Bodies { floating, up, joints, mass, links: placed, link_masses }
    }
}
