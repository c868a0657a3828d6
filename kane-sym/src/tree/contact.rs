//! Contacts: frames of a tree the environment holds, and the named sets of them a motion
//! passes through (four feet down, a diagonal pair, flight).
//!
//! A contact holds a frame's origin still (a **point** contact: a foot on the ground, three
//! velocity constraints `v_o = 0`), or the whole frame (a **rigid** contact: a sole flat on the
//! ground, a gripper on a handle, six, `v_o = 0` and `ω = 0`), in world axes. A
//! [`ContactSet`] is checked against its tree where it is declared ([`Tree::contact_set`]):
//! every frame exists and moves, no frame is held twice, and no row of the set's constraint
//! Jacobian `J` depends on the rows before it (a redundant set has no unique contact forces;
//! the rows are named). The same check picks the set's dependent speeds `u_D`
//! ([`super::partition`]), so a set that is accepted can be derived
//! ([`Tree::derive_contacts`]).

use super::model::Tree;
use super::partition::{Partition, partition};
use crate::error::Result;

/// How much of a frame a contact holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactKind {
    /// The frame's origin (three constraints; the contact force, no moment).
    Point,
    /// The whole frame (six constraints; a force at the origin and a moment).
    Rigid,
}

impl ContactKind {
    /// The number of constraints (and of contact force components).
    pub fn rows(self) -> usize {
        match self {
            ContactKind::Point => 3,
            ContactKind::Rigid => 6,
        }
    }

    /// The names of the rows, in order: the force's world components, then the moment's.
    pub(crate) fn row_names(self) -> &'static [&'static str] {
        &["fx", "fy", "fz", "mx", "my", "mz"][..self.rows()]
    }
}

/// A frame of the tree (a link, or a frame declared by [`Tree::frame`]) held by the
/// environment.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Contact {
    pub(crate) frame: String,
    pub(crate) kind: ContactKind,
}

impl Contact {
    /// A point contact at the origin of `frame`.
    pub fn point(frame: &str) -> Contact {
        Contact { frame: frame.into(), kind: ContactKind::Point }
    }

    /// A rigid (6-D) contact holding `frame`.
    pub fn rigid(frame: &str) -> Contact {
        Contact { frame: frame.into(), kind: ContactKind::Rigid }
    }

    /// `frame` (a point contact), `frame:3d` or `frame:6d` (rigid), as the command line
    /// writes contacts.
    ///
    /// ```
    /// use kane_sym::tree::{Contact, ContactKind};
    /// assert_eq!(Contact::parse("left_sole_link:6d").unwrap().kind(), ContactKind::Rigid);
    /// assert_eq!(Contact::parse("FL_FOOT").unwrap(), Contact::point("FL_FOOT"));
    /// assert!(Contact::parse("FL_FOOT:2d").is_err());
    /// ```
    pub fn parse(spec: &str) -> Result<Contact> {
        let (frame, kind) = match spec.rsplit_once(':') {
            None => (spec, ContactKind::Point),
            Some((frame, "3d" | "3D")) => (frame, ContactKind::Point),
            Some((frame, "6d" | "6D")) => (frame, ContactKind::Rigid),
            Some((_, other)) => {
                return Err(crate::KaneError::Unsupported {
                    what: format!(
                        "contact `{}`: the kind `{}` (a contact is `frame`, `frame:3d` or `frame:6d`)",
                        kane_codegen::comment_text(spec),
                        kane_codegen::comment_text(other)
                    ),
                });
            }
        };
        if frame.is_empty() {
            return Err(crate::KaneError::Unsupported { what: format!("contact `{spec}`: no frame named") });
        }
        Ok(Contact { frame: frame.into(), kind })
    }

    /// The frame held.
    pub fn frame(&self) -> &str {
        &self.frame
    }

    /// How much of it.
    pub fn kind(&self) -> ContactKind {
        self.kind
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
    /// Each contact's link, by index into the tree's links.
    pub(crate) links: Vec<usize>,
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

    /// The number of constraints: 3 per point contact, 6 per rigid one.
    pub fn rows(&self) -> usize {
        self.contacts.iter().map(|c| c.kind.rows()).sum()
    }

    /// The dependent speeds `u_D` the set's derivation solves for, by index into the tree's
    /// speeds (one per constraint row, in row order).
    pub fn dependent_speeds(&self) -> &[usize] {
        &self.partition.dependent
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
    /// // A planar leg moves its foot in x and z only: a point contact's y row depends on nothing.
    /// let err = tree.contact_set("stance", &[Contact::point("foot")]).unwrap_err();
    /// assert!(err.to_string().contains("`foot` row `fy`"), "{err}");
    /// ```
    pub fn contact_set(&self, name: &str, contacts: &[Contact]) -> Result<ContactSet> {
        crate::allowance::acquire()?;
        crate::symbols::check_model_name(name)?;
        let at = |c: &Contact| format!("contact set `{name}`: contact `{}`", c.frame);
        let mut links = Vec::with_capacity(contacts.len());
        for (k, c) in contacts.iter().enumerate() {
            let Some(link) = self.link_named(&c.frame) else {
                return Err(self.error(at(c), "names no link or frame of the tree"));
            };
            if contacts[..k].iter().any(|d| d.frame == c.frame) {
                return Err(self.error(at(c), "holds a frame another contact of the set holds"));
            }
            links.push(link.0);
        }
        if contacts.is_empty() {
            return Err(self.error(format!("contact set `{name}`"), "has no contacts"));
        }
        self.check()?;
        let partition = partition(self, contacts, &links).map_err(|(k, row, problem)| {
            let c = &contacts[k];
            self.error(format!("contact set `{name}`: contact `{}` row `{row}`", c.frame), problem)
        })?;
        let tree = (self.name.clone(), self.links.len(), self.joints.len(), self.floating);
        Ok(ContactSet { name: name.into(), tree, contacts: contacts.to_vec(), links, partition })
    }
}
