//! The dense back-end: a tree handed to the [`System`] path, Kane's sums over every body per
//! pair of speeds, with all that path offers (closed forms a person reads, linearization,
//! energy, the paper's constraints added to it).
//!
//! Every link is a frame and a point of the system at its origin; the links welded by fixed
//! joints are one rigid body (their inertias merged exactly, parallel axes); a revolute joint
//! is a rotation about its axis ([`System::orient_about`]), a prismatic one a point along it,
//! a spherical one a rotation by its quaternion with its speeds the angular velocity in the
//! child's axes ([`System::orient_free`]);
//! each movable joint's effort acts between its child's body and its parent's (a torque pair,
//! or a force pair along the axis). A floating root is Pinocchio's free-flyer through
//! [`System::orient_free`] and [`System::point_tracked`], so the partial velocities stay in
//! the base's axes.

use super::local::{BASE_COORDINATES, BASE_INPUTS, BASE_SPEEDS};
use super::mass::MassProperties;
use super::model::{JointType, Tree};
use crate::error::{KaneError, Result};
use crate::exact::{atoms, matrix_atoms};
use crate::frame::{Frame, transpose};
use crate::system::{Inertia, Point, System};
use crate::vector::Vector;
use symbolica::atom::{Atom, AtomCore};

/// A free-floating base: its frame and origin, and the wrench inputs that act on it.
struct FreeBase {
    frame: Frame,
    point: Point,
    force: [Atom; 3],
    torque: [Atom; 3],
}

/// The free-flyer's symbols and kinematics ([`crate::urdf`], "Floating base").
fn free_base(s: &mut System, root: &str) -> Result<FreeBase> {
    fn declare(s: &mut System, list: &[&str], what: fn(&mut System, &str) -> Result<Atom>) -> Result<[Atom; 3]> {
        let v = list.iter().map(|n| what(s, n)).collect::<Result<Vec<_>>>()?;
        Ok([v[0].clone(), v[1].clone(), v[2].clone()])
    }
    let p = declare(s, &BASE_COORDINATES[..3], System::coordinate)?;
    let [x, y, z] = declare(s, &BASE_COORDINATES[3..6], System::coordinate)?;
    let qw = s.coordinate(BASE_COORDINATES[6])?;
    let v = declare(s, &BASE_SPEEDS[..3], System::speed)?;
    let w = declare(s, &BASE_SPEEDS[3..], System::speed)?;
    let force = declare(s, &BASE_INPUTS[..3], System::input)?;
    let torque = declare(s, &BASE_INPUTS[3..], System::input)?;
    let r = quaternion_rotation(&[x.clone(), y.clone(), z.clone(), qw.clone()]);
    let n = s.inertial_frame();
    let frame = s.orient_free(root, n, transpose(&r), w.clone())?;
    let (origin, at) = (s.origin(), Vector::from_components(n, p.clone()));
    let point = s.point_tracked(root, origin, at, Vector::from_components(frame, v.clone()))?;
    for i in 0..3 {
        let rate = (0..3).fold(Atom::num(0), |acc, j| acc + &r[i][j] * &v[j]);
        s.kinematic(&p[i], rate.expand())?;
    }
    quaternion_kinematics(s, &[x, y, z, qw], &w)?;
    Ok(FreeBase { frame, point, force, torque })
}

/// `R(q)` of the unit quaternion `q = (x, y, z, w)`: its columns are the turned axes in the
/// reference axes (`quaternion.rs` writes the same on the graph).
fn quaternion_rotation(q: &[Atom; 4]) -> [[Atom; 3]; 3] {
    let [x, y, z, qw] = q;
    let (one, two) = (Atom::num(1), Atom::num(2));
    [
        [&one - &two * &(y * y + z * z), &two * &(x * y - z * qw), &two * &(x * z + y * qw)],
        [&two * &(x * y + z * qw), &one - &two * &(x * x + z * z), &two * &(y * z - x * qw)],
        [&two * &(x * z - y * qw), &two * &(y * z + x * qw), &one - &two * &(x * x + y * y)],
    ]
    .map(|row| row.map(|e| e.expand()))
}

/// `q' = q ⊗ (0, ω) / 2` for the unit quaternion `q = (x, y, z, w)` (`ω` in the axes it turns
/// to) as the system's kinematic equations, and `q` a unit-norm group.
fn quaternion_kinematics(s: &mut System, q: &[Atom; 4], w: &[Atom; 3]) -> Result<()> {
    let [x, y, z, qw] = q;
    let rates = [
        qw * &w[0] + y * &w[2] - z * &w[1],
        qw * &w[1] + z * &w[0] - x * &w[2],
        qw * &w[2] + x * &w[1] - y * &w[0],
        -(x * &w[0] + y * &w[1] + z * &w[2]),
    ];
    for (qi, rate) in q.iter().zip(rates) {
        s.kinematic(qi, (rate / Atom::num(2)).expand())?;
    }
    s.unit_norm(&[x, y, z, qw])
}

/// Where a link is: its frame and origin, and the rigid body it belongs to.
#[derive(Clone)]
struct Placed {
    frame: Frame,
    point: Point,
    /// The joint's point, fixed in the parent (where a prismatic joint's reaction acts).
    anchor: Point,
    body: usize,
}

/// A rigid body: links welded by fixed joints, and the movable joint above them.
struct Body {
    frame: Frame,
    point: Point,
    name: String,
    mass: MassProperties,
}

/// Symbols of one movable joint: one of each, or a spherical joint's quaternion `x y z w`
/// and three speeds and efforts (about its child's axes).
struct JointSymbols {
    q: Vec<Atom>,
    u: Vec<Atom>,
    tau: Vec<Atom>,
}

impl Tree {
    /// The tree as a [`System`] (the dense form), after the checks every form runs
    /// ([`Tree::check`]).
    pub fn system(&self) -> Result<System> {
        crate::allowance::acquire()?;
        if self.any_named() {
            let what = format!(
                "named inertial parameters of `{}` (`Import::symbolic_inertia`, `Tree::name_inertial_parameters`, `_of`): \
                 they are in the recursive form (`Import::derive_file`, `Tree::derive`)",
                self.name
            );
            return Err(KaneError::Unsupported { what });
        }
        self.check()?;
        let mut s = System::new(&self.name)?;
        s.set_title(&self.title_for(None));
        s.set_simplification(crate::Simplification::Structural);
        let free = if self.floating { Some(free_base(&mut s, &self.links[0].name)?) } else { None };
        let symbols = self.declare(&mut s)?;
        let n = s.inertial_frame();
        let (root_frame, root_point) = free.as_ref().map_or((n, s.origin()), |b| (b.frame, b.point));
        let ground = Placed { frame: root_frame, point: root_point, anchor: root_point, body: 0 };
        let mut placed: Vec<Placed> = vec![ground];
        let root_name = self.links[0].name.clone();
        let mut bodies =
            vec![Body { frame: root_frame, point: root_point, name: root_name, mass: MassProperties::none() }];
        for j in 0..self.joints.len() {
            let parent = placed[self.joints[j].parent].clone();
            let child = self.place(&mut s, j, &parent, symbols[j].as_ref(), &mut bodies)?;
            placed.push(child);
        }
        // The welded links' inertias, merged into their bodies by the one merge (`bodies.rs`):
        // a body per movable joint, in both.
        for (body, mass) in bodies.iter_mut().zip(self.bodies().joint_masses()) {
            body.mass = mass;
        }
        // On a fixed base the root's body is the ground; on a floating one it moves.
        let moving = if self.floating { 0 } else { 1 };
        for body in bodies.iter().skip(moving).filter(|b| !b.mass.mass.is_zero()) {
            let center = s.point_at(
                &format!("{}_com", body.name),
                body.point,
                Vector::from_components(body.frame, atoms(&body.mass.center)),
            )?;
            let inertia = Inertia::new(body.frame, matrix_atoms(&body.mass.inertia));
            s.rigid_body(&body.name, body.frame, center, body.mass.mass.to_atom(), inertia)?;
        }
        s.gravity(Vector::from_components(n, self.gravity.clone().map(|v| v.exact.to_atom())))?;
        // Every link is a reported frame: the root, then in the joints' order.
        for (l, at) in placed.iter().enumerate() {
            s.kinematic_frame(&self.links[l].name, at.frame, at.point)?;
        }
        for (j, sym) in symbols.iter().enumerate() {
            if let Some(sym) = sym {
                self.efforts(&mut s, j, sym, &placed, &bodies)?;
            }
        }
        if let Some(b) = &free {
            // The base's generalized forces: a force at its origin and a torque, in its axes.
            s.force(b.point, Vector::from_components(b.frame, b.force.clone()))?;
            s.torque(b.frame, Vector::from_components(b.frame, b.torque.clone()))?;
        }
        Ok(s)
    }

    /// Coordinates, speeds and efforts of the movable joints, in order.
    fn declare(&self, s: &mut System) -> Result<Vec<Option<JointSymbols>>> {
        let mut symbols: Vec<Option<JointSymbols>> = (0..self.joints.len()).map(|_| None).collect();
        for j in self.movable() {
            let joint = &self.joints[j];
            let q = joint.coordinates().iter().map(|c| s.coordinate(c)).collect::<Result<Vec<_>>>()?;
            let speeds = joint.speed_names();
            let u = speeds.iter().map(|c| s.speed(&format!("u_{c}"))).collect::<Result<Vec<_>>>()?;
            let tau = speeds.iter().map(|c| s.input(&format!("tau_{c}"))).collect::<Result<Vec<_>>>()?;
            match joint.kind {
                JointType::Spherical => {
                    let q: [Atom; 4] = std::array::from_fn(|i| q[i].clone());
                    quaternion_kinematics(s, &q, &std::array::from_fn(|i| u[i].clone()))?;
                }
                _ => s.kinematic(&q[0], u[0].clone())?,
            }
            symbols[j] = Some(JointSymbols { q, u, tau });
        }
        Ok(symbols)
    }

    /// Place joint `j`'s child link from its parent: the joint frame and point, then the motion.
    fn place(
        &self,
        s: &mut System,
        j: usize,
        parent: &Placed,
        symbols: Option<&JointSymbols>,
        bodies: &mut Vec<Body>,
    ) -> Result<Placed> {
        let joint = &self.joints[j];
        let child_name = &self.links[joint.child].name;
        let rotation = matrix_atoms(&self.rotation(j));
        let offset = joint.origin.xyz.clone().map(|v| v.exact.to_atom());
        let frame = if !joint.origin.is_rotated() {
            parent.frame
        } else {
            s.orient_constant(&format!("{}_origin", joint.name), parent.frame, transpose(&rotation))?
        };
        let point = if offset.iter().all(|v| v.is_zero()) {
            parent.point
        } else {
            s.point_at(
                &format!("{}_origin", joint.name),
                parent.point,
                Vector::from_components(parent.frame, offset.clone()),
            )?
        };
        let Some(sym) = symbols else {
            // Welded: the same body.
            return Ok(Placed { frame, point, anchor: point, body: parent.body });
        };
        let anchor = point;
        let (frame, point) = match joint.kind {
            JointType::Revolute => (s.orient_about(child_name, frame, atoms(&joint.axis), &sym.q[0])?, point),
            JointType::Spherical => {
                let r = quaternion_rotation(&std::array::from_fn(|i| sym.q[i].clone()));
                let omega = std::array::from_fn(|i| sym.u[i].clone());
                (s.orient_free(child_name, frame, transpose(&r), omega)?, point)
            }
            _ => {
                let along = Vector::from_components(frame, atoms(&joint.axis).map(|k| &k * &sym.q[0]));
                (frame, s.point_at(child_name, point, along)?)
            }
        };
        bodies.push(Body { frame, point, name: child_name.clone(), mass: MassProperties::none() });
        Ok(Placed { frame, point, anchor, body: bodies.len() - 1 })
    }

    /// The joint's effort (and damping) between the child's body and the parent's: a torque
    /// about a revolute axis, a force along a prismatic one. On the fixed ground the reaction
    /// does no work and is left out.
    fn efforts(&self, s: &mut System, j: usize, sym: &JointSymbols, placed: &[Placed], bodies: &[Body]) -> Result<()> {
        let joint = &self.joints[j];
        let (child, parent) = (&placed[joint.child], &placed[joint.parent]);
        let effort: Vec<Atom> = sym
            .tau
            .iter()
            .zip(&sym.u)
            .map(|(tau, u)| match &joint.damping {
                Some(d) => tau - &d.exact.to_atom() * u,
                None => tau.clone(),
            })
            .collect();
        // The axis's components are the same in the joint frame and the child's frame; a
        // spherical joint's efforts are the torque's components in the child's axes.
        let components = match joint.kind {
            JointType::Spherical => std::array::from_fn(|i| effort[i].clone()),
            _ => atoms(&joint.axis).map(|k| (&k * &effort[0]).expand()),
        };
        let on_child = Vector::from_components(child.frame, components);
        let grounded = parent.body == 0 && !self.floating;
        match joint.kind {
            JointType::Revolute | JointType::Spherical => {
                s.torque(child.frame, on_child.clone())?;
                if !grounded {
                    s.torque(bodies[parent.body].frame, on_child * &Atom::num(-1))?;
                }
            }
            _ => {
                s.force(child.point, on_child.clone())?;
                if !grounded {
                    // On the parent at the joint's point: the pair shares the axis as its line
                    // of action, so it exerts no couple.
                    s.force(child.anchor, on_child * &Atom::num(-1))?;
                }
            }
        }
        Ok(())
    }
}
