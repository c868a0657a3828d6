//! Robots from URDF files: a [`System`] per robot, with the file's numbers folded in exactly.
//!
//! ```no_run
//! use kane_sym::urdf::Import;
//! let panda = Import::new().file("robots/panda.urdf").unwrap();
//! assert_eq!(panda.coordinate_names().len(), 9);
//! ```
//!
//! What a file becomes (fixed base):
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
//! Bad files are refused with [`KaneError::Urdf`] naming the element: malformed XML, a
//! missing or undeclared parent or child, a loop, two roots, an unsupported joint type, a
//! negative mass or an inertia that is not positive semi-definite, a number that is not one,
//! a joint that moves nothing massive.

mod mass;
mod parse;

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
    name: Option<String>,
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

    /// Name the model (the generated module) `name` instead of after the robot.
    pub fn name(&mut self, name: &str) -> &mut Self {
        self.name = Some(name.into());
        self
    }

    /// Read the robot in the URDF file at `path`.
    pub fn file(&self, path: impl AsRef<Path>) -> Result<System> {
        let path = path.as_ref();
        let xml = std::fs::read_to_string(path).map_err(|e| KaneError::Io {
            path: path.to_path_buf(),
            action: "reading",
            source: std::sync::Arc::new(e),
        })?;
        self.text(&path.display().to_string(), &xml)
    }

    /// Read the robot in `xml`; errors name `source_name` as the file.
    pub fn text(&self, source_name: &str, xml: &str) -> Result<System> {
        let reader = Reader { source: source_name };
        let description = reader.description(xml)?;
        let tree = Tree::of(&reader, &description)?;
        let name = match &self.name {
            Some(n) => n.clone(),
            None => module_name(&description.name),
        };
        Builder { reader: &reader, description: &description, tree: &tree, damping: self.damping }.system(&name)
    }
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
}

/// Symbols of one movable joint.
struct JointSymbols {
    q: Atom,
    u: Atom,
    tau: Atom,
}

impl Builder<'_> {
    fn system(&self, name: &str) -> Result<System> {
        let d = self.description;
        let mut s = System::new(name)?;
        s.set_title(&format!("{} (from URDF)", d.name));
        s.set_simplification(crate::Simplification::Structural);
        let symbols = self.declare(&mut s)?;
        let n = s.inertial_frame();
        let identity_pose = (crate::frame::identity(), [Atom::num(0), Atom::num(0), Atom::num(0)]);
        let ground = Placed { frame: n, point: s.origin(), anchor: s.origin(), body: 0, in_body: identity_pose };
        let mut placed: Vec<Option<Placed>> = vec![None; d.links.len()];
        placed[self.tree.root] = Some(ground);
        let mut bodies = vec![Body {
            frame: n,
            point: s.origin(),
            name: d.links[self.tree.root].name.clone(),
            mass: MassProperties::none(),
        }];
        for &j in &self.tree.order {
            let parent = placed[d.joints[j].parent].clone().expect("parents are placed first");
            let child = self.place(&mut s, j, &parent, symbols[j].as_ref(), &mut bodies)?;
            placed[d.joints[j].child] = Some(child);
        }
        for link in &d.links {
            if let Some(why) = link.inertial.as_ref().and_then(mass::unphysical) {
                return Err(self.reader.error(format!("link `{}`", link.name), why));
            }
        }
        self.check_moves_mass()?;
        for (l, link) in d.links.iter().enumerate() {
            let (Some(at), Some(inertial)) = (&placed[l], &link.inertial) else { continue };
            let props = MassProperties::of(inertial).moved(&at.in_body.0, &at.in_body.1);
            bodies[at.body].mass = bodies[at.body].mass.merged(&props);
        }
        for body in bodies.iter().skip(1).filter(|b| !b.mass.mass.is_zero()) {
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
                self.efforts(&mut s, j, sym, &placed, &bodies)?;
            }
        }
        Ok(s)
    }

    /// Coordinates, speeds and efforts of the movable joints, in depth-first order.
    fn declare(&self, s: &mut System) -> Result<Vec<Option<JointSymbols>>> {
        let d = self.description;
        let mut symbols: Vec<Option<JointSymbols>> = (0..d.joints.len()).map(|_| None).collect();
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
            let q = s.coordinate(&name)?;
            let u = s.speed(&format!("u_{name}"))?;
            s.kinematic(&q, u.clone())?;
            let tau = s.input(&format!("tau_{name}"))?;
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
        let joint = &self.description.joints[j];
        let child_name = &self.description.links[joint.child].name;
        let at = format!("joint `{}`", joint.name);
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
        let axis = self.unit_axis(&joint.axis, &at)?;
        let anchor = point;
        let (frame, point) = match joint.kind {
            JointKind::Revolute => (s.orient_about(child_name, frame, axis, &sym.q)?, point),
            _ => {
                let along = Vector::from_components(frame, axis.map(|k| &k * &sym.q));
                (frame, s.point_at(child_name, point, along)?)
            }
        };
        bodies.push(Body { frame, point, name: child_name.clone(), mass: MassProperties::none() });
        let identity = (crate::frame::identity(), [Atom::num(0), Atom::num(0), Atom::num(0)]);
        Ok(Placed { frame, point, anchor, body: bodies.len() - 1, in_body: identity })
    }

    /// The joint axis as an exact unit vector: as written when its length is exactly one, else
    /// divided by its (exact, symbolic) length; a zero axis is refused.
    fn unit_axis(&self, axis: &[Value; 3], at: &str) -> Result<[Atom; 3]> {
        let k = axis.clone().map(|v| v.exact);
        let norm2 = (&k[0] * &k[0] + &k[1] * &k[1] + &k[2] * &k[2]).expand();
        if norm2.is_zero() {
            return Err(self.reader.error(at, "its axis is the zero vector"));
        }
        if norm2 == Atom::num(1) {
            return Ok(k);
        }
        let norm = norm2.sqrt();
        Ok(k.map(|c| (&c / &norm).expand()))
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
    ) -> Result<()> {
        let joint = &self.description.joints[j];
        let child = placed[joint.child].as_ref().expect("placed");
        let parent = placed[joint.parent].as_ref().expect("placed");
        let axis = self.unit_axis(&joint.axis, &format!("joint `{}`", joint.name))?;
        let mut effort = sym.tau.clone();
        if let (true, Some(d)) = (self.damping, &joint.damping) {
            effort -= &d.exact * &sym.u;
        }
        // The axis's components are the same in the joint frame and the child's frame.
        let on_child = Vector::from_components(child.frame, axis.clone().map(|k| (&k * &effort).expand()));
        let grounded = parent.body == 0;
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
