//! Robots from MuJoCo's MJCF files: a parser (`parse.rs`, with `<default>` classes in
//! `defaults.rs` and orientations in `orientation.rs`) and a translation of the model into a
//! [`Tree`] ([`Import::tree_file`]) through the tree's own API, the file's numbers kept exact.
//! The tree derives the robot in any form ([`Form`]): [`Import::derive_file`] is
//! [`Tree::derive`] in the recursive form, [`Tree::system`] the dense form's [`System`](crate::System).
//!
//! ```
//! use kane_sym::mjcf::Import;
//! let xml = r#"<mujoco model="double pendulum">
//!   <default><joint axis="0 1 0" damping="0.1"/></default>
//!   <worldbody>
//!     <body name="upper" pos="0 0 2">
//!       <joint name="shoulder"/>
//!       <inertial pos="0 0 -0.5" mass="1" diaginertia="0.02 0.02 0.001"/>
//!       <body name="lower" pos="0 0 -1" euler="0 30 0">
//!         <joint name="elbow"/>
//!         <inertial pos="0 0 -0.5" mass="1" diaginertia="0.02 0.02 0.001"/>
//!       </body>
//!     </body>
//!   </worldbody>
//! </mujoco>"#;
//! // Both joints are damped (from the default class): apply it, or `ignore_passive(true)`.
//! let tree = Import::new().damping(true).tree_text("pendulum.xml", xml).unwrap();
//! assert_eq!(tree.name(), "double_pendulum");
//! assert_eq!(tree.coordinate_names(), ["shoulder", "elbow"]);
//! let options = kane_sym::generate::Options::default();
//! let module = tree.derive(kane_sym::tree::Form::Recursive, &options).unwrap().emit(&options.codegen).unwrap();
//! assert!(module.source.contains("pub fn u_dot("));
//! ```
//!
//! What a file becomes:
//! - **Bodies**: every `<body>` is a link of the tree named after it (`body<n>` when unnamed,
//!   `n` its MuJoCo index), placed in its parent's frame by `pos` and its orientation: `quat`
//!   (`w x y z`, scalar first; its length divided out exactly, as MuJoCo normalizes it),
//!   `axisangle`, `euler` (with `<compiler angle>`, degrees unless `radian`, MuJoCo's
//!   default, and `eulerseq`, default `xyz`), `xyaxes` or `zaxis`. The last four become the
//!   quaternion MuJoCo's compiler makes of them, in `f64`, entering as the shortest decimals of
//!   its four numbers. A `<frame>` places what it holds (bodies, geoms, frames) by its own `pos`
//!   and orientation, composed exactly, and gives it its `childclass`. A body without joints is
//!   welded to its parent (one rigid body, its
//!   inertia merged exactly); `<worldbody>` is the fixed ground.
//! - **Joints**: one coordinate per `hinge` (radians about `axis`, default `0 0 1`, through
//!   `pos`, both in the body's frame) or `slide` (metres along `axis`), named as the joint
//!   (`joint<n>` when unnamed; other characters than letters, digits and `_` become `_`),
//!   with its speed `u_<joint>` (`q' = u`) and its effort, an input `tau_<joint>` (MuJoCo's
//!   `qfrc_applied` at that degree of freedom). Several joints in one body move it in
//!   their file order, as MuJoCo composes them, through massless links named
//!   `<body>_<joint>` but for the last. Order: MuJoCo's `qpos` and `qvel` order (bodies depth
//!   first in file order, each body's joints in file order). A joint's class's `<default>`
//!   attributes apply under its own: its `class`, else the nearest enclosing body's
//!   `childclass`, else the top-level class `main`; a nested class inherits its parent's.
//! - **Ball joint** (`type="ball"`): a spherical joint ([`JointType::Spherical`]) through
//!   `pos` (its `axis` is not used, as in MuJoCo): four coordinates `<joint>_qx, _qy, _qz,
//!   _qw`, MuJoCo's `qpos` quaternion with the scalar last, and three speeds `u_<joint>_x ..`,
//!   the body's angular velocity relative to its parent in the body's axes, as MuJoCo's
//!   `qvel` has it, with efforts `tau_<joint>_x ..`, its `qfrc_applied`.
//! - **Free joint** (`<freejoint>` or `type="free"`): on a child of `<worldbody>`, the only one
//!   that moves, it floats the tree's root, which is that body: coordinates `base_x, base_y,
//!   base_z, base_qx, base_qy, base_qz, base_qw`, speeds `base_vx .. base_wz` both in the
//!   body's axes, as [`crate::urdf`]'s "Floating base" says. MuJoCo's are the same pose with
//!   the quaternion scalar first, and the velocity of the body's origin in the *world's* axes:
//!   `v_mujoco = R v_kane` (the angular velocity is in the body's axes in both), so
//!   `qacc_lin = R (u'_lin + ω × v_kane)`, and the base's forces are `f_mujoco = R f_kane`
//!   (equal power). Bodies of `<worldbody>` beside it that do not move are not part of the
//!   tree.
//! - **Inertia**: `<inertial mass pos [orientation] diaginertia>` or `fullinertia` (MuJoCo's
//!   order `ixx iyy izz ixy ixz iyz`), the inertia about the centre of mass in the element's
//!   axes, exact. A moving body without `<inertial>` takes its mass from its geoms, as MuJoCo's
//!   compiler does (`inertiafromgeom="auto"`, `geoms.rs`): every `sphere`, `capsule`,
//!   `cylinder` (by `size` or `fromto`), `box` and `ellipsoid` in the compiler's
//!   `inertiagrouprange`, solid, its `mass` or `density` (default 1000) times its volume, with
//!   their classes' defaults; computed in `f64` as MuJoCo does (the volumes hold π), entering as
//!   the shortest decimals. A body with neither is massless (as in MuJoCo).
//!   `<compiler settotalmass>` scales every body's mass and inertia by the total over their
//!   sum, exactly, as MuJoCo's compiler does.
//! - **Gravity**: `<option gravity>` (default `0 0 -9.81`), zero with `<flag gravity="disable">`.
//! - **Passive forces** ([`Import::ignore_passive`], [`Import::damping`]): a joint's `damping`
//!   is the viscous effort `−d u` with [`Import::damping`]. `armature` (rotor inertia added to
//!   the mass matrix), `stiffness` (a spring) and `frictionloss` (dry friction) are not modelled,
//!   nor a body's `gravcomp`, fluid forces (`<option density viscosity wind>`) or tendons
//!   (their springs, dampers, friction): a model with one of them is refused, naming it, unless
//!   [`Import::ignore_passive`] reads the rigid bodies' equations without them (MuJoCo's with
//!   them zeroed; damping too, unless [`Import::damping`]).
//! - **Not read** (they do not enter the equations of motion of the free tree): geoms beyond
//!   their mass, sites, cameras, lights, joint limits, contacts, tendons, sensors, actuators (the
//!   inputs are joint efforts, not actuator controls: map `ctrl` through the actuator's gear
//!   yourself), keyframes, assets, visual settings.
//!
//! Refused with [`KaneError::Mjcf`] naming the element, body, joint or attribute, before anything
//! is derived ([`Import::check_file`] runs only the checks): malformed XML, a root element
//! other than `<mujoco>`, `<include>` (one self-contained file is read), a `<frame>` holding a
//! joint or an inertial element, `<replicate>`, `<composite>`, `<flexcomp>`, `<attach>`, a nonempty `<equality>`,
//! an unknown joint type, a free joint below the
//! world, beside other joints in its body or beside another moving body, an undeclared class, a
//! joint with a nonzero `ref`, a moving body without `<inertial>` whose mass MuJoCo would take
//! from a `mesh`, `plane`, `hfield` or `sdf` geom (give it an `<inertial>`), a geom with
//! `shellinertia`, a `fromto` on a box or ellipsoid, `inertiafromgeom="true"`,
//! `boundmass`, `boundinertia`, `balanceinertia`, `alignfree`, a global `coordinate`, an
//! `<inertial>` without `mass` or `pos` or with a negative mass, several orientations on one
//! element, a number that is not one, a vector of the wrong length, and everything
//! [`Tree::check`] refuses (an inertia not positive semi-definite, a joint that moves nothing
//! massive, ...). A file is read up to [`MAX_FILE_BYTES`], with at most [`MAX_LINKS`] bodies.

mod defaults;
mod geoms;
mod orientation;
mod parse;

use crate::error::{KaneError, Result};
use crate::generate::{Derived, Options};
use crate::tree::{Form, Inertial, JointType, Origin, Tree, Value};
use geoms::Shape;
use parse::{Body, Description, Kind, Reader};
use std::path::Path;

pub use crate::model_file::MAX_FILE_BYTES;
pub use crate::tree::MAX_LINKS;

/// How an MJCF file is read: a builder whose terminal call takes the robot, as a [`Tree`]
/// ([`Import::tree_file`], [`Import::tree_text`] for a string), derived
/// ([`Import::derive_file`]) or only checked ([`Import::check_file`]).
#[derive(Clone, Debug, Default)]
pub struct Import {
    damping: bool,
    ignore_passive: bool,
    name: Option<String>,
}

impl Import {
    /// Defaults: no damping, passive properties refused, the model named after `<mujoco model>`.
    pub fn new() -> Self {
        Self::default()
    }

    /// Apply each joint's `damping` as a viscous effort `−d u`.
    pub fn damping(&mut self, on: bool) -> &mut Self {
        self.damping = on;
        self
    }

    /// Read the rigid bodies' equations of a model whose joints have `armature`, `stiffness`,
    /// `frictionloss` (or `damping` without [`Import::damping`]), leaving those out: MuJoCo's
    /// equations with them zeroed. Without it such a joint is refused by name.
    pub fn ignore_passive(&mut self, on: bool) -> &mut Self {
        self.ignore_passive = on;
        self
    }

    /// Name the model (the generated module) `name` instead of after `<mujoco model>`.
    pub fn name(&mut self, name: &str) -> &mut Self {
        self.name = Some(name.into());
        self
    }

    /// Check the model in the file at `path` as every form does before deriving it, without
    /// deriving anything ([`Tree::check`]; `tree_text(..)?.check()` for a string). `Ok` means
    /// [`Import::derive_file`] and [`Tree::system`] accept it.
    pub fn check_file(&self, path: impl AsRef<Path>) -> Result<()> {
        self.tree_file(path)?.check()
    }

    /// Derive the model in the file at `path` in the recursive form ([`Form::Recursive`]), with
    /// `options` as [`Tree::derive`] takes them.
    pub fn derive_file(&self, path: impl AsRef<Path>, options: &Options) -> Result<Derived> {
        self.tree_file(path)?.derive(Form::Recursive, options)
    }

    /// The model in the file at `path` as a [`Tree`]: what every other call derives from.
    pub fn tree_file(&self, path: impl AsRef<Path>) -> Result<Tree> {
        let refuse = |source_name, problem| KaneError::Mjcf { source_name, at: "the file".into(), problem };
        let (source, xml) = crate::model_file::read(path.as_ref(), refuse)?;
        self.tree_text(&source, &xml)
    }

    /// [`Import::tree_file`] for the model in `xml`; errors name `source_name` as the file.
    pub fn tree_text(&self, source_name: &str, xml: &str) -> Result<Tree> {
        let reader = Reader { source: source_name };
        let description = reader.description(xml)?;
        self.check_passive(&reader, &description)?;
        Translation::new(self, &reader, &description)?.run()
    }

    /// A joint with a passive property kane does not model is refused unless asked to leave
    /// them out.
    fn check_passive(&self, reader: &Reader, d: &Description) -> Result<()> {
        let mut joints = d.bodies.iter().flat_map(|b| b.joints.iter().map(move |j| (b, j)));
        let damped_free = |(_, j): &(&Body, &parse::Joint)| j.kind == Kind::Free && j.damping.approx != 0.0;
        if let (true, Some((body, joint))) = (self.damping, joints.find(damped_free)) {
            let at = format!("body `{}`, joint `{}`", body.name, joint.name);
            return Err(reader.error(at, "a free joint's damping is not modelled (a hinge's or slide's is)"));
        }
        if self.ignore_passive {
            return Ok(());
        }
        if let Some((at, what)) = d.unmodelled.first() {
            let problem = format!(
                "{what}: not modelled (kane derives the rigid bodies' equations with joint efforts); import with \
                 `ignore_passive` to leave it out"
            );
            return Err(reader.error(at, problem));
        }
        for (body, joint) in d.bodies.iter().flat_map(|b| b.joints.iter().map(move |j| (b, j))) {
            let at = format!("body `{}`, joint `{}`", body.name, joint.name);
            let damping = (!self.damping && joint.damping.approx != 0.0).then(|| ("damping", String::new()));
            if let Some((what, value)) = joint.unmodelled.first().cloned().or(damping) {
                let why = match what {
                    "armature" => "rotor inertia MuJoCo adds to the mass matrix",
                    "stiffness" => "a joint spring",
                    "frictionloss" => "dry friction",
                    _ => "viscous damping, applied only with `Import::damping`",
                };
                let value = if value.is_empty() { joint.damping.approx.to_string() } else { value };
                let problem = format!(
                    "{what}=\"{value}\" ({why}) is not modelled; import with `ignore_passive` to read the rigid \
                     bodies' equations (MuJoCo's with armature, stiffness, frictionloss and damping zeroed)"
                );
                return Err(reader.error(at, problem));
            }
        }
        Ok(())
    }
}

/// A body's place in the tree: the link it is, and where its frame's origin is in that
/// link's frame (the last joint's `pos`, negated: a joint's link has its frame at the joint).
#[derive(Clone)]
struct Placed {
    link: usize,
    shift: [Value; 3],
}

/// The translation of a file's bodies into a tree, body by body in MuJoCo's order.
struct Translation<'a> {
    import: &'a Import,
    reader: &'a Reader<'a>,
    d: &'a Description,
    /// The body with the free joint, the tree's floating root.
    free: Option<usize>,
    tree: Tree,
}

impl<'a> Translation<'a> {
    fn new(import: &'a Import, reader: &'a Reader<'a>, d: &'a Description) -> Result<Self> {
        let free = free_body(reader, d)?;
        let name = import.name.clone().unwrap_or_else(|| crate::urdf::module_name(&d.name));
        let root = free.map_or("world", |b| d.bodies[b].name.as_str());
        let mut tree = Tree::new(&name, root)?;
        tree.source = Some(reader.source.to_string());
        tree.mjcf = true;
        tree.title = d.name.clone();
        tree.float_root(free.is_some());
        tree.gravity = d.gravity.clone();
        Ok(Translation { import, reader, d, free, tree })
    }

    fn run(mut self) -> Result<Tree> {
        let zero = || std::array::from_fn(|_| Value::zero());
        let mut placed: Vec<Option<Placed>> = vec![];
        let mut moving = vec![false; self.d.bodies.len()];
        for (b, body) in self.d.bodies.iter().enumerate() {
            let parent = match body.parent {
                Some(p) => placed[p].clone(),
                None if self.free.is_none() => Some(Placed { link: 0, shift: zero() }),
                None => None,
            };
            moving[b] = body.parent.is_some_and(|p| moving[p]) || !body.joints.is_empty();
            let here = match (self.free == Some(b), parent) {
                (true, _) => Some(Placed { link: 0, shift: zero() }),
                (false, Some(parent)) => Some(self.attach(body, &parent)?),
                (false, None) if body.joints.is_empty() => None,
                (false, None) => return Err(self.beside_the_free_body(body)),
            };
            match &here {
                Some(p) => self.inertial(body, p, moving[b])?,
                None if self.d.total_mass.is_some() && (body.inertial.is_some() || !body.geoms.is_empty()) => {
                    return Err(self.static_mass(body));
                }
                None => {}
            }
            placed.push(here);
        }
        self.scale_to_total_mass()?;
        Ok(self.tree)
    }

    /// `<compiler settotalmass>`: every mass and inertia scaled by `total / Σ m`, exactly (as
    /// MuJoCo's compiler scales them).
    fn scale_to_total_mass(&mut self) -> Result<()> {
        let Some(total) = &self.d.total_mass else { return Ok(()) };
        let links = self.tree.links.iter_mut().filter_map(|l| l.inertial.as_mut());
        let sum = links
            .fold(Value::zero(), |s, i| Value { exact: &s.exact + &i.mass.exact, approx: s.approx + i.mass.approx });
        if sum.approx <= 0.0 {
            return Err(self.reader.error("<compiler settotalmass>", "scales the masses of a model without mass"));
        }
        let scale = Value { exact: &total.exact / &sum.exact, approx: total.approx / sum.approx };
        let times = |v: &Value| Value { exact: &v.exact * &scale.exact, approx: v.approx * scale.approx };
        for inertial in self.tree.links.iter_mut().filter_map(|l| l.inertial.as_mut()) {
            inertial.mass = times(&inertial.mass);
            inertial.inertia = inertial.inertia.each_ref().map(times);
        }
        Ok(())
    }

    /// A body that does not move, with a mass `settotalmass` would count: refused rather than
    /// scaled wrongly.
    fn static_mass(&self, body: &Body) -> KaneError {
        let problem = "does not move but has a mass, which <compiler settotalmass> counts: kane leaves such bodies \
                       out of a free body's tree; remove settotalmass and scale the masses in the file";
        self.reader.error(format!("body `{}`", body.name), problem)
    }

    /// Hang `body` from its parent's link: welded, or through its joints in order.
    fn attach(&mut self, body: &Body, parent: &Placed) -> Result<Placed> {
        let frame = Origin { xyz: sub(&body.frame.xyz, &parent.shift), ..body.frame.clone() };
        let x = [Value::one(), Value::zero(), Value::zero()];
        if body.joints.is_empty() {
            let link = self.tree.attach(
                &format!("{}_weld", body.name),
                JointType::Fixed,
                parent.link,
                frame,
                &x,
                &body.name,
            )?;
            return Ok(Placed { link: link.0, shift: std::array::from_fn(|_| Value::zero()) });
        }
        let (mut link, mut at) = (parent.link, None::<&[Value; 3]>);
        for (k, joint) in body.joints.iter().enumerate() {
            let kind = match joint.kind {
                Kind::Hinge => JointType::Revolute,
                Kind::Slide => JointType::Prismatic,
                Kind::Ball => JointType::Spherical,
                Kind::Free => return Err(self.free_below_the_world(body)),
            };
            let origin = match at {
                None => Origin { xyz: frame.place(&joint.pos), ..frame.clone() },
                Some(previous) => Origin { xyz: sub(&joint.pos, previous), ..Origin::identity() },
            };
            let last = k + 1 == body.joints.len();
            let child = if last { body.name.clone() } else { format!("{}_{}", body.name, joint.name) };
            link = self.tree.attach(&joint.name, kind, link, origin, &joint.axis, &child)?.0;
            if self.import.damping && joint.damping.approx != 0.0 {
                self.tree.set_damping(self.tree.joints.len() - 1, joint.damping.clone())?;
            }
            at = Some(&joint.pos);
        }
        Ok(Placed { link, shift: at.expect("a joint").clone() })
    }

    /// The body's `<inertial>` on its link, moved by the link's shift; without one, a moving
    /// body's mass from its geoms (a geom whose inertia kane does not compute refused).
    fn inertial(&mut self, body: &Body, placed: &Placed, moving: bool) -> Result<()> {
        let at = || format!("body `{}`", body.name);
        let inertial = match &body.inertial {
            Some(inertial) => inertial.clone(),
            // A body that does not move has no part in the equations, but for the total mass.
            None if (!moving && self.d.total_mass.is_none()) || !self.d.inertia_from_geoms => return Ok(()),
            None => {
                if let Some(g) = body.geoms.iter().find(|g| matches!(g.shape, Shape::Other(_))) {
                    let Shape::Other(kind) = &g.shape else { unreachable!("matched") };
                    let problem = format!(
                        "has no <inertial>, and MuJoCo would take its mass from geom `{}`, a `{kind}`, whose inertia \
                         kane does not compute (spheres, capsules, cylinders, boxes and ellipsoids it does): give \
                         the body an <inertial>",
                        g.name
                    );
                    return Err(self.reader.error(at(), problem));
                }
                let from_geoms = geoms::inertial(&body.geoms).map_err(|e| self.reader.error(at(), e.to_string()))?;
                let Some(inertial) = from_geoms else { return Ok(()) };
                inertial
            }
        };
        let origin = Origin { xyz: sub(&inertial.origin.xyz, &placed.shift), ..inertial.origin.clone() };
        self.tree.links[placed.link].inertial = Some(Inertial { origin, ..inertial });
        Ok(())
    }

    fn beside_the_free_body(&self, body: &Body) -> KaneError {
        let free = &self.d.bodies[self.free.expect("a free body")].name;
        let problem = format!(
            "moves (joint `{}`) beside the free body `{free}`: kane's tree has one root, so a free body must be the \
             only moving child of <worldbody>",
            body.joints[0].name
        );
        self.reader.error(format!("body `{}`", body.name), problem)
    }

    fn free_below_the_world(&self, body: &Body) -> KaneError {
        let problem = "has a free joint below another body: a free joint is read only on a child of <worldbody>";
        self.reader.error(format!("body `{}`", body.name), problem)
    }
}

/// The one body with a free joint, a child of the world and its only joint; or none.
fn free_body(reader: &Reader, d: &Description) -> Result<Option<usize>> {
    let mut free = None;
    for (b, body) in d.bodies.iter().enumerate() {
        let Some(j) = body.joints.iter().find(|j| j.kind == Kind::Free) else { continue };
        let at = format!("body `{}`, joint `{}`", body.name, j.name);
        if body.parent.is_some() {
            return Err(reader.error(at, "is a free joint below another body: read only on a child of <worldbody>"));
        }
        if body.joints.len() > 1 {
            return Err(reader.error(at, "is a free joint beside other joints in its body"));
        }
        if let Some(other) = free.replace(b) {
            let problem = format!("is a second free body (after `{}`): kane's tree has one root", d.bodies[other].name);
            return Err(reader.error(at, problem));
        }
    }
    Ok(free)
}

/// `a - b`, exactly.
fn sub(a: &[Value; 3], b: &[Value; 3]) -> [Value; 3] {
    std::array::from_fn(|i| a[i].sub(&b[i]))
}
