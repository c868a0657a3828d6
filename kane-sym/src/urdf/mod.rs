//! Robots from URDF files: a [`System`] per robot, with the file's numbers folded in exactly.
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
//! - **Frames**: every link is a kinematic frame ([`System::kinematic_frame`]) at its origin,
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
//! ([`System::unit_norm`]): the module's `normalize_coordinates` removes an integrator's
//! drift (kane-runtime's simulations call it before every step) and `unit_norm_residuals`
//! reports it. The speeds' accelerations are those of the body-axis components, Pinocchio's `a`.
//!
//! Bad files are refused with [`KaneError::Urdf`] naming the element, before anything is
//! derived and the same way by both forms (`verdict.rs`; [`Import::check_file`] runs only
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

mod mass;
mod parse;
mod recursive;
mod spatial;
mod verdict;

use crate::error::{KaneError, Result};
use crate::frame::{Axis, Frame, transpose};
use crate::system::{Inertia, Point, System};
use crate::vector::Vector;
use mass::{MassProperties, Matrix, apply, rpy_matrix};
use parse::{Description, JointKind, Reader, Value};
use std::path::Path;
use symbolica::atom::{Atom, AtomCore};

/// How a URDF file is read into a [`System`]: a builder whose terminal call ([`Import::file`]
/// or [`Import::text`]) takes the robot.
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
        let (source, xml) = read(path.as_ref())?;
        crate::allowance::acquire()?;
        let reader = Reader { source: &source };
        let description = reader.description(&xml)?;
        let tree = Tree::of(&reader, &description)?;
        let builder = self.builder(&reader, &description, &tree);
        builder.inertial_parameters(self.floating)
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
        let (source, xml) = read(path.as_ref())?;
        self.check_text(&source, &xml)
    }

    /// [`Import::check_file`] for the robot in `xml`; errors name `source_name` as the file.
    pub fn check_text(&self, source_name: &str, xml: &str) -> Result<()> {
        crate::allowance::acquire()?;
        let reader = Reader { source: source_name };
        let description = reader.description(xml)?;
        let tree = Tree::of(&reader, &description)?;
        self.builder(&reader, &description, &tree).verdict(self.floating)
    }

    /// Read the robot in the URDF file at `path`.
    pub fn file(&self, path: impl AsRef<Path>) -> Result<System> {
        let (source, xml) = read(path.as_ref())?;
        self.text(&source, &xml)
    }

    /// Derive the robot in the URDF file at `path` in the recursive form: Kane's equations
    /// summed by subtree (`recursive.rs`), order-n work per function instead of the dense
    /// form's sums over every body per pair of speeds, straight to the code generator. The
    /// functions are those of `options` (`joint_space`, `energy`, `linearization`; `u'` is
    /// `M u' = w - bias` solved by the tree's `L^T D L` factorization, in closed form). A floating base as [`Import::floating_base`]
    /// has it (the same coordinates, speeds and inputs). No scene.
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
    pub fn derive_file(
        &self,
        path: impl AsRef<Path>,
        options: &crate::generate::Options,
    ) -> Result<crate::generate::Derived> {
        let (source, xml) = read(path.as_ref())?;
        self.derive_text(&source, &xml, options)
    }

    /// [`Import::derive_file`] for the robot in `xml`; errors name `source_name` as the file.
    pub fn derive_text(
        &self,
        source_name: &str,
        xml: &str,
        options: &crate::generate::Options,
    ) -> Result<crate::generate::Derived> {
        crate::allowance::acquire()?;
        let t0 = std::time::Instant::now();
        let refuse =
            |what: &str| Err(KaneError::Unsupported { what: format!("the recursive form of `{source_name}`: {what}") });
        if !options.scene.fixed.is_empty() || !options.scene.absent_inputs.is_empty() {
            return refuse("a scene is not supported (the file's numbers are already folded)");
        }
        let reader = Reader { source: source_name };
        let description = reader.description(xml)?;
        let tree = Tree::of(&reader, &description)?;
        let name = self.name.clone().unwrap_or_else(|| module_name(&description.name));
        let builder = self.builder(&reader, &description, &tree);
        let equations = builder.recursive(
            &name,
            options.joint_space,
            options.energy,
            options.linearization,
            self.floating,
            self.symbolic_inertia,
        )?;
        Ok(crate::generate::Derived::of(equations, t0.elapsed().as_secs_f64()))
    }

    /// Read the robot in `xml`; errors name `source_name` as the file.
    pub fn text(&self, source_name: &str, xml: &str) -> Result<System> {
        crate::allowance::acquire()?;
        if self.symbolic_inertia {
            return Err(KaneError::Unsupported {
                what: format!("symbolic inertia of `{source_name}`: it is in the recursive form (Import::derive_file)"),
            });
        }
        let reader = Reader { source: source_name };
        let description = reader.description(xml)?;
        let tree = Tree::of(&reader, &description)?;
        let name = match &self.name {
            Some(n) => n.clone(),
            None => module_name(&description.name),
        };
        let builder = self.builder(&reader, &description, &tree);
        builder.system(&name, self.floating)
    }

    /// The builder of the robot in `description`, with this import's settings.
    fn builder<'a>(&self, reader: &'a Reader<'a>, description: &'a Description, tree: &'a Tree) -> Builder<'a> {
        Builder { reader, description, tree, damping: self.damping, mimic: self.mimic }
    }
}

/// The largest URDF file read, in bytes (16 MiB: the largest robots of example-robot-data are
/// under 1 MiB). A longer file, or a device that never ends, is refused once this much is read.
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// The most `<link>` elements, and the most `<joint>` elements, a file may have (the
/// largest robots of example-robot-data have under a hundred and fifty). The checks before a
/// derivation evaluate the mass matrix, `n²` entries: a thousand joints keep that to a second.
pub const MAX_LINKS: usize = 1_000;

/// The most movable joints on the way from the root to any link (a humanoid's hand is about
/// fifteen). The mass matrix is built by walking each joint's wrench to the root, work that
/// grows with the depth (the recursive form's graph most): at the limits (a thousand links,
/// this depth) the checks before a derivation take about a second (BENCHMARKS.md, "Untrusted
/// input").
pub const MAX_DEPTH: usize = 64;

/// The text of the URDF file at `path` (at most [`MAX_FILE_BYTES`]), and the name its errors
/// give it. Only a regular file is read (opened without blocking, so a FIFO or a device is refused
/// by name instead of waiting), before Symbolica's lock is taken.
fn read(path: &Path) -> Result<(String, String)> {
    use std::io::Read;
    use std::os::unix::fs::OpenOptionsExt;
    let io = |e| KaneError::Io { path: path.to_path_buf(), action: "reading", source: std::sync::Arc::new(e) };
    let mut xml = String::new();
    let file = std::fs::OpenOptions::new().read(true).custom_flags(libc::O_NONBLOCK).open(path).map_err(io)?;
    let source = path.display().to_string();
    if !file.metadata().map_err(io)?.is_file() {
        let problem = "is not a regular file (a directory, a FIFO or a device)".to_string();
        return Err(KaneError::Urdf { source_name: source, at: "the file".into(), problem });
    }
    file.take(MAX_FILE_BYTES + 1).read_to_string(&mut xml).map_err(io)?;
    if xml.len() as u64 > MAX_FILE_BYTES {
        let problem = format!("is longer than {} MiB", MAX_FILE_BYTES >> 20);
        return Err(KaneError::Urdf { source_name: source, at: "the file".into(), problem });
    }
    Ok((source, xml))
}

/// A free-floating base: its frame and origin, and the wrench inputs that act on it.
struct FreeBase {
    frame: Frame,
    point: Point,
    force: [Atom; 3],
    torque: [Atom; 3],
}

/// The free-flyer's symbols and kinematics (the module's documentation, "Floating base").
/// The free base's coordinates (position, then the unit quaternion `x y z w`), speeds (the
/// origin's velocity, then the angular velocity, both in the base's axes) and inputs (the
/// force at the origin, then the torque, in the base's axes), in order: one list for the
/// dense form and the recursive one.
pub(super) const BASE_COORDINATES: [&str; 7] =
    ["base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw"];
pub(super) const BASE_SPEEDS: [&str; 6] = ["base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"];
pub(super) const BASE_INPUTS: [&str; 6] = ["base_fx", "base_fy", "base_fz", "base_mx", "base_my", "base_mz"];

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
    let (one, two) = (Atom::num(1), Atom::num(2));
    // R(q): the columns are the base's axes in world coordinates.
    let r = [
        [&one - &two * &(&y * &y + &z * &z), &two * &(&x * &y - &z * &qw), &two * &(&x * &z + &y * &qw)],
        [&two * &(&x * &y + &z * &qw), &one - &two * &(&x * &x + &z * &z), &two * &(&y * &z - &x * &qw)],
        [&two * &(&x * &z - &y * &qw), &two * &(&y * &z + &x * &qw), &one - &two * &(&x * &x + &y * &y)],
    ]
    .map(|row| row.map(|e| e.expand()));
    let n = s.inertial_frame();
    let frame = s.orient_free(root, n, transpose(&r), w.clone())?;
    let (origin, at) = (s.origin(), Vector::from_components(n, p.clone()));
    let point = s.point_tracked(root, origin, at, Vector::from_components(frame, v.clone()))?;
    for i in 0..3 {
        let rate = (0..3).fold(Atom::num(0), |acc, j| acc + &r[i][j] * &v[j]);
        s.kinematic(&p[i], rate.expand())?;
    }
    // q' = q ⊗ (0, ω) / 2, with q = (x, y, z, w).
    let rates = [
        &qw * &w[0] + &y * &w[2] - &z * &w[1],
        &qw * &w[1] + &z * &w[0] - &x * &w[2],
        &qw * &w[2] + &x * &w[1] - &y * &w[0],
        -(&x * &w[0] + &y * &w[1] + &z * &w[2]),
    ];
    for (qi, rate) in [&x, &y, &z, &qw].into_iter().zip(rates) {
        s.kinematic(qi, (rate / Atom::num(2)).expand())?;
    }
    s.unit_norm(&[&x, &y, &z, &qw])?;
    Ok(FreeBase { frame, point, force, torque })
}

/// A unit vector of exact rationals within a few ulps of the direction of `a` (nonzero): the
/// inverse stereographic projection `(2 t, 1 - |t|²) / (1 + |t|²)` of the shortest decimals
/// `t` of the direction's projection (from the pole opposite the direction's `z`, so `|t| <= 1`
/// and the map is well conditioned). Its length is exactly one, which the dense form's
/// rotations need, and both forms get the same numbers.
fn rational_unit(a: [f64; 3]) -> [Atom; 3] {
    let length = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let [x, y, z] = a.map(|c| c / length);
    let pole = if z >= 0.0 { 1.0 } else { -1.0 };
    let exact = |v: f64| crate::number::IntoNumber::into_number(v).expect("a finite projection").to_atom();
    let (t1, t2) = (exact(x / (1.0 + pole * z)), exact(y / (1.0 + pole * z)));
    let s = (&t1 * &t1 + &t2 * &t2).expand();
    let d = Atom::num(1) + &s;
    let two = Atom::num(2);
    [
        (&two * &t1 / &d).expand(),
        (&two * &t2 / &d).expand(),
        (Atom::num(pole as i64) * (Atom::num(1) - &s) / &d).expand(),
    ]
}

/// A valid module name from a robot's name: lower case, other characters as `_`.
fn module_name(robot: &str) -> String {
    let mut s = valid_name(&robot.to_lowercase());
    if kane_codegen::is_keyword(&s) {
        s.push_str("_robot");
    }
    s
}

/// A valid symbol name from a joint's name (other characters as `_`, a leading letter).
fn valid_name(name: &str) -> String {
    let s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if s.starts_with(|c: char| c.is_ascii_alphabetic()) { s } else { format!("j{s}") }
}

/// The kinematic tree: the root link and each link's joints to its children, by joint name.
struct Tree {
    root: usize,
    children: Vec<Vec<usize>>,
    /// Joints in depth-first order from the root.
    order: Vec<usize>,
}

impl Tree {
    fn of(reader: &Reader, d: &Description) -> Result<Tree> {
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
        let mut depth = vec![0usize; d.links.len()];
        for &j in &order {
            let joint = &d.joints[j];
            depth[joint.child] = depth[joint.parent] + usize::from(joint.kind != JointKind::Fixed);
            if depth[joint.child] > MAX_DEPTH {
                return Err(reader.error(
                    format!("link `{}`", d.links[joint.child].name),
                    format!("lies more than {MAX_DEPTH} movable joints from the root (the most a robot may have)"),
                ));
            }
        }
        Ok(Tree { root, children, order })
    }
}

/// Where a link is: its frame and origin, and the rigid body it belongs to (with its pose in
/// that body's axes).
#[derive(Clone)]
struct Placed {
    frame: Frame,
    point: Point,
    /// The joint's point, fixed in the parent (where a prismatic joint's reaction acts).
    anchor: Point,
    body: usize,
    in_body: (Matrix, [Atom; 3]),
}

/// A rigid body: links welded by fixed joints, and the movable joint above them.
struct Body {
    frame: Frame,
    point: Point,
    name: String,
    mass: MassProperties,
}

struct Builder<'a> {
    reader: &'a Reader<'a>,
    description: &'a Description,
    tree: &'a Tree,
    damping: bool,
    mimic: Mimic,
}

/// Symbols of one movable joint, and its exact unit axis.
struct JointSymbols {
    q: Atom,
    u: Atom,
    tau: Atom,
    axis: [Atom; 3],
}

impl Builder<'_> {
    fn system(&self, name: &str, floating: bool) -> Result<System> {
        let d = self.description;
        self.verdict(floating)?;
        let mut s = System::new(name)?;
        let base = if floating { " (from URDF, floating base)" } else { " (from URDF)" };
        s.set_title(&format!("{}{base}", d.name));
        s.set_simplification(crate::Simplification::Structural);
        let free = if floating { Some(free_base(&mut s, &d.links[self.tree.root].name)?) } else { None };
        let symbols = self.declare(&mut s)?;
        let n = s.inertial_frame();
        let identity_pose = (crate::frame::identity(), [Atom::num(0), Atom::num(0), Atom::num(0)]);
        let (root_frame, root_point) = free.as_ref().map_or((n, s.origin()), |b| (b.frame, b.point));
        let ground =
            Placed { frame: root_frame, point: root_point, anchor: root_point, body: 0, in_body: identity_pose };
        let mut placed: Vec<Option<Placed>> = vec![None; d.links.len()];
        placed[self.tree.root] = Some(ground);
        let root_name = d.links[self.tree.root].name.clone();
        let mut bodies =
            vec![Body { frame: root_frame, point: root_point, name: root_name, mass: MassProperties::none() }];
        for &j in &self.tree.order {
            let parent = placed[d.joints[j].parent].clone().expect("parents are placed first");
            let child = self.place(&mut s, j, &parent, symbols[j].as_ref(), &mut bodies)?;
            placed[d.joints[j].child] = Some(child);
        }
        for (l, link) in d.links.iter().enumerate() {
            let (Some(at), Some(inertial)) = (&placed[l], &link.inertial) else { continue };
            let props = MassProperties::of(inertial).moved(&at.in_body.0, &at.in_body.1);
            bodies[at.body].mass = bodies[at.body].mass.merged(&props);
        }
        // On a fixed base the root's body is the ground; on a floating one it moves.
        let moving = if floating { 0 } else { 1 };
        for body in bodies.iter().skip(moving).filter(|b| !b.mass.mass.is_zero()) {
            let center = s.point_at(
                &format!("{}_com", body.name),
                body.point,
                Vector::from_components(body.frame, body.mass.center.clone()),
            )?;
            let inertia = Inertia::new(body.frame, body.mass.inertia.clone());
            s.rigid_body(&body.name, body.frame, center, body.mass.mass.clone(), inertia)?;
        }
        s.gravity(Vector::unit(n, Axis::Z) * &(Atom::num(-981) / Atom::num(100)))?;
        // Every link is a reported frame: the root, then depth-first.
        let links = std::iter::once(self.tree.root).chain(self.tree.order.iter().map(|&j| d.joints[j].child));
        for l in links {
            let at = placed[l].as_ref().expect("every link is placed");
            s.kinematic_frame(&d.links[l].name, at.frame, at.point)?;
        }
        for &j in &self.tree.order {
            if let Some(sym) = &symbols[j] {
                self.efforts(&mut s, j, sym, &placed, &bodies, floating)?;
            }
        }
        if let Some(b) = &free {
            // The base's generalized forces: a force at its origin and a torque, in its axes.
            s.force(b.point, Vector::from_components(b.frame, b.force.clone()))?;
            s.torque(b.frame, Vector::from_components(b.frame, b.torque.clone()))?;
        }
        Ok(s)
    }

    /// Coordinates, speeds and efforts of the movable joints, in depth-first order.
    fn declare(&self, s: &mut System) -> Result<Vec<Option<JointSymbols>>> {
        let d = self.description;
        let names = self.movable_names()?;
        let mut symbols: Vec<Option<JointSymbols>> = (0..d.joints.len()).map(|_| None).collect();
        for &j in &self.tree.order {
            let (joint, Some(name)) = (&d.joints[j], &names[j]) else { continue };
            let axis = self.unit_axis(&joint.axis, &format!("joint `{}`", joint.name))?;
            let q = s.coordinate(name)?;
            let u = s.speed(&format!("u_{name}"))?;
            s.kinematic(&q, u.clone())?;
            let tau = s.input(&format!("tau_{name}"))?;
            symbols[j] = Some(JointSymbols { q, u, tau, axis });
        }
        Ok(symbols)
    }

    /// Each movable joint's coordinate name (valid, by [`valid_name`]), by joint index;
    /// refused when two joints' names become one.
    fn movable_names(&self) -> Result<Vec<Option<String>>> {
        let d = self.description;
        let mut names: Vec<Option<String>> = vec![None; d.joints.len()];
        let mut taken: Vec<(String, &str)> = Vec::new();
        for &j in &self.tree.order {
            let joint = &d.joints[j];
            if joint.kind == JointKind::Fixed {
                continue;
            }
            let name = valid_name(&joint.name);
            if let Some((_, other)) = taken.iter().find(|(n, _)| *n == name) {
                return Err(self.reader.error(
                    format!("joint `{}`", joint.name),
                    format!("its name and joint `{other}`'s both become the coordinate `{name}`"),
                ));
            }
            taken.push((name.clone(), &joint.name));
            names[j] = Some(name);
        }
        Ok(names)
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
        let joint = &self.description.joints[j];
        let child_name = &self.description.links[joint.child].name;
        let rotation = rpy_matrix(&joint.origin.rpy);
        let offset = joint.origin.xyz.clone().map(|v| v.exact);
        let frame = if joint.origin.rpy.iter().all(|v| v.exact.is_zero()) {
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
            // Welded: the same body, one more fixed pose within it.
            let (r, p) = &parent.in_body;
            let moved = apply(r, &offset);
            let in_body = (crate::frame::matmul(r, &rotation), std::array::from_fn(|i| &p[i] + &moved[i]));
            return Ok(Placed { frame, point, anchor: point, body: parent.body, in_body });
        };
        let anchor = point;
        let (frame, point) = match joint.kind {
            JointKind::Revolute => (s.orient_about(child_name, frame, sym.axis.clone(), &sym.q)?, point),
            _ => {
                let along = Vector::from_components(frame, sym.axis.clone().map(|k| &k * &sym.q));
                (frame, s.point_at(child_name, point, along)?)
            }
        };
        bodies.push(Body { frame, point, name: child_name.clone(), mass: MassProperties::none() });
        let identity = (crate::frame::identity(), [Atom::num(0), Atom::num(0), Atom::num(0)]);
        Ok(Placed { frame, point, anchor, body: bodies.len() - 1, in_body: identity })
    }

    /// The joint axis as an exact unit vector: as written when its length is exactly one;
    /// divided by its exact, symbolic length when the squared length is a small rational (`1 1
    /// 0` becomes `1/√2 1/√2 0`); otherwise (a length like `0.7071067811865476² +
    /// 0.7071067811865475²`, whose exact square root would need the factors of a 40-digit
    /// integer, which is no bounded work) the rational unit vector [`rational_unit`] nearest
    /// the `f64` direction. A zero axis is refused.
    fn unit_axis(&self, axis: &[Value; 3], at: &str) -> Result<[Atom; 3]> {
        let k = axis.clone().map(|v| v.exact);
        let norm2 = (&k[0] * &k[0] + &k[1] * &k[1] + &k[2] * &k[2]).expand();
        if norm2.is_zero() {
            return Err(self.reader.error(at, "its axis is the zero vector"));
        }
        if norm2 == Atom::num(1) {
            return Ok(k);
        }
        let mut g = kane_codegen::Graph::new();
        let id = crate::lower::constant(&mut g, &norm2)?;
        if matches!(g.node(id), kane_codegen::Node::Num(_)) {
            let norm = norm2.sqrt();
            return Ok(k.map(|c| (&c / &norm).expand()));
        }
        Ok(rational_unit(axis.clone().map(|v| v.approx)))
    }

    /// No inertial element has a negative mass. (The rest of what makes an inertia a body's
    /// is checked on the rigid bodies the fixed joints weld together, [`Builder::verdict`]: a
    /// dummy link's inertia of `1e-6` on every entry, common in files from elsewhere, is no
    /// body's, but welded to a trunk it changes the trunk's by a hair.)
    fn check_inertials(&self) -> Result<()> {
        for link in &self.description.links {
            if let Some(m) = link.inertial.as_ref().map(|i| i.mass.approx).filter(|m| *m < 0.0) {
                return Err(self.reader.error(format!("link `{}`", link.name), format!("the mass {m} is negative")));
            }
        }
        Ok(())
    }

    /// Every movable joint must carry mass: a link with nothing massive at or beyond it would
    /// make the mass matrix singular.
    fn check_moves_mass(&self) -> Result<()> {
        let d = self.description;
        let massive = |l: usize| d.links[l].inertial.as_ref().is_some_and(|i| i.mass.approx > 0.0);
        // Links in reverse depth-first order: each subtree is summed before its parent.
        let mut carries = vec![false; d.links.len()];
        for &j in self.tree.order.iter().rev() {
            let c = d.joints[j].child;
            carries[c] = carries[c] || massive(c) || self.tree.children[c].iter().any(|&k| carries[d.joints[k].child]);
        }
        for &j in &self.tree.order {
            let joint = &d.joints[j];
            if joint.kind != JointKind::Fixed && !carries[joint.child] {
                return Err(self.reader.error(
                    format!("joint `{}`", joint.name),
                    format!(
                        "moves nothing massive: link `{}` and every link beyond it have no mass (the mass matrix would be singular)",
                        d.links[joint.child].name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The joint's effort (and damping) between the child's body and the parent's: a torque
    /// about a revolute axis, a force along a prismatic one. On the fixed ground the reaction
    /// does no work and is left out.
    fn efforts(
        &self,
        s: &mut System,
        j: usize,
        sym: &JointSymbols,
        placed: &[Option<Placed>],
        bodies: &[Body],
        floating: bool,
    ) -> Result<()> {
        let joint = &self.description.joints[j];
        let child = placed[joint.child].as_ref().expect("placed");
        let parent = placed[joint.parent].as_ref().expect("placed");
        let mut effort = sym.tau.clone();
        if let (true, Some(d)) = (self.damping, &joint.damping) {
            effort -= &d.exact * &sym.u;
        }
        // The axis's components are the same in the joint frame and the child's frame.
        let on_child = Vector::from_components(child.frame, sym.axis.clone().map(|k| (&k * &effort).expand()));
        let grounded = parent.body == 0 && !floating;
        match joint.kind {
            JointKind::Revolute => {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The value of an exact constant, through the code generator's graph.
    fn value(a: &Atom) -> f64 {
        let mut g = kane_codegen::Graph::new();
        let id = crate::lower::constant(&mut g, a).unwrap();
        g.eval(&[id], &|_| f64::NAN)[0]
    }

    #[test]
    fn a_rational_unit_axis_is_exactly_unit_and_within_ulps_of_the_direction() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        for a in [[h, 0.0, h], [0.3, -0.4, -0.866], [-1e-9, 1e-9, -1.0], [0.577, 0.577, 0.577], [1.0, 2.0, 3.0]] {
            let n = rational_unit(a);
            let norm2 = (&n[0] * &n[0] + &n[1] * &n[1] + &n[2] * &n[2]).expand();
            assert_eq!(norm2, Atom::num(1), "{a:?}: not exactly unit");
            let length = a.iter().map(|x| x * x).sum::<f64>().sqrt();
            for i in 0..3 {
                // The projection's decimals are the shortest that round-trip (half an ulp of
                // t), and the map's derivative is at most 2: 4 ulps of 1 is ample.
                let (got, want) = (value(&n[i]), a[i] / length);
                assert!((got - want).abs() <= 4.0 * f64::EPSILON, "{a:?}[{i}]: {got} against {want}");
            }
        }
    }
}
