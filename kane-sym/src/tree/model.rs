//! The tree a user describes: links joined by joints, each link's inertial element, a root
//! that is the ground or floats free.
//!
//! Every link but the root hangs from one joint, declared with the link, so the joints come
//! in an order where a parent is always declared before its children and no loop can be
//! written. The joints' order is the order of the coordinates and speeds. Every number is an
//! exact rational (as the rest of kane-sym has it), kept with its `f64` for the checks that
//! need an order. Each problem is refused when it is declared, naming the link or joint.

use super::mass::Matrix;
use crate::error::{KaneError, Result};
use crate::exact::Exact;
use crate::number::IntoNumber;

/// A number of the model: exact, and as `f64` for the checks that need an order.
#[derive(Clone, Debug)]
pub(crate) struct Value {
    pub(crate) exact: Exact,
    pub(crate) approx: f64,
}

impl Value {
    pub(crate) fn zero() -> Value {
        Value { exact: Exact::zero(), approx: 0.0 }
    }

    pub(crate) fn one() -> Value {
        Value { exact: Exact::int(1), approx: 1.0 }
    }

    /// `value` as a number of the model, or the error naming `at`.
    pub(crate) fn of(value: impl IntoNumber, at: &str) -> Result<Value> {
        let n = value.into_number().map_err(|(value, why)| KaneError::BadValue { name: at.to_string(), value, why })?;
        Ok(Value { exact: n.to_exact(), approx: n.to_f64() })
    }

    fn triple(values: [impl IntoNumber; 3], at: &str) -> Result<[Value; 3]> {
        let [x, y, z] = values;
        Ok([Value::of(x, at)?, Value::of(y, at)?, Value::of(z, at)?])
    }

    /// A number as a file writes it: the exact decimal, and its `f64` (finite), or why not.
    pub(crate) fn parse(text: &str) -> std::result::Result<Value, String> {
        let exact = crate::number::Number::parse(text).map_err(|why| format!("`{text}`: {why}"))?;
        let approx: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number"))?;
        if !approx.is_finite() {
            return Err(format!("`{text}` is out of the range of f64"));
        }
        Ok(Value { exact: exact.to_exact(), approx })
    }

    /// `self + other`, exactly.
    pub(crate) fn add(&self, other: &Value) -> Value {
        Value { exact: &self.exact + &other.exact, approx: self.approx + other.approx }
    }

    /// `self - other`, exactly.
    pub(crate) fn sub(&self, other: &Value) -> Value {
        Value { exact: &self.exact - &other.exact, approx: self.approx - other.approx }
    }
}

/// Where a joint's frame sits in its parent link's frame (or an inertial element in its
/// link's): a translation `xyz`, then a rotation: roll-pitch-yaw angles, URDF's `<origin xyz
/// rpy>` (`R = Rz(yaw) Ry(pitch) Rx(roll)`), or a quaternion ([`Origin::xyz_wxyz`]).
#[derive(Clone, Debug)]
pub struct Origin {
    pub(crate) xyz: [Value; 3],
    pub(crate) rpy: [Value; 3],
    /// A quaternion `w x y z` (not necessarily unit) in place of `rpy` (then zero).
    pub(crate) quaternion: Option<[Value; 4]>,
}

impl Origin {
    /// No translation, no rotation.
    pub fn identity() -> Origin {
        let zero = || std::array::from_fn(|_| Value::zero());
        Origin { xyz: zero(), rpy: zero(), quaternion: None }
    }

    /// A translation only.
    pub fn xyz(xyz: [impl IntoNumber; 3]) -> Result<Origin> {
        Ok(Origin { xyz: Value::triple(xyz, "origin xyz")?, ..Origin::identity() })
    }

    /// A translation, then the roll-pitch-yaw rotation (radians).
    pub fn xyz_rpy(xyz: [impl IntoNumber; 3], rpy: [impl IntoNumber; 3]) -> Result<Origin> {
        Ok(Origin { rpy: Value::triple(rpy, "origin rpy")?, ..Origin::xyz(xyz)? })
    }

    /// A translation, then the rotation of the quaternion `[w, x, y, z]` (scalar first, as
    /// MuJoCo writes it), which need not be of unit length: the rotation is that of the
    /// quaternion divided by its norm, exactly (its matrix is rational in the four numbers,
    /// `R = I + 2 (w [v]x + [v]x²) / |q|²`), so `0.707107 0 0 0.707107` is a rotation, about z
    /// by the angle those numbers give. The zero quaternion is refused.
    pub fn xyz_wxyz(xyz: [impl IntoNumber; 3], wxyz: [impl IntoNumber; 4]) -> Result<Origin> {
        let [w, x, y, z] = wxyz;
        let at = "origin quaternion";
        let q = [Value::of(w, at)?, Value::of(x, at)?, Value::of(y, at)?, Value::of(z, at)?];
        Origin::xyz(xyz)?.with_quaternion(q)
    }

    /// This translation, turned by the quaternion `q` (`w x y z`) instead of any `rpy`.
    pub(crate) fn with_quaternion(mut self, q: [Value; 4]) -> Result<Origin> {
        if q.iter().all(|v| v.exact.is_zero()) {
            let why = "the zero quaternion is no rotation";
            return Err(KaneError::BadValue { name: "origin quaternion".into(), value: "0 0 0 0".into(), why });
        }
        self.rpy = std::array::from_fn(|_| Value::zero());
        self.quaternion = Some(q);
        Ok(self)
    }

    #[cfg(feature = "cas")]
    pub(crate) fn is_rotated(&self) -> bool {
        match &self.quaternion {
            Some(q) => q[1..].iter().any(|v| !v.exact.is_zero()),
            None => self.rpy.iter().any(|v| !v.exact.is_zero()),
        }
    }

    /// The rotation's matrix (columns: the rotated axes in the reference axes).
    pub(crate) fn matrix(&self) -> Matrix {
        match &self.quaternion {
            Some(q) => super::mass::quaternion_matrix(q),
            None => super::mass::rpy_matrix(&self.rpy),
        }
    }

    /// The point at `p` in the rotated, translated axes, in the reference axes: `xyz + R p`.
    pub(crate) fn place(&self, p: &[Value; 3]) -> [Value; 3] {
        let exact = super::mass::apply(&self.matrix(), &p.clone().map(|v| v.exact));
        let r = match &self.quaternion {
            Some(q) => super::mass::quaternion_matrix_f64(&q.clone().map(|v| v.approx)),
            None => super::mass::rpy_matrix_f64(&self.rpy.clone().map(|v| v.approx)),
        };
        std::array::from_fn(|i| Value {
            exact: &self.xyz[i].exact + &exact[i],
            approx: self.xyz[i].approx + (0..3).map(|k| r[i][k] * p[k].approx).sum::<f64>(),
        })
    }
}

/// A link's inertial element: its mass, its centre of mass and central inertia, placed in
/// the link's frame by an [`Origin`] (URDF's `<inertial>`).
#[derive(Clone, Debug)]
pub struct Inertial {
    pub(crate) origin: Origin,
    pub(crate) mass: Value,
    /// `ixx ixy ixz iyy iyz izz`, about the centre of mass in the origin's axes.
    pub(crate) inertia: [Value; 6],
}

impl Inertial {
    /// Mass `mass` (kg) at `origin` in the link's frame, with the inertia `[ixx, ixy, ixz,
    /// iyy, iyz, izz]` (kg m²) about it in its axes. A negative mass is refused here; whether
    /// the inertia is a body's is checked on the rigid body the link becomes part of (links
    /// welded by fixed joints are one), before a derivation.
    pub fn new(mass: impl IntoNumber, origin: Origin, inertia: [impl IntoNumber; 6]) -> Result<Inertial> {
        let mass = Value::of(mass, "mass")?;
        if mass.approx < 0.0 {
            let value = mass.approx.to_string();
            return Err(KaneError::BadValue { name: "mass".into(), value, why: "a mass is never negative" });
        }
        let [a, b, c, d, e, f] = inertia;
        let at = "inertia";
        let inertia = [Value::of(a, at)?, Value::of(b, at)?, Value::of(c, at)?, Value::of(d, at)?, Value::of(e, at)?];
        let [a, b, c, d, e] = inertia;
        Ok(Inertial { origin, mass, inertia: [a, b, c, d, e, Value::of(f, at)?] })
    }

    /// A point mass: `mass` at `origin`, no inertia about its centre.
    pub fn point(mass: impl IntoNumber, origin: Origin) -> Result<Inertial> {
        Inertial::new(mass, origin, [0; 6])
    }
}

/// How a joint moves its child link relative to its parent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    /// A rotation about the joint's unit axis by its coordinate (radians): URDF's `revolute`
    /// and `continuous`.
    Revolute,
    /// A translation along the joint's unit axis by its coordinate (m).
    Prismatic,
    /// No motion: the child is welded to the parent (one rigid body; each link stays a
    /// frame, so a tool point or a foot is a massless link on a fixed joint).
    Fixed,
    /// A ball joint: the child turns freely about the joint's origin, as Pinocchio's
    /// `JointModelSpherical` and MuJoCo's `ball`. Four coordinates, the unit quaternion
    /// `x y z w` of the child's axes in the joint frame's (`<name>_qx` .. `<name>_qw`), and
    /// three speeds, the child's angular velocity relative to the parent in the child's own
    /// axes (`u_<name>_x`, `u_<name>_y`, `u_<name>_z`), each with an effort, the torque
    /// about that axis (`tau_<name>_x` ..). Declared with [`Tree::spherical`].
    Spherical,
}

impl JointType {
    /// How many speeds (and efforts) a joint of this type has: 0, 1 or 3.
    pub fn speeds(self) -> usize {
        match self {
            JointType::Fixed => 0,
            JointType::Revolute | JointType::Prismatic => 1,
            JointType::Spherical => 3,
        }
    }
}

/// A link of the tree, by the index [`Tree`] gives it (the root is [`Tree::root`]). It is an
/// index: a `LinkId` of one tree given to another names that tree's link of the same index
/// (or is refused, past its last).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LinkId(pub(crate) usize);

/// A link: a frame, and the mass it carries.
#[derive(Clone, Debug)]
pub(crate) struct Link {
    pub(crate) name: String,
    pub(crate) inertial: Option<Inertial>,
    /// The movable joints between the root and it.
    depth: usize,
    /// Its inertial element kept as ten named parameters ([`Tree::name_inertial_parameters_of`]).
    named: bool,
}

/// A joint: where it sits in its parent, how it moves its child.
#[derive(Clone, Debug)]
pub(crate) struct Joint {
    pub(crate) name: String,
    pub(crate) kind: JointType,
    /// Links, by index (the parent's is smaller).
    pub(crate) parent: usize,
    pub(crate) child: usize,
    pub(crate) origin: Origin,
    /// The exact unit axis in the joint's frame (`1 0 0` for a fixed joint).
    pub(crate) axis: super::mass::Vector,
    /// A viscous damping coefficient `d` (effort `-d u`), when given.
    pub(crate) damping: Option<Value>,
    /// Its coordinate's name ([`coordinate_name`]); a spherical joint's four coordinates
    /// and three speeds are named from it ([`Joint::symbols`]).
    pub(crate) coordinate: String,
}

/// The suffixes of a spherical joint's coordinates (its quaternion, scalar last) and of the
/// names its speeds and efforts are formed from (`u_<c>_x`, `tau_<c>_x`, ..).
const SPHERICAL_COORDINATES: [&str; 4] = ["qx", "qy", "qz", "qw"];
const SPHERICAL_SPEEDS: [&str; 3] = ["x", "y", "z"];

impl Joint {
    /// Its coordinates' names, in order (none for a fixed joint).
    pub(crate) fn coordinates(&self) -> Vec<String> {
        match self.kind {
            JointType::Fixed => vec![],
            JointType::Spherical => SPHERICAL_COORDINATES.map(|s| format!("{}_{s}", self.coordinate)).to_vec(),
            _ => vec![self.coordinate.clone()],
        }
    }

    /// The names its speeds and efforts are formed from (`u_<name>`, `tau_<name>`): its
    /// coordinate's for a one-speed joint, `<c>_x`, `<c>_y`, `<c>_z` for a spherical one.
    pub(crate) fn speed_names(&self) -> Vec<String> {
        match self.kind {
            JointType::Spherical => SPHERICAL_SPEEDS.map(|s| format!("{}_{s}", self.coordinate)).to_vec(),
            _ => self.coordinates(),
        }
    }

    /// Every name a symbol of its is formed from ([`symbols`]).
    fn symbols(&self) -> Vec<String> {
        symbols(self.kind, &self.coordinate)
    }
}

/// Every name a symbol of a joint of type `kind` with coordinate `c` is formed from: `c` has
/// the symbols `c`, `u_c` and `tau_c`, and each of a spherical joint's coordinates and speed
/// names is treated as one (a few names it does not use are kept free with them). None for a
/// fixed joint.
fn symbols(kind: JointType, c: &str) -> Vec<String> {
    match kind {
        JointType::Revolute | JointType::Prismatic => vec![c.to_string()],
        JointType::Spherical => {
            SPHERICAL_COORDINATES.iter().chain(&SPHERICAL_SPEEDS).map(|s| format!("{c}_{s}")).collect()
        }
        JointType::Fixed => vec![],
    }
}

/// The symbols a name `c` of [`symbols`] stands for: `c`, `u_c`, `tau_c`.
fn symbols_of(c: &str) -> [String; 3] {
    [c.to_string(), format!("u_{c}"), format!("tau_{c}")]
}

/// A kinematic tree: links joined by revolute, prismatic, fixed and spherical joints, under gravity
/// (9.81 m/s² along the world's −z unless [`Tree::set_gravity`]), each movable joint driven
/// by an effort of its own.
///
/// ```
/// use kane_sym::tree::{Inertial, JointType, Origin, Tree};
/// // A pendulum: one revolute joint about y, a point mass of 2 kg at 0.5 m below it.
/// let mut tree = Tree::new("pendulum", "ground").unwrap();
/// let axis = [0, 1, 0];
/// let arm = tree.joint("swing", JointType::Revolute, tree.root(), Origin::identity(), axis, "arm").unwrap();
/// tree.inertial(arm, Inertial::point(2, Origin::xyz([0.0, 0.0, -0.5]).unwrap()).unwrap()).unwrap();
/// assert_eq!(tree.coordinate_names(), ["swing"]);
/// ```
#[derive(Clone, Debug)]
pub struct Tree {
    /// The model's (and generated module's) name.
    pub(crate) name: String,
    /// What the title says it is: the robot's name.
    pub(crate) title: String,
    /// The URDF (or MJCF) file it was read from: errors are reported against it.
    pub(crate) source: Option<String>,
    /// The file is MuJoCo's MJCF, not URDF: its errors are [`KaneError::Mjcf`].
    pub(crate) mjcf: bool,
    pub(crate) floating: bool,
    pub(crate) named_inertia: bool,
    /// The acceleration of gravity in the world's axes.
    pub(crate) gravity: [Value; 3],
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    /// Every symbol of the movable joints ([`symbols_of`] each name of [`symbols`]), with the
    /// joint's index: a new joint's names are checked against it in time of its own size, so
    /// a tree of a thousand joints is declared in linear time.
    symbols: std::collections::HashMap<String, usize>,
}

impl Tree {
    /// A tree named `name` (a valid identifier: the generated module's name) whose root link
    /// is `root`: the fixed ground, unless [`Tree::float_root`].
    pub fn new(name: &str, root: &str) -> Result<Tree> {
        crate::names::check_model_name(name)?;
        Ok(Tree {
            name: name.into(),
            title: name.into(),
            source: None,
            mjcf: false,
            floating: false,
            named_inertia: false,
            gravity: [Value::zero(), Value::zero(), Value::of((-981, 100), "gravity")?],
            links: vec![Link { name: root.into(), inertial: None, depth: 0, named: false }],
            joints: vec![],
            symbols: std::collections::HashMap::new(),
        })
    }

    /// The model's (and its generated module's) name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The root link.
    pub fn root(&self) -> LinkId {
        LinkId(0)
    }

    /// Say what the model is in its generated module's title (default: its name).
    pub fn set_title(&mut self, title: &str) -> &mut Self {
        self.title = title.into();
        self
    }

    /// Let the root float free, as Pinocchio's `JointModelFreeFlyer`: seven coordinates
    /// (position, unit quaternion `x y z w`) and six speeds (the root's origin velocity and
    /// angular velocity, in its axes) first, with a wrench on it as six inputs
    /// ([`crate::urdf`], "Floating base", has the names and conventions).
    pub fn float_root(&mut self, on: bool) -> &mut Self {
        self.floating = on;
        self
    }

    /// Set the acceleration of gravity, in the world's axes (m/s²; default `0 0 -9.81`, as
    /// Pinocchio's models have it).
    pub fn set_gravity(&mut self, g: [impl IntoNumber; 3]) -> Result<&mut Self> {
        self.gravity = Value::triple(g, "gravity")?;
        Ok(self)
    }

    /// Keep each moving massive link's inertial element as ten named parameters (`<link>_m`,
    /// the first moment `<link>_mcx`.. and the inertia about the link's origin `<link>_ixx`..:
    /// the parameters the dynamics are linear in) instead of folding its numbers in. The
    /// recursive forms only.
    pub fn name_inertial_parameters(&mut self, on: bool) -> &mut Self {
        self.named_inertia = on;
        self
    }

    /// Keep `link`'s inertial element alone as ten named parameters (as
    /// [`Tree::name_inertial_parameters`] keeps every link's), the other links' numbers folded
    /// in: a payload or a tool whose mass a controller estimates, the rest of the robot as
    /// the file gives it. The parameters are the link's own (`<link>_m`, `<link>_mcx`, ..,
    /// about its origin in its axes), whatever it is welded to. Refused, naming the link,
    /// where it has no inertial element yet or does not move (on a fixed base, a link welded
    /// to the ground). The recursive forms only.
    ///
    /// ```
    /// use kane_sym::tree::{Inertial, JointType, Origin, Tree};
    /// let mut tree = Tree::new("arm", "ground").unwrap();
    /// let o = |z: f64| Origin::xyz([0.0, 0.0, z]).unwrap();
    /// let upper = tree.joint("shoulder", JointType::Revolute, tree.root(), o(0.0), [0, 1, 0], "upper").unwrap();
    /// tree.inertial(upper, Inertial::point(2, o(-0.25)).unwrap()).unwrap();
    /// let payload = tree.joint("grip", JointType::Fixed, upper, o(-0.5), [1, 0, 0], "payload").unwrap();
    /// tree.inertial(payload, Inertial::point(1, o(0.0)).unwrap()).unwrap();
    /// tree.name_inertial_parameters_of(payload).unwrap();
    /// let names: Vec<String> = tree.inertial_parameters().unwrap().into_iter().map(|(n, _)| n).collect();
    /// assert_eq!(names[0], "payload_m");
    /// assert_eq!(names.len(), 10);
    /// let root = tree.root();
    /// assert!(tree.name_inertial_parameters_of(root).is_err(), "the ground does not move");
    /// ```
    pub fn name_inertial_parameters_of(&mut self, link: LinkId) -> Result<&mut Self> {
        let l = self.link(link)?;
        let at = format!("link `{}`", self.links[l].name);
        if self.links[l].inertial.is_none() {
            return Err(self.error(at, "has no inertial element to name (give it one first, Tree::inertial)"));
        }
        if self.links[l].depth == 0 && !self.floating {
            return Err(
                self.error(at, "does not move (it is welded to the fixed ground): its parameters would change nothing")
            );
        }
        self.links[l].named = true;
        Ok(self)
    }

    /// Whether link `l`'s inertial element is kept as named parameters.
    pub(crate) fn named(&self, l: usize) -> bool {
        self.named_inertia || self.links[l].named
    }

    /// Whether any link's is.
    pub(crate) fn any_named(&self) -> bool {
        (0..self.links.len()).any(|l| self.named(l))
    }

    /// Hang a new link `child` from `parent` by the joint `name` of type `kind`, placed at
    /// `origin` in the parent's frame, moving about or along `axis` (in the joint's frame;
    /// made an exact unit vector; ignored by a fixed joint). A movable joint's coordinate is
    /// named as the joint (other characters than letters, digits and `_` become `_`), its
    /// speed `u_<name>` and its effort `tau_<name>`.
    pub fn joint(
        &mut self,
        name: &str,
        kind: JointType,
        parent: LinkId,
        origin: Origin,
        axis: [impl IntoNumber; 3],
        child: &str,
    ) -> Result<LinkId> {
        let axis = Value::triple(axis, &format!("joint `{name}` axis"))?;
        if kind == JointType::Spherical {
            let problem = "is spherical, which has no axis: declare it with `Tree::spherical`";
            return Err(self.error(format!("joint `{name}`"), problem));
        }
        self.attach(name, kind, parent.0, origin, &axis, child)
    }

    /// Hang a new link `child` from `parent` by the ball joint `name` ([`JointType::Spherical`])
    /// at `origin` in the parent's frame: the child's axes are the joint frame's turned by the
    /// joint's unit quaternion, about the joint's origin.
    ///
    /// ```
    /// use kane_sym::tree::{Inertial, Origin, Tree};
    /// let mut tree = Tree::new("spherical_pendulum", "ground").unwrap();
    /// let bob = tree.spherical("pivot", tree.root(), Origin::identity(), "bob").unwrap();
    /// tree.inertial(bob, Inertial::new(1, Origin::xyz([0.0, 0.0, -1.0]).unwrap(), [0.01, 0.0, 0.0, 0.01, 0.0, 0.01]).unwrap()).unwrap();
    /// assert_eq!(tree.coordinate_names(), ["pivot_qx", "pivot_qy", "pivot_qz", "pivot_qw"]);
    /// assert_eq!(tree.speed_names(), ["u_pivot_x", "u_pivot_y", "u_pivot_z"]);
    /// ```
    pub fn spherical(&mut self, name: &str, parent: LinkId, origin: Origin, child: &str) -> Result<LinkId> {
        let axis = [Value::one(), Value::zero(), Value::zero()];
        self.attach(name, JointType::Spherical, parent.0, origin, &axis, child)
    }

    /// A massless link `name` welded to `link` at `origin`: a named frame (a tool, a foot, a
    /// sensor) whose pose, Jacobian and `J' u` the kinematic functions report.
    pub fn frame(&mut self, name: &str, link: LinkId, origin: Origin) -> Result<LinkId> {
        let axis = [Value::one(), Value::zero(), Value::zero()];
        self.attach(&format!("{name}_joint"), JointType::Fixed, link.0, origin, &axis, name)
    }

    /// Give `link` its inertial element (a link without one is massless).
    pub fn inertial(&mut self, link: LinkId, inertial: Inertial) -> Result<&mut Self> {
        let l = self.link(link)?;
        if self.links[l].inertial.is_some() {
            return Err(self.error(format!("link `{}`", self.links[l].name), "has an inertial element already"));
        }
        self.links[l].inertial = Some(inertial);
        Ok(self)
    }

    /// A viscous damping `d >= 0` on the movable joint that carries `link` (effort `-d u`).
    pub fn damping(&mut self, link: LinkId, d: impl IntoNumber) -> Result<&mut Self> {
        let l = self.link(link)?;
        let j = self.joints.iter().position(|j| j.child == l && j.kind != JointType::Fixed);
        let Some(j) = j else {
            return Err(self.error(format!("link `{}`", self.links[l].name), "hangs from no movable joint"));
        };
        let value = Value::of(d, &format!("joint `{}` damping", self.joints[j].name))?;
        self.set_damping(j, value)?;
        Ok(self)
    }

    /// Joint `j`'s damping, refused when negative.
    pub(crate) fn set_damping(&mut self, j: usize, value: Value) -> Result<()> {
        if value.approx < 0.0 {
            return Err(self.error(format!("joint `{}`", self.joints[j].name), "its damping is negative"));
        }
        self.joints[j].damping = Some(value);
        Ok(())
    }

    /// The movable joints' coordinates, in order (a spherical joint's four; a free root's
    /// seven, which come first, are not among them).
    pub fn coordinate_names(&self) -> Vec<String> {
        self.movable().flat_map(|j| self.joints[j].coordinates()).collect()
    }

    /// The movable joints' speeds, in order (a spherical joint's three; a free root's six,
    /// which come first, are not among them).
    pub fn speed_names(&self) -> Vec<String> {
        self.movable().flat_map(|j| self.joints[j].speed_names()).map(|s| format!("u_{s}")).collect()
    }

    /// The number of speeds: a free root's six and each movable joint's.
    pub(crate) fn speed_count(&self) -> usize {
        let base = if self.floating { super::local::BASE_SPEEDS.len() } else { 0 };
        base + self.joints.iter().map(|j| j.kind.speeds()).sum::<usize>()
    }

    /// The link called `name`.
    pub fn link_named(&self, name: &str) -> Option<LinkId> {
        self.links.iter().position(|l| l.name == name).map(LinkId)
    }

    /// The joint, with its axis made exact and unit; every name checked against the tree's.
    pub(crate) fn attach(
        &mut self,
        name: &str,
        kind: JointType,
        parent: usize,
        origin: Origin,
        axis: &[Value; 3],
        child: &str,
    ) -> Result<LinkId> {
        self.link(LinkId(parent))?;
        let at = format!("joint `{name}`");
        if self.joints.iter().any(|j| j.name == name) {
            return Err(self.error(at, "is declared twice"));
        }
        if self.links.iter().any(|l| l.name == child) {
            return Err(self.error(format!("link `{child}`"), "is declared twice"));
        }
        let coordinate = coordinate_name(name);
        let own = symbols(kind, &coordinate);
        for symbol in &own {
            self.check_symbols(symbol, &at)?;
        }
        let movable = kind.speeds();
        if self.links.len() >= MAX_LINKS {
            return Err(self.error(at, format!("would be link {} of the tree: at most {MAX_LINKS}", MAX_LINKS + 1)));
        }
        let depth = self.links[parent].depth + movable;
        if depth > MAX_DEPTH {
            let problem = format!("lies more than {MAX_DEPTH} movable joints from the root (the most a tree may have)");
            return Err(self.error(format!("link `{child}`"), problem));
        }
        let axis = match kind {
            JointType::Fixed | JointType::Spherical => [Exact::int(1), Exact::zero(), Exact::zero()],
            _ => super::axis::unit(axis).ok_or_else(|| self.error(&at, "its axis is the zero vector"))?,
        };
        self.links.push(Link { name: child.into(), inertial: None, depth, named: false });
        let child = self.links.len() - 1;
        self.joints.push(Joint { name: name.into(), kind, parent, child, origin, axis, damping: None, coordinate });
        let joint = self.joints.len() - 1;
        self.symbols.extend(own.iter().flat_map(|c| symbols_of(c)).map(|s| (s, joint)));
        Ok(LinkId(child))
    }

    /// The coordinate `q` of a new joint, its speed `u_q` and effort `tau_q` are no name the
    /// tree's other joints' symbols (or time, `t`) have. (Two joints' symbols `{c, u_c, tau_c}`
    /// and `{q, u_q, tau_q}` meet exactly when one of `q`, `u_q`, `tau_q` is one of the
    /// other's: `u_c = tau_q` cannot be.)
    fn check_symbols(&self, q: &str, at: &str) -> Result<()> {
        if q == "t" {
            return Err(self.error(at, "its coordinate would be `t`, the name of time"));
        }
        for symbol in symbols_of(q) {
            let Some(&j) = self.symbols.get(&symbol) else { continue };
            let other = &self.joints[j];
            let problem = if symbol == q && other.symbols().iter().any(|c| c == q) {
                format!("its name and joint `{}`'s both become the coordinate `{symbol}`", other.name)
            } else {
                format!("its symbols and joint `{}`'s are both named `{symbol}`", other.name)
            };
            return Err(self.error(at, problem));
        }
        Ok(())
    }

    fn link(&self, link: LinkId) -> Result<usize> {
        if link.0 < self.links.len() {
            Ok(link.0)
        } else {
            Err(self.error(format!("link #{}", link.0), "is not a link of this tree"))
        }
    }

    /// The error for a problem at `at` (a link, a joint): against the URDF file the tree was
    /// read from, or the model.
    pub(crate) fn error(&self, at: impl Into<String>, problem: impl Into<String>) -> KaneError {
        match &self.source {
            Some(source) if self.mjcf => {
                KaneError::Mjcf { source_name: source.clone(), at: at.into(), problem: problem.into() }
            }
            Some(source) => KaneError::Urdf { source_name: source.clone(), at: at.into(), problem: problem.into() },
            None => KaneError::Tree { model: self.name.clone(), at: at.into(), problem: problem.into() },
        }
    }

    /// Every name the tree's variables have: a free root's coordinates, speeds and inputs,
    /// then each movable joint's.
    pub(crate) fn symbol_names(&self) -> Vec<String> {
        use super::local::{BASE_COORDINATES, BASE_INPUTS, BASE_SPEEDS};
        let base = BASE_COORDINATES.iter().chain(&BASE_SPEEDS).chain(&BASE_INPUTS).map(|s| s.to_string());
        let mut names: Vec<String> = if self.floating { base.collect() } else { vec![] };
        names.extend(self.coordinate_names());
        let speeds = self.movable().flat_map(|j| self.joints[j].speed_names());
        names.extend(speeds.flat_map(|s| [format!("u_{s}"), format!("tau_{s}")]));
        names
    }

    /// Each movable joint's index into `joints`, in order.
    pub(crate) fn movable(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.joints.len()).filter(|&j| self.joints[j].kind != JointType::Fixed)
    }

    /// The rotation of joint `j`'s frame in its parent's.
    pub(crate) fn rotation(&self, j: usize) -> Matrix {
        self.joints[j].origin.matrix()
    }
}

/// The most links a tree may have (the largest robots of example-robot-data have under a
/// hundred and fifty; the checks before a derivation evaluate the mass matrix, `n²` entries).
pub const MAX_LINKS: usize = 1_000;

/// The most movable joints on the way from the root to any link (a humanoid's hand is about
/// fifteen). The mass matrix is built by walking each joint's wrench to the root, work that
/// grows with the depth: at the limits (a thousand links, this depth) the checks before a
/// derivation take about a second (BENCHMARKS.md, "Untrusted input").
pub const MAX_DEPTH: usize = 64;

/// The coordinate (and `u_<name>`, `tau_<name>`) a movable joint called `name` gets: its
/// letters, digits and `_`, every other character as `_`, and a leading `j` unless it starts
/// with a letter (URDF's `joint_0.0` is `joint_0_0`, `1` is `j1`).
///
/// ```
/// assert_eq!(kane_sym::tree::coordinate_name("joint_0.0"), "joint_0_0");
/// assert_eq!(kane_sym::tree::coordinate_name("2nd"), "j2nd");
/// ```
pub fn coordinate_name(name: &str) -> String {
    let s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if s.starts_with(|c: char| c.is_ascii_alphabetic()) { s } else { format!("j{s}") }
}
