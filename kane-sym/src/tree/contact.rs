//! Contacts: frames of a tree held by the ground or by each other, and the named sets of them
//! a motion passes through (four feet down, a diagonal pair, flight; a closed chain).
//!
//! A contact holds a frame's origin still (a **point** contact: a foot on the ground, three
//! velocity constraints `v_o = 0`), or the whole frame (a **rigid** contact: a sole flat on the
//! ground, a gripper on a handle, six, `v_o = 0` and `ω = 0`), or its origin and its `z` axis
//! (a **revolute** one, five: the frame turns about that axis only), in world axes. Held by
//! another frame of the tree instead of the ground, it is a **loop closure**: the same rows of
//! the two frames' relative motion (the point on point, 3; the frame on frame, 6; the frames
//! sharing the first's `z` axis, 5), which close a tree into a parallel mechanism. A
//! [`ContactSet`] is checked against its tree where it is declared ([`Tree::contact_set`]):
//! every frame exists, no frame is held twice, a contact constrains something, and no row of
//! the set's constraint Jacobian `J` depends on the rows before it (a redundant set has no
//! unique contact forces; the row is named). A row no joint can move at all (the out-of-plane
//! rows of a planar mechanism) is no constraint: it is left out, its force component is zero
//! (the minimum-norm choice, as a regularized KKT solver gives). The same check picks the
//! set's dependent speeds `u_D` ([`super::partition`]), so a set that is accepted can be
//! derived ([`Tree::derive_contacts`]).

use super::bodies::Bodies;
use super::kinematics::{frame_biases, frame_jacobians, poses, world};
use super::local::Local;
use super::model::Tree;
use super::partition::{Partition, partition};
use super::rnea::root_motion;
use super::spatial::cross;
use crate::error::Result;
use kane_codegen::{Graph, NodeId};

/// How much of a frame a contact holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactKind {
    /// The frame's origin (three constraints; the contact force, no moment).
    Point,
    /// The origin and the frame's `z` axis: it turns about that axis only (five constraints;
    /// the force, and the moment about the frame's own `x` and `y` axes).
    Revolute,
    /// The whole frame (six constraints; a force at the origin and a moment).
    Rigid,
}

impl ContactKind {
    /// The number of constraints (and of contact force components).
    pub fn rows(self) -> usize {
        match self {
            ContactKind::Point => 3,
            ContactKind::Revolute => 5,
            ContactKind::Rigid => 6,
        }
    }

    /// The names of the rows, in order: the force's world components, then the moment's
    /// (a revolute contact's about the frame's own `x` and `y` axes).
    pub(crate) fn row_names(self) -> &'static [&'static str] {
        &["fx", "fy", "fz", "mx", "my", "mz"][..self.rows()]
    }
}

/// A frame of the tree (a link, or a frame declared by [`Tree::frame`]) held by the ground or,
/// closing a loop, by another frame of the tree.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Contact {
    pub(crate) frame: String,
    /// The frame that holds it (`None`: the ground).
    pub(crate) other: Option<String>,
    pub(crate) kind: ContactKind,
}

impl Contact {
    /// `frame` held by the ground, as `kind` says.
    pub fn new(kind: ContactKind, frame: &str) -> Contact {
        Contact { frame: frame.into(), other: None, kind }
    }

    /// A point contact with the ground at the origin of `frame`.
    pub fn point(frame: &str) -> Contact {
        Contact::new(ContactKind::Point, frame)
    }

    /// A rigid (6-D) contact with the ground holding `frame`.
    pub fn rigid(frame: &str) -> Contact {
        Contact::new(ContactKind::Rigid, frame)
    }

    /// A loop closure: `frame` held by `other` as `kind` says (their origins together, and
    /// for a revolute closure the frames' `z` axes along one line; for a rigid one, the frames
    /// welded). Its force is the one on `frame`; `other` bears the opposite.
    pub fn closure(kind: ContactKind, frame: &str, other: &str) -> Contact {
        Contact { frame: frame.into(), other: Some(other.into()), kind }
    }

    /// A contact as the command line writes it: `frame` (a point contact with the ground),
    /// `frame:3d`, `frame:5d` (revolute) or `frame:6d` (rigid); `frame=other[:kind]`, a loop
    /// closure.
    ///
    /// ```
    /// use kane_sym::tree::{Contact, ContactKind};
    /// assert_eq!(Contact::parse("left_sole_link:6d").unwrap().kind(), ContactKind::Rigid);
    /// assert_eq!(Contact::parse("FL_FOOT").unwrap(), Contact::point("FL_FOOT"));
    /// assert_eq!(Contact::parse("rod_end=crank_end:5d").unwrap(), Contact::closure(ContactKind::Revolute, "rod_end", "crank_end"));
    /// assert!(Contact::parse("FL_FOOT:2d").is_err());
    /// ```
    pub fn parse(spec: &str) -> Result<Contact> {
        let bad = |why: &str| crate::KaneError::Unsupported {
            what: format!("contact `{}`: {why}", kane_codegen::comment_text(spec)),
        };
        let (frames, kind) = match spec.rsplit_once(':') {
            None => (spec, ContactKind::Point),
            Some((frames, "3d" | "3D")) => (frames, ContactKind::Point),
            Some((frames, "5d" | "5D")) => (frames, ContactKind::Revolute),
            Some((frames, "6d" | "6D")) => (frames, ContactKind::Rigid),
            Some(_) => return Err(bad("the kind is `3d`, `5d` or `6d` (`frame[=other][:kind]`)")),
        };
        let (frame, other) = match frames.split_once('=') {
            Some((frame, other)) => (frame, Some(other)),
            None => (frames, None),
        };
        if frame.is_empty() || other.is_some_and(str::is_empty) {
            return Err(bad("a frame is not named"));
        }
        Ok(Contact { frame: frame.into(), other: other.map(String::from), kind })
    }

    /// The frame held.
    pub fn frame(&self) -> &str {
        &self.frame
    }

    /// The frame that holds it (`None`: the ground).
    pub fn other(&self) -> Option<&str> {
        self.other.as_deref()
    }

    /// How much of it.
    pub fn kind(&self) -> ContactKind {
        self.kind
    }

    /// Its name in the generated module's `CONTACTS`: the frame, or `frame=other` for a
    /// closure (`CONTACT_SIZES` tells the kinds apart).
    pub fn name(&self) -> String {
        match &self.other {
            Some(other) => format!("{}={other}", self.frame),
            None => self.frame.clone(),
        }
    }
}

/// A named set of contacts on one tree, checked against it ([`Tree::contact_set`]).
#[derive(Clone, Debug)]
pub struct ContactSet {
    pub(crate) name: String,
    /// The tree it was checked against: its name, links, joints and whether it floats (a set
    /// is derived only on that tree as it was).
    pub(crate) tree: (String, usize, usize, bool),
    pub(crate) contacts: Vec<Contact>,
    /// Each contact's link and the link that holds it (`None`: the ground), by index into the
    /// tree's links.
    pub(crate) links: Vec<(usize, Option<usize>)>,
    /// The contact whose leg [`Tree::contact_set_sparing`] spares, by index into `contacts`.
    pub(crate) spare: Option<usize>,
    /// The actuated joints ([`Tree::actuate`]) by name, and their speeds, by index into the
    /// tree's speeds, in the order named.
    pub(crate) actuated: Vec<(String, Vec<usize>)>,
    pub(crate) partition: Partition,
}

impl ContactSet {
    /// The set's name (the generated module is `<tree>_<set>`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The contacts, in the order declared (the order of their forces).
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// The number of constraints: each contact's rows (3, 5 or 6) but those no joint moves.
    pub fn rows(&self) -> usize {
        self.partition.rows.len()
    }

    /// The dependent speeds `u_D` the set's derivation solves for, by index into the tree's
    /// speeds (one per constraint row, in row order).
    pub fn dependent_speeds(&self) -> &[usize] {
        &self.partition.dependent
    }

    /// The actuated speeds ([`Tree::actuate`]), by index into the tree's speeds, in the order
    /// their joints were named: what the module's `actuator_efforts` returns efforts for.
    pub fn actuated_speeds(&self) -> Vec<usize> {
        self.actuated.iter().flat_map(|(_, speeds)| speeds.iter().copied()).collect()
    }
}

impl Tree {
    /// The contact set `name` (a valid identifier) of `contacts` on this tree, checked now:
    /// every frame exists and is moved by some joint, none is held twice, and the set's
    /// constraints are independent (no row of `J` a combination of the rows before it, at a
    /// generic configuration; the dependent rows are named). Its dependent speeds are chosen
    /// here too ([`ContactSet::dependent_speeds`]).
    ///
    /// ```
    /// use kane_sym::tree::{Contact, Inertial, JointType, Origin, Tree};
    /// let mut tree = Tree::new("leg", "ground").unwrap();
    /// let o = |z: f64| Origin::xyz([0.0, 0.0, z]).unwrap();
    /// let hip = tree.joint("hip", JointType::Revolute, tree.root(), o(1.0), [0, 1, 0], "thigh").unwrap();
    /// let knee = tree.joint("knee", JointType::Revolute, hip, o(-0.5), [0, 1, 0], "shank").unwrap();
    /// tree.inertial(knee, Inertial::point(1, o(-0.25)).unwrap()).unwrap();
    /// tree.frame("foot", knee, o(-0.5)).unwrap();
    /// // A planar leg moves its foot in x and z only: the y row is no constraint, left out.
    /// let stance = tree.contact_set("stance", &[Contact::point("foot")]).unwrap();
    /// assert_eq!(stance.rows(), 2);
    /// // Two points of the shank: the second adds nothing the first does not hold.
    /// let err = tree.contact_set("both", &[Contact::point("foot"), Contact::point("shank")]).unwrap_err();
    /// assert!(err.to_string().contains("`shank` row `fx`"), "{err}");
    /// ```
    pub fn contact_set(&self, name: &str, contacts: &[Contact]) -> Result<ContactSet> {
        self.contact_set_with(name, contacts, None, vec![])
    }

    /// [`Tree::contact_set`] with another partition: the rows of the contact at `spare` (a
    /// frame of `contacts`) take their dependent speeds from a free base (or the shallowest
    /// joints) instead of its own leg, so the set's equations stay well conditioned where
    /// that leg folds or stretches, a toggle position of the first partition. The two
    /// modules have the same speeds in other orders, and `kane_runtime::Partitioned` switches
    /// between them as it does for the zoo's four-bar.
    pub fn contact_set_sparing(&self, name: &str, contacts: &[Contact], spare: &str) -> Result<ContactSet> {
        let Some(k) = contacts.iter().position(|c| c.frame == spare) else {
            let problem = format!("spares `{spare}`, which none of its contacts holds");
            return Err(self.error(format!("contact set `{name}`"), problem));
        };
        self.contact_set_with(name, contacts, Some(k), vec![])
    }

    /// The set `set` with the joints `joints` driven (a closed chain's motors): their speeds
    /// are kept among the independent ones (the partition is chosen again without them as
    /// pivots), and the set's module gains `actuator_efforts`, the efforts those joints need
    /// for accelerations of theirs a caller asks for, the other independent speeds moving as
    /// the dynamics make them. Refused, naming the joint, where one is not a movable joint of
    /// the tree or is named twice, and where the set cannot be held without moving one of them
    /// as a dependent speed (the actuated joints are not independent under the set), and where
    /// the set was declared on another tree. `joints` are all the set's actuators: a set
    /// already actuated gets these instead of its own.
    ///
    /// ```
    /// use kane_sym::tree::{Contact, ContactKind, Inertial, JointType, Origin, Tree};
    /// // A planar four-bar: a crank and a coupler on one side, a rocker on the other, the
    /// // coupler's end closed on the rocker's by a revolute closure.
    /// let mut tree = Tree::new("four_bar", "ground").unwrap();
    /// let o = |x: f64, z: f64| Origin::xyz([x, 0.0, z]).unwrap();
    /// let crank = tree.joint("crank", JointType::Revolute, tree.root(), o(0.0, 0.0), [0, 1, 0], "l1").unwrap();
    /// tree.inertial(crank, Inertial::point(1, o(0.0, 0.1)).unwrap()).unwrap();
    /// let coupler = tree.joint("coupler", JointType::Revolute, crank, o(0.0, 0.2), [0, 1, 0], "l2").unwrap();
    /// tree.inertial(coupler, Inertial::point(1, o(0.25, 0.0)).unwrap()).unwrap();
    /// tree.frame("coupler_end", coupler, o(0.45, 0.0)).unwrap();
    /// let rocker = tree.joint("rocker", JointType::Revolute, tree.root(), o(0.4, 0.0), [0, 1, 0], "l3").unwrap();
    /// tree.inertial(rocker, Inertial::point(1, o(0.0, 0.15)).unwrap()).unwrap();
    /// tree.frame("rocker_end", rocker, o(0.0, 0.3)).unwrap();
    /// let closed = tree.contact_set("closed", &[Contact::closure(ContactKind::Point, "coupler_end", "rocker_end")]).unwrap();
    /// let driven = tree.actuate(&closed, &["crank"]).unwrap();
    /// assert_eq!(driven.actuated_speeds(), vec![0]);
    /// let err = tree.actuate(&closed, &["crank", "rocker"]).unwrap_err();
    /// assert!(err.to_string().contains("actuated"), "{err}");
    /// ```
    pub fn actuate(&self, set: &ContactSet, joints: &[&str]) -> Result<ContactSet> {
        let at = |joint: &str| format!("contact set `{}`: actuated joint `{joint}`", set.name);
        if set.tree != (self.name.clone(), self.links.len(), self.joints.len(), self.floating) {
            let problem = "was declared on another tree (or on this one before it changed)";
            return Err(self.error(format!("contact set `{}`", set.name), problem));
        }
        if joints.is_empty() {
            return Err(self.error(format!("contact set `{}`", set.name), "is actuated by no joint: name one at least"));
        }
        let base = if self.floating { super::local::BASE_SPEEDS.len() } else { 0 };
        let speeds = self.speed_names();
        let mut actuated: Vec<(String, Vec<usize>)> = vec![];
        for &name in joints {
            let Some(joint) = self.joints.iter().find(|j| j.name == name) else {
                return Err(self.error(at(name), "is no joint of the tree"));
            };
            if joint.kind == super::model::JointType::Fixed {
                return Err(self.error(at(name), "is fixed: it has no speed to drive"));
            }
            if actuated.iter().any(|(n, _)| n == name) {
                return Err(self.error(at(name), "is named twice"));
            }
            let own = joint.speed_names().into_iter().map(|s| format!("u_{s}"));
            let indices = own.map(|s| base + speeds.iter().position(|t| *t == s).expect("a movable joint's speeds"));
            actuated.push((name.to_string(), indices.collect()));
        }
        self.contact_set_with(&set.name, &set.contacts, set.spare, actuated)
    }

    fn contact_set_with(
        &self,
        name: &str,
        contacts: &[Contact],
        spare: Option<usize>,
        actuated: Vec<(String, Vec<usize>)>,
    ) -> Result<ContactSet> {
        crate::names::check_model_name(name)?;
        let at = |c: &Contact| format!("contact set `{name}`: contact `{}`", c.name());
        let mut links = Vec::with_capacity(contacts.len());
        for (k, c) in contacts.iter().enumerate() {
            let link = |frame: &str| {
                let problem = format!("names `{frame}`, no link or frame of the tree");
                self.link_named(frame).map(|l| l.0).ok_or_else(|| self.error(at(c), problem))
            };
            let (held, by) = (link(&c.frame)?, c.other.as_deref().map(link).transpose()?);
            if by == Some(held) {
                return Err(self.error(at(c), "holds a frame by itself"));
            }
            if contacts[..k].iter().any(|d| d.frame == c.frame && d.other == c.other) {
                return Err(self.error(at(c), "holds a frame another contact of the set holds"));
            }
            links.push((held, by));
        }
        if contacts.is_empty() {
            return Err(self.error(format!("contact set `{name}`"), "has no contacts"));
        }
        self.check()?;
        let bodies = self.bodies();
        let body = |l: usize| bodies.links[l].1;
        for (c, &(held, by)) in contacts.iter().zip(&links) {
            if by.is_some_and(|b| body(b) == body(held)) {
                return Err(self.error(at(c), "closes a loop within one rigid body (the frames are welded together)"));
            }
        }
        let driven: Vec<usize> = actuated.iter().flat_map(|(_, s)| s.iter().copied()).collect();
        let partition = partition(&bodies, contacts, &links, spare, &driven).map_err(|(k, row, problem)| {
            let c = &contacts[k];
            let at = match row {
                Some(row) => format!("contact set `{name}`: contact `{}` row `{row}`", c.name()),
                None => at(c),
            };
            self.error(at, problem)
        })?;
        let tree = (self.name.clone(), self.links.len(), self.joints.len(), self.floating);
        Ok(ContactSet { name: name.into(), tree, contacts: contacts.to_vec(), links, spare, actuated, partition })
    }
}

/// Every row of every contact (3, 5 or 6 each, in order) on the graph: its `J` row (`n`
/// entries, the tree's order of speeds) and its `J' u`. A row is the first frame's motion less
/// the second's (the ground's is zero), from the forward pass ([`super::kinematics`]):
/// linear velocities of the origins and angular velocities, world axes; a revolute
/// contact's last two rows are the relative angular velocity along the first frame's `x`
/// and `y` axes `e`, whose rate is `e · Δα + (ω × e) · Δω`.
pub(crate) fn constraint_rows(
    g: &mut Graph,
    bodies: &Bodies,
    kin: &Local,
    contacts: &[Contact],
    links: &[(usize, Option<usize>)],
    u: &[NodeId],
) -> Result<(Vec<Vec<NodeId>>, Vec<NodeId>)> {
    let n = u.len();
    let mut frames: Vec<usize> = links.iter().flat_map(|&(a, b)| std::iter::once(a).chain(b)).collect();
    frames.sort_unstable();
    frames.dedup();
    let zero = vec![g.int(0); n];
    let (rotation, origin) = world(g, bodies, kin);
    let poses = poses(g, bodies, &frames, &rotation, &origin)?;
    let jacobians = frame_jacobians(g, bodies, kin, &frames, (&rotation, &origin), &poses);
    let root_velocity = root_motion(g, bodies, kin, u, &zero)?.0;
    let biases = frame_biases(g, bodies, kin, &frames, &rotation, u, root_velocity)?;
    // Row r of a frame's (J, J' u): the ground's are zero.
    let at = |link: usize| frames.iter().position(|&f| f == link).expect("every contact frame is listed");
    let motion = |g: &mut Graph, f: Option<usize>, r: usize| -> (Vec<NodeId>, NodeId) {
        match f.map(at) {
            Some(f) => (jacobians[(6 * f + r) * n..(6 * f + r + 1) * n].to_vec(), biases[6 * f + r]),
            None => (vec![g.int(0); n], g.int(0)),
        }
    };
    let (mut rows, mut rates) = (vec![], vec![]);
    for (c, &(a, b)) in contacts.iter().zip(links) {
        let mut relative = Vec::with_capacity(6);
        for r in 0..6 {
            let ((ja, ra), (jb, rb)) = (motion(g, Some(a), r), motion(g, b, r));
            let row: Vec<NodeId> = ja.iter().zip(&jb).map(|(&x, &y)| difference(g, x, y)).collect();
            relative.push((row, difference(g, ra, rb)));
        }
        let linear = if c.kind == ContactKind::Revolute { 3 } else { c.kind.rows() };
        for (row, rate) in relative.iter().take(linear) {
            rows.push(row.clone());
            rates.push(*rate);
        }
        if c.kind == ContactKind::Revolute {
            let f = 12 * at(a);
            // The first frame's angular velocity `J_ω u`, which turns its axes.
            let omega: Vec<NodeId> = (3..6)
                .map(|r| {
                    let (j, _) = motion(g, Some(a), r);
                    let terms: Vec<NodeId> = j.iter().zip(u).map(|(&x, &v)| g.mul([x, v])).collect();
                    g.add_kept(terms)
                })
                .collect();
            for i in 0..2 {
                // Column i of the frame's rotation (row-major after its origin in the pose).
                let e = [poses[f + 3 + i], poses[f + 6 + i], poses[f + 9 + i]];
                let row: Vec<NodeId> = (0..n)
                    .map(|k| {
                        let terms: Vec<NodeId> = (0..3).map(|d| g.mul([e[d], relative[3 + d].0[k]])).collect();
                        g.add_kept(terms)
                    })
                    .collect();
                let de = cross(g, &[omega[0], omega[1], omega[2]], &e);
                let mut terms: Vec<NodeId> = (0..3).map(|d| g.mul([e[d], relative[3 + d].1])).collect();
                for d in 0..3 {
                    let w: Vec<NodeId> = (0..n).map(|k| g.mul([relative[3 + d].0[k], u[k]])).collect();
                    let dw = g.add_kept(w);
                    terms.push(g.mul([de[d], dw]));
                }
                rows.push(row);
                rates.push(g.add_kept(terms));
            }
        }
    }
    Ok((rows, rates))
}

/// `x - y`, structural zeros dropped.
pub(crate) fn difference(g: &mut Graph, x: NodeId, y: NodeId) -> NodeId {
    let minus = g.neg(y);
    g.add_kept([x, minus])
}
