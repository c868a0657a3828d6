//! Robots from URDF files: a parser (`parse.rs`) and a translation of the file into a
//! [`Tree`] ([`Import::tree_file`]) through the tree's own API, the file's numbers kept exact.
//! The tree derives the robot in either form ([`Form`]): [`Import::file`] is
//! [`Tree::system`], [`Import::derive_file`] is [`Tree::derive`] in the recursive form.
//!
//! ```no_run
//! use kane_sym::urdf::{Import, Mimic};
//! // The panda's second finger joint mimics the first: give it a coordinate of its own.
//! let panda = Import::new().mimic(Mimic::Independent).file("robots/panda.urdf").unwrap();
//! assert_eq!(panda.coordinate_names().len(), 9);
//! ```
//!
//! What a file becomes (fixed base; "Floating base" below frees the root):
//! - **Joints**: one coordinate per `revolute`, `continuous` or `prismatic` joint, named as the
//!   joint (made a valid name: other characters become `_`); its speed `u_<joint>` with
//!   `q' = u`; its effort, an input `tau_<joint>` (a torque about the axis, a force along it)
//!   acting between the parent and child links. Order: depth-first over the tree from the
//!   root link, a link's children in the byte order of their joints' names: Pinocchio's
//!   order (urdfdom, its URDF reader, keeps the joints in a map by name).
//! - **Frames**: every link is a kinematic frame (a link of the tree) at its origin,
//!   the root first, then in the joints' order (Pinocchio's BODY frames, in its order).
//! - **Geometry**: a joint's `<origin xyz rpy>` places its frame in the parent link's frame
//!   (`R = Rz(yaw) Ry(pitch) Rx(roll)`), the motion about or along its unit `<axis>` (default
//!   `1 0 0`) follows. Every link is a frame named after it; its origin a point of that name.
//! - **Bodies**: links welded by `fixed` joints are one rigid body, their inertias merged
//!   exactly (parallel axes); each link stays a frame. A link without `<inertial>` (or of mass
//!   zero with zero inertia) is massless. The root link is the fixed ground.
//! - **Loads**: gravity 9.81 m/s² along the world's −z; on request ([`Import::damping`]) each
//!   `<dynamics damping="d">` as a viscous effort `−d u` (off by default, as in Pinocchio's
//!   algorithms).
//! - **Numbers**: exact decimals, so the derivation folds them. Sines and cosines of the
//!   `rpy` angles are not rational; they enter as the shortest decimals of their `f64` values
//!   (an angle written `1.5708` is not π/2 and is not made so).
//!
//! # Floating base
//!
//! [`Import::floating_base`] frees the root link, as Pinocchio's `JointModelFreeFlyer`:
//! coordinates `base_x, base_y, base_z` (the root link's origin in the world) and the unit
//! quaternion `base_qx, base_qy, base_qz, base_qw` (root link to world, Hamilton, scalar
//! last), first; speeds `base_vx, base_vy, base_vz` (the origin's velocity) and
//! `base_wx, base_wy, base_wz` (the angular velocity), both in the root link's axes, first;
//! inputs `base_fx, base_fy, base_fz` and `base_mx, base_my, base_mz`, the force at the
//! origin and the torque on the root link in its axes (the base's generalized forces: zero
//! for a robot nothing pushes, what `inverse_dynamics` returns for the base). Kinematics:
//! `p' = R(q) v`, `q' = q ⊗ (0, ω) / 2`, which keeps `|q|` constant on an exact motion;
//! `R(q)` is the rotation of a unit quaternion, so the quaternion is a unit-norm group
//! ([`System::unit_norm`](crate::System::unit_norm)): the module's `normalize_coordinates` removes an integrator's
//! drift (kane-runtime's simulations call it before every step) and `unit_norm_residuals`
//! reports it. The speeds' accelerations are those of the body-axis components, Pinocchio's `a`.
//!
//! Bad files are refused with [`KaneError::Urdf`] naming the element, before anything is
//! derived and the same way by both forms ([`Tree::check`]; [`Import::check_file`] runs only
//! these checks): malformed XML, a missing or undeclared parent or child, a loop, two roots,
//! an unsupported joint type, a `<mimic>` unless [`Import::mimic`] says how to read it, a
//! negative mass, a rigid body (its links welded by fixed joints, merged) whose inertia is not
//! positive semi-definite or breaks the triangle inequality, a number that is not one, a joint
//! that moves nothing massive, a mass matrix that is singular at every configuration or
//! overflows the generated solve. A file is read up to [`MAX_FILE_BYTES`], with at most
//! [`MAX_LINKS`] links and as many joints, no link more than [`MAX_DEPTH`] movable joints
//! from the root; numbers as [`Number::parse`](crate::Number::parse)
//! bounds them. `<dynamics>` is read only with [`Import::damping`] (its `damping`; Coulomb
//! `friction` is not modelled, as in Pinocchio's algorithms), `<limit>` not at all (limits do
//! not enter the equations of motion).

mod parse;

use crate::error::{KaneError, Result};
use crate::generate::{Derived, Options};
#[cfg(feature = "cas")]
use crate::system::System;
use crate::tree::{Form, Tree};
use parse::{Description, Reader};
use std::path::Path;

/// How a URDF file is read: a builder whose terminal call takes the robot, as a [`Tree`]
/// ([`Import::tree_file`]), a [`System`] ([`Import::file`]), derived ([`Import::derive_file`])
/// or only checked ([`Import::check_file`]); each `_text` twin reads a string instead.
#[derive(Clone, Debug, Default)]
pub struct Import {
    damping: bool,
    floating: bool,
    symbolic_inertia: bool,
    mimic: Mimic,
    name: Option<String>,
}

/// How a joint's `<mimic joint="other">` is read. A mimic joint moves as a function of
/// another (`q = multiplier * q_other + offset`), a constraint between two coordinates that
/// kane does not impose on a robot yet; so the element is never passed over in silence.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mimic {
    /// Refuse a file with a `<mimic>`, naming the joint (the default).
    #[default]
    Refuse,
    /// Give the mimic joint a coordinate, speed and effort of its own, as if the element were
    /// not there: Pinocchio's `buildModel` default, so the model has its numbers (the panda's
    /// second finger joint).
    Independent,
}

impl Import {
    /// Defaults: fixed base, no damping, the model named after the file's `<robot name>`.
    pub fn new() -> Self {
        Self::default()
    }

    /// Apply each joint's `<dynamics damping>` as a viscous effort `−d u`.
    pub fn damping(&mut self, on: bool) -> &mut Self {
        self.damping = on;
        self
    }

    /// Let the root link float free (a legged robot, a humanoid): its pose becomes seven
    /// coordinates and its twist six speeds, as Pinocchio's `JointModelFreeFlyer` has them
    /// (the module's documentation, "Floating base").
    pub fn floating_base(&mut self, on: bool) -> &mut Self {
        self.floating = on;
        self
    }

    /// Keep each moving massive link's inertial element as ten named parameters instead of folding
    /// the file's numbers in (identification, what-if studies). They are the parameters the
    /// dynamics are linear in: `<link>_m`, the first moment `<link>_mcx`, `_mcy`, `_mcz`
    /// (mass times the centre of mass, in the link's axes, kg m) and the inertia about the
    /// link's origin in its axes, `<link>_ixx`, `_ixy`, `_ixz`, `_iyy`, `_iyz`, `_izz`
    /// (kg m²). [`Import::inertial_parameters`] gives the file's values in the same order.
    /// The recursive form only ([`Import::derive_file`]); [`Import::file`] refuses it.
    pub fn symbolic_inertia(&mut self, on: bool) -> &mut Self {
        self.symbolic_inertia = on;
        self
    }

    /// The file's values of the parameters [`Import::symbolic_inertia`] names, in order, as
    /// the shortest `f64` of each exact value.
    pub fn inertial_parameters(&self, path: impl AsRef<Path>) -> Result<Vec<(String, f64)>> {
        self.tree_file(path)?.inertial_parameters()
    }

    /// How `<mimic>` joints are read ([`Mimic`]; refused by default).
    pub fn mimic(&mut self, mimic: Mimic) -> &mut Self {
        self.mimic = mimic;
        self
    }

    /// Name the model (the generated module) `name` instead of after the robot.
    pub fn name(&mut self, name: &str) -> &mut Self {
        self.name = Some(name.into());
        self
    }

    /// Check the robot in the URDF file at `path` as every form does before deriving it
    /// (the named errors of the module's documentation), without deriving anything: a quick
    /// verdict on a file from elsewhere. `Ok` means [`Import::file`] and [`Import::derive_file`]
    /// accept it.
    pub fn check_file(&self, path: impl AsRef<Path>) -> Result<()> {
        self.tree_file(path)?.check()
    }

    /// [`Import::check_file`] for the robot in `xml`; errors name `source_name` as the file.
    pub fn check_text(&self, source_name: &str, xml: &str) -> Result<()> {
        self.tree_text(source_name, xml)?.check()
    }

    /// Read the robot in the URDF file at `path` as a [`System`] (the dense form).
    #[cfg(feature = "cas")]
    pub fn file(&self, path: impl AsRef<Path>) -> Result<System> {
        self.tree_file(path)?.system()
    }

    /// [`Import::file`] for the robot in `xml`; errors name `source_name` as the file.
    #[cfg(feature = "cas")]
    pub fn text(&self, source_name: &str, xml: &str) -> Result<System> {
        self.tree_text(source_name, xml)?.system()
    }

    /// Derive the robot in the URDF file at `path` in the recursive form ([`Form::Recursive`]:
    /// Kane's equations summed by subtree, order-n work per function, straight to the code
    /// generator), with `options` as [`Tree::derive`] takes them.
    ///
    /// ```no_run
    /// use kane_sym::generate::Options;
    /// let options = Options { joint_space: kane_sym::JointSpace::all(), ..Options::default() };
    /// let mut import = kane_sym::urdf::Import::new();
    /// import.mimic(kane_sym::urdf::Mimic::Independent); // the panda's second finger
    /// let panda = import.derive_file("robots/panda.urdf", &options).unwrap();
    /// let module = panda.emit(&options.codegen).unwrap();
    /// assert!(module.source.contains("pub fn inverse_dynamics("));
    /// ```
    pub fn derive_file(&self, path: impl AsRef<Path>, options: &Options) -> Result<Derived> {
        self.tree_file(path)?.derive(Form::Recursive, options)
    }

    /// [`Import::derive_file`] for the robot in `xml`; errors name `source_name` as the file.
    pub fn derive_text(&self, source_name: &str, xml: &str, options: &Options) -> Result<Derived> {
        self.tree_text(source_name, xml)?.derive(Form::Recursive, options)
    }

    /// The robot in the URDF file at `path` as a [`Tree`]: what every other call derives from.
    pub fn tree_file(&self, path: impl AsRef<Path>) -> Result<Tree> {
        let (source, xml) = read(path.as_ref())?;
        self.tree_text(&source, &xml)
    }

    /// [`Import::tree_file`] for the robot in `xml`; errors name `source_name` as the file.
    pub fn tree_text(&self, source_name: &str, xml: &str) -> Result<Tree> {
        let reader = Reader { source: source_name };
        let description = reader.description(xml)?;
        let topology = Topology::of(&reader, &description)?;
        self.check_mimic(&reader, &description)?;
        self.check_friction(&reader, &description)?;
        self.translate(&reader, &description, &topology)
    }

    /// The file's links and joints as a tree: the root, then every joint in depth-first
    /// order (Pinocchio's), each with its child link and that link's inertial element.
    fn translate(&self, reader: &Reader, d: &Description, topology: &Topology) -> Result<Tree> {
        let name = self.name.clone().unwrap_or_else(|| module_name(&d.name));
        let root = &d.links[topology.root];
        let mut tree = Tree::new(&name, &root.name)?;
        tree.source = Some(reader.source.to_string());
        tree.title = d.name.clone();
        tree.float_root(self.floating).name_inertial_parameters(self.symbolic_inertia);
        tree.links[0].inertial = root.inertial.clone();
        let mut id = vec![0; d.links.len()];
        for &j in &topology.order {
            let joint = &d.joints[j];
            let child = &d.links[joint.child];
            let at =
                tree.attach(&joint.name, joint.kind, id[joint.parent], joint.origin.clone(), &joint.axis, &child.name)?;
            tree.links[at.0].inertial = child.inertial.clone();
            if let (true, Some(d)) = (self.damping, &joint.damping) {
                tree.set_damping(tree.joints.len() - 1, d.clone())?;
            }
            id[joint.child] = at.0;
        }
        Ok(tree)
    }

    /// With damping asked for ([`Import::damping`]), `<dynamics>` is read, and a
    /// nonzero Coulomb `friction` in it, which kane does not model, is refused rather than
    /// dropped.
    fn check_friction(&self, reader: &Reader, d: &Description) -> Result<()> {
        let nonzero = |j: &&parse::Joint| j.friction.as_ref().is_some_and(|f| f.approx != 0.0);
        match d.joints.iter().find(nonzero) {
            Some(j) if self.damping => Err(reader.error(
                format!("joint `{}`", j.name),
                format!(
                    "<dynamics friction=\"{}\">: Coulomb friction is not modelled (damping is); import without \
                     damping to leave <dynamics> out, as Pinocchio's algorithms do",
                    j.friction.as_ref().map_or(0.0, |f| f.approx)
                ),
            )),
            _ => Ok(()),
        }
    }

    /// `<mimic>` is refused unless the import says how to read it ([`Mimic`]).
    fn check_mimic(&self, reader: &Reader, d: &Description) -> Result<()> {
        match (self.mimic, d.joints.iter().find(|j| j.mimic.is_some())) {
            (Mimic::Refuse, Some(j)) => Err(reader.error(
                format!("joint `{}`", j.name),
                format!(
                    "mimics joint `{}` (<mimic>): kane does not tie the two together; import with \
                     `Mimic::Independent` (`kane derive --mimic independent`) to give it a coordinate of its \
                     own, as Pinocchio's default reading does",
                    j.mimic.as_deref().unwrap_or("?")
                ),
            )),
            _ => Ok(()),
        }
    }
}

/// The largest URDF file read, in bytes (16 MiB: the largest robots of example-robot-data are
/// under 1 MiB). A longer file, or a device that never ends, is refused once this much is read.
pub use crate::model_file::MAX_FILE_BYTES;

/// The most `<link>` elements, and the most `<joint>` elements, a file may have: a tree's
/// most links.
pub use crate::tree::MAX_LINKS;

pub use crate::tree::MAX_DEPTH;

/// The text of the URDF file at `path` and the name its errors give it
/// ([`crate::model_file::read`]).
fn read(path: &Path) -> Result<(String, String)> {
    crate::model_file::read(path, |source_name, problem| KaneError::Urdf {
        source_name,
        at: "the file".into(),
        problem,
    })
}

/// A valid module name from a robot's name: lower case, other characters as `_`.
pub(crate) fn module_name(robot: &str) -> String {
    let mut s = crate::tree::coordinate_name(&robot.to_lowercase());
    if kane_codegen::is_keyword(&s) {
        s.push_str("_robot");
    }
    s
}

/// The file's tree: the root link and each link's joints to its children, by joint name.
struct Topology {
    root: usize,
    /// Joints in depth-first order from the root.
    order: Vec<usize>,
}

impl Topology {
    fn of(reader: &Reader, d: &Description) -> Result<Topology> {
        if d.links.is_empty() {
            return Err(reader.error(format!("robot `{}`", d.name), "has no links"));
        }
        let mut parent_joint: Vec<Option<usize>> = vec![None; d.links.len()];
        let mut children = vec![vec![]; d.links.len()];
        for (k, j) in d.joints.iter().enumerate() {
            if let Some(other) = parent_joint[j.child] {
                return Err(reader.error(
                    format!("link `{}`", d.links[j.child].name),
                    format!("is the child of two joints, `{}` and `{}`", d.joints[other].name, j.name),
                ));
            }
            parent_joint[j.child] = Some(k);
            children[j.parent].push(k);
        }
        let roots: Vec<usize> = (0..d.links.len()).filter(|&l| parent_joint[l].is_none()).collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => {
                return Err(
                    reader.error(format!("robot `{}`", d.name), "every link has a parent: the joints form a loop")
                );
            }
            many => {
                let names: Vec<String> = many.iter().map(|&l| format!("`{}`", d.links[l].name)).collect();
                return Err(reader.error(
                    format!("robot `{}`", d.name),
                    format!("has {} root links (links no joint leads to): {}", many.len(), names.join(", ")),
                ));
            }
        };
        // urdfdom, which Pinocchio reads URDF with, keeps joints in a map by name: a link's
        // children come in the byte order of their joints' names.
        for c in &mut children {
            c.sort_by(|a, b| d.joints[*a].name.cmp(&d.joints[*b].name));
        }
        let mut order = Vec::new();
        let mut stack: Vec<usize> = children[root].iter().rev().copied().collect();
        while let Some(j) = stack.pop() {
            order.push(j);
            stack.extend(children[d.joints[j].child].iter().rev());
        }
        if order.len() < d.joints.len() {
            let stray = (0..d.joints.len()).find(|j| !order.contains(j)).expect("a joint is unreached");
            return Err(reader.error(
                format!("joint `{}`", d.joints[stray].name),
                "is on a loop: it cannot be reached from the root link",
            ));
        }
        Ok(Topology { root, order })
    }
}
