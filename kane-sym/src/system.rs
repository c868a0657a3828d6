//! [`System`]: a mechanical system described the way Kane's method needs it.
//!
//! Declare coordinates, speeds (independent, then dependent), parameters and inputs; relate
//! speeds to coordinates by kinematic equations; build frames, points, particles and rigid
//! bodies; apply loads; state constraints. Nothing is derived here: [`crate::kane`] does that.

use crate::error::{KaneError, Result};
use crate::frame::{Axis, Frame, Frames};
use crate::symbols::{Role, Symbols};
use crate::vector::Vector;
use symbolica::atom::{Atom, AtomCore, Symbol};

/// A handle to a point of one [`System`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Point(pub(crate) usize);

/// How a point moves.
#[derive(Clone, Debug)]
pub(crate) enum PointMotion {
    /// Fixed in the inertial frame.
    Fixed,
    /// Located by a position vector from another point.
    From(Point, Vector),
    /// Its velocity in the inertial frame is given directly (Eq. 39 style).
    Velocity(Vector),
    /// Located by a position vector from another point (for kinematics and potential energy),
    /// with its velocity relative to that point given directly in terms of the speeds (a free
    /// body's origin, whose position rates are the speeds rotated into the inertial frame).
    Tracked(Point, Vector, Vector),
}

#[derive(Clone, Debug)]
pub(crate) struct PointData {
    pub(crate) name: String,
    pub(crate) motion: PointMotion,
}

/// A central inertia dyadic, given by its matrix in a frame.
#[derive(Clone, Debug)]
pub struct Inertia {
    pub(crate) frame: Frame,
    pub(crate) matrix: [[Atom; 3]; 3],
}

impl Inertia {
    /// The dyadic with `matrix` (symmetric: products of inertia off the diagonal) in `frame`.
    pub fn new(frame: Frame, matrix: [[Atom; 3]; 3]) -> Self {
        Inertia { frame, matrix }
    }
    /// Principal moments `ixx, iyy, izz` about `frame`'s axes.
    pub fn principal(frame: Frame, ixx: Atom, iyy: Atom, izz: Atom) -> Self {
        let z = || Atom::num(0);
        Inertia { frame, matrix: [[ixx, z(), z()], [z(), iyy, z()], [z(), z(), izz]] }
    }
}

/// A particle or a rigid body.
#[derive(Clone, Debug)]
pub(crate) enum Body {
    Particle { name: String, point: Point, mass: Atom },
    Rigid { name: String, frame: Frame, center: Point, mass: Atom, inertia: Box<Inertia> },
}

impl Body {
    /// The body's name, the point its mass is at (a particle's point, a rigid body's center)
    /// and its mass.
    pub(crate) fn mass_point(&self) -> (&str, Point, &Atom) {
        match self {
            Body::Particle { name, point, mass } => (name, *point, mass),
            Body::Rigid { name, center, mass, .. } => (name, *center, mass),
        }
    }
}

/// A force at a point or a torque on a frame.
#[derive(Clone, Debug)]
pub(crate) enum Load {
    Force { point: Point, force: Vector },
    Torque { frame: Frame, torque: Vector },
}

/// How a kinematic relation was given.
#[derive(Clone, Debug)]
pub(crate) enum Kinematic {
    /// `q' = expr(q, u, t)`.
    CoordinateRate { q: usize, rate: Atom },
    /// `u = expr(q, q', t)`, linear in `q'`.
    SpeedDefinition { u: usize, expr: Atom },
}

/// A constraint.
#[derive(Clone, Debug)]
pub(crate) enum Constraint {
    /// `f(q, t) = 0`.
    Configuration(Atom),
    /// `f(q, u, t) = 0`, linear in the speeds.
    Velocity(Atom),
    /// Rolling without slip: the material point of the body fixed in `frame` at `offset` from
    /// `center` has no velocity along `direction`.
    NoSlip { frame: Frame, center: Point, offset: Vector, direction: Vector },
}

/// A mechanical system to derive equations of motion for.
///
/// ```
/// use kane_sym::{Axis, System, Vector};
/// // A particle on a spring along N.x.
/// let mut s = System::new("spring").unwrap();
/// let x = s.coordinate("x").unwrap();
/// let v = s.speed("v").unwrap();
/// let (m, k) = (s.parameter("m").unwrap(), s.parameter("k").unwrap());
/// s.kinematic(&x, v.clone()).unwrap();
/// let n = s.inertial_frame();
/// let o = s.origin();
/// let p = s.point_at("P", o, Vector::unit(n, Axis::X) * &x).unwrap();
/// s.particle("P", p, m.clone()).unwrap();
/// s.force(p, Vector::unit(n, Axis::X) * &(-(&k * &x))).unwrap();
/// let eqs = kane_sym::kane::derive(&s).unwrap();
/// assert_eq!(eqs.n_speeds(), 1);
/// ```
#[derive(Clone, Debug)]
pub struct System {
    pub(crate) name: String,
    pub(crate) title: String,
    pub(crate) symbols: Symbols,
    pub(crate) frames: Frames,
    /// Per frame, `Some((axis, angle))` for a rotation by `angle` about the unit vector with
    /// components `axis` (the same in the frame and its parent), whose angular velocity relative
    /// to the parent is `angle' * axis`, filled in at derivation once `q'` is known.
    pub(crate) angles: Vec<Option<([Atom; 3], Atom)>>,
    pub(crate) points: Vec<PointData>,
    pub(crate) bodies: Vec<Body>,
    pub(crate) loads: Vec<Load>,
    pub(crate) kinematics: Vec<Kinematic>,
    pub(crate) constraints: Vec<Constraint>,
    pub(crate) dependent: Vec<usize>,
    pub(crate) inertial: Frame,
    pub(crate) origin: Point,
    pub(crate) simplification: crate::Simplification,
    pub(crate) dependent_coordinates: Option<Vec<usize>>,
    /// The indices into `loads` of the forces [`System::gravity`] pushed (for the energies).
    pub(crate) gravity_loads: Vec<usize>,
    /// Frames whose poses and Jacobians the generated code reports ([`System::kinematic_frame`]).
    pub(crate) kinematic_frames: Vec<(String, Frame, Point)>,
    /// Groups of coordinates of unit norm ([`System::unit_norm`]), as coordinate indices.
    pub(crate) unit_norm: Vec<Vec<usize>>,
}

impl System {
    /// A new system named `name` (a Rust identifier: it names the generated module), with an
    /// inertial frame `N` and a fixed origin `O`.
    pub fn new(name: &str) -> Result<Self> {
        crate::allowance::acquire()?;
        let symbols = Symbols::new(name)?;
        let mut frames = Frames::default();
        let inertial = frames.add_root("N");
        Ok(System {
            name: name.into(),
            title: name.into(),
            symbols,
            frames,
            angles: vec![None],
            points: vec![PointData { name: "O".into(), motion: PointMotion::Fixed }],
            bodies: vec![],
            loads: vec![],
            kinematics: vec![],
            constraints: vec![],
            dependent: vec![],
            inertial,
            origin: Point(0),
            simplification: crate::Simplification::Full,
            dependent_coordinates: None,
            gravity_loads: vec![],
            kinematic_frames: vec![],
            unit_norm: vec![],
        })
    }

    /// A one-line description carried into the generated code.
    pub fn set_title(&mut self, title: &str) {
        self.title = title.into();
    }

    /// How hard derivation simplifies intermediate expressions ([`crate::Simplification`]).
    pub fn set_simplification(&mut self, level: crate::Simplification) {
        self.simplification = level;
    }

    /// The model name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The number of independent speeds: the degrees of freedom of the motion.
    pub fn n_independent(&self) -> usize {
        self.symbols.speeds.len() - self.dependent.len()
    }

    /// The coordinates' names, in declaration order.
    pub fn coordinate_names(&self) -> Vec<&str> {
        self.symbols.coordinates.iter().map(|(n, _)| n.as_str()).collect()
    }

    /// The inputs' names, in declaration order.
    pub fn input_names(&self) -> Vec<&str> {
        self.symbols.inputs.iter().map(|(n, _)| n.as_str()).collect()
    }

    /// The one-line description ([`System::set_title`]).
    pub fn title(&self) -> &str {
        &self.title
    }

    /// The symbol table.
    pub fn symbols(&self) -> &Symbols {
        &self.symbols
    }

    /// The frames.
    pub fn frames(&self) -> &Frames {
        &self.frames
    }

    /// Time `t`.
    pub fn time(&self) -> Atom {
        Atom::var(self.symbols.time)
    }

    /// Declare a generalized coordinate.
    pub fn coordinate(&mut self, name: &str) -> Result<Atom> {
        Ok(Atom::var(self.symbols.add_coordinate(name)?))
    }

    /// Declare an independent generalized speed.
    pub fn speed(&mut self, name: &str) -> Result<Atom> {
        Ok(Atom::var(self.symbols.add_speed(name)?))
    }

    /// Declare a dependent generalized speed (fixed by the constraints).
    pub fn dependent_speed(&mut self, name: &str) -> Result<Atom> {
        let s = self.symbols.add_speed(name)?;
        self.dependent.push(self.symbols.speeds.len() - 1);
        Ok(Atom::var(s))
    }

    /// Choose which speeds are dependent (by name), replacing the choice made at declaration.
    /// Deriving the same system under several choices gives the partitions a runtime can
    /// switch between at toggle positions.
    pub fn set_dependent_speeds(&mut self, names: &[&str]) -> Result<()> {
        let mut dep = Vec::new();
        for n in names {
            let i = self.symbols.speeds.iter().position(|(s, _)| s == n).ok_or_else(|| KaneError::NotDeclared {
                name: (*n).into(),
                role: "speed",
                model: self.name.clone(),
            })?;
            if dep.contains(&i) {
                return Err(KaneError::DuplicateName { name: (*n).into() });
            }
            dep.push(i);
        }
        self.dependent = dep;
        Ok(())
    }

    /// Choose the coordinates the configuration constraints eliminate in a linearization (one
    /// per configuration constraint). Without this choice, the coordinates whose rates are
    /// dependent speeds and that the configuration constraints read are taken, when there are
    /// exactly as many of them as constraints.
    pub fn set_dependent_coordinates(&mut self, names: &[&str]) -> Result<()> {
        let mut dep = Vec::new();
        for n in names {
            let i = self.symbols.coordinates.iter().position(|(s, _)| s == n).ok_or_else(|| {
                KaneError::NotDeclared { name: (*n).into(), role: "coordinate", model: self.name.clone() }
            })?;
            if dep.contains(&i) {
                return Err(KaneError::DuplicateName { name: (*n).into() });
            }
            dep.push(i);
        }
        self.dependent_coordinates = Some(dep);
        Ok(())
    }

    /// Rename the model (the generated module), keeping its symbols.
    pub fn rename(&mut self, name: &str) -> Result<()> {
        crate::names::check_model_name(name)?;
        self.name = name.into();
        Ok(())
    }

    /// Declare a constant parameter.
    pub fn parameter(&mut self, name: &str) -> Result<Atom> {
        Ok(Atom::var(self.symbols.add_parameter(name)?))
    }

    /// Declare a specified input (a force component, a control).
    pub fn input(&mut self, name: &str) -> Result<Atom> {
        Ok(Atom::var(self.symbols.add_input(name)?))
    }

    /// Declare a prescribed function of time with `derivatives` known derivatives; its value
    /// and derivatives become inputs `name`, `name_dot`, ... . Returns the value's symbol.
    pub fn prescribed(&mut self, name: &str, derivatives: usize) -> Result<Atom> {
        Ok(Atom::var(self.symbols.add_prescribed(name, derivatives)?))
    }

    fn symbol_of(&self, a: &Atom, what: &'static str) -> Result<Symbol> {
        a.get_symbol().filter(|s| self.symbols.role(*s).is_some()).ok_or_else(|| KaneError::NotDeclared {
            name: a.to_string(),
            role: what,
            model: self.name.clone(),
        })
    }

    fn coordinate_index(&self, q: &Atom) -> Result<usize> {
        match self.symbols.role(self.symbol_of(q, "coordinate")?) {
            Some(Role::Coordinate(i)) => Ok(i),
            _ => Err(KaneError::NotDeclared { name: q.to_string(), role: "coordinate", model: self.name.clone() }),
        }
    }

    fn speed_index(&self, u: &Atom) -> Result<usize> {
        match self.symbols.role(self.symbol_of(u, "speed")?) {
            Some(Role::Speed(i)) => Ok(i),
            _ => Err(KaneError::NotDeclared { name: u.to_string(), role: "speed", model: self.name.clone() }),
        }
    }

    /// The symbol for `q'`, to write speed definitions such as `u2 = r sin(phi) theta'`.
    pub fn rate(&self, q: &Atom) -> Result<Atom> {
        Ok(Atom::var(self.symbols.coordinate_rates[self.coordinate_index(q)?]))
    }

    /// The kinematic differential equation `q' = rate(q, u, t)`.
    pub fn kinematic(&mut self, q: &Atom, rate: Atom) -> Result<()> {
        let i = self.coordinate_index(q)?;
        self.symbols.check_known(&rate, &format!("the kinematic equation of `{q}`"))?;
        self.kinematics.push(Kinematic::CoordinateRate { q: i, rate });
        Ok(())
    }

    /// Define speed `u` as `expr`, linear in the coordinate rates ([`System::rate`]); the
    /// kinematic equations `q' = C u + D` are solved from all definitions together.
    pub fn define_speed(&mut self, u: &Atom, expr: Atom) -> Result<()> {
        let i = self.speed_index(u)?;
        self.symbols.check_known(&expr, &format!("the definition of speed `{u}`"))?;
        self.kinematics.push(Kinematic::SpeedDefinition { u: i, expr });
        Ok(())
    }

    /// The inertial frame `N`.
    pub fn inertial_frame(&self) -> Frame {
        self.inertial
    }

    /// The fixed origin `O`.
    pub fn origin(&self) -> Point {
        self.origin
    }

    /// A frame rotated from `parent` by `angle` about `parent`'s `axis` (a simple rotation).
    /// Chains of these give body-fixed sequences (yaw, then lean, then spin).
    pub fn orient_axis(&mut self, name: &str, parent: Frame, axis: Axis, angle: &Atom) -> Result<Frame> {
        self.frames.check(parent)?;
        self.symbols.check_known(angle, &format!("the angle of frame `{name}`"))?;
        let f = self.frames.add_simple(name, parent, axis, angle, Atom::num(0));
        let unit = std::array::from_fn(|i| Atom::num(if i == axis as usize { 1 } else { 0 }));
        self.angles.push(Some((unit, angle.clone())));
        Ok(f)
    }

    /// A frame rotated from `parent` by `angle` about the unit vector whose components in
    /// `parent` are `axis` (a joint axis of any direction; the components are the same in the
    /// new frame). An axis along a basis vector is [`System::orient_axis`]'s simple rotation;
    /// an axis whose components are numbers must have unit length exactly.
    ///
    /// ```
    /// use kane_sym::{number, System};
    /// let mut s = System::new("tilted").unwrap();
    /// let q = s.coordinate("q").unwrap();
    /// let n = s.inertial_frame();
    /// let (three, four) = (number("0.6").unwrap(), number("0.8").unwrap());
    /// assert!(s.orient_about("B", n, [three, four, number(0).unwrap()], &q).is_ok());
    /// let half = number("0.5").unwrap();
    /// assert!(s.orient_about("C", n, [half.clone(), half, number(0).unwrap()], &q).is_err());
    /// ```
    pub fn orient_about(&mut self, name: &str, parent: Frame, axis: [Atom; 3], angle: &Atom) -> Result<Frame> {
        self.frames.check(parent)?;
        self.symbols.check_known(angle, &format!("the angle of frame `{name}`"))?;
        for c in &axis {
            self.symbols.check_known(c, &format!("the axis of frame `{name}`"))?;
        }
        let along = |k: usize| (0..3).all(|i| axis[i] == Atom::num(if i == k { 1 } else { 0 }));
        if let Some(k) = (0..3).find(|&k| along(k)) {
            return self.orient_axis(name, parent, [Axis::X, Axis::Y, Axis::Z][k], angle);
        }
        let norm2 = (&axis[0] * &axis[0] + &axis[1] * &axis[1] + &axis[2] * &axis[2]).expand();
        if matches!(norm2.as_view(), symbolica::atom::AtomView::Num(_)) && norm2 != Atom::num(1) {
            return Err(KaneError::BadValue {
                name: String::new(),
                value: format!("[{}, {}, {}]", axis[0], axis[1], axis[2]),
                why: "a rotation axis must have unit length",
            });
        }
        let f = self.frames.add_about(name, parent, &axis, angle);
        self.angles.push(Some((axis, angle.clone())));
        Ok(f)
    }

    /// A frame whose orientation to `parent` is `dcm` (rows: the new frame's basis in
    /// `parent`'s, in terms of the coordinates) and whose angular velocity relative to
    /// `parent` is `omega` (components in the new frame, in terms of the speeds), both given:
    /// a free body oriented by a quaternion, whose rates follow from `omega` by the kinematic
    /// equations. `omega` must be the angular velocity `dcm` implies on the motion; it is not
    /// checked.
    pub fn orient_free(&mut self, name: &str, parent: Frame, dcm: [[Atom; 3]; 3], omega: [Atom; 3]) -> Result<Frame> {
        self.frames.check(parent)?;
        for c in dcm.iter().flatten().chain(&omega) {
            self.symbols.check_known(c, &format!("the orientation of frame `{name}`"))?;
        }
        let f = self.frames.add_constant(name, parent, dcm);
        self.frames.data[f.0].omega = omega;
        self.angles.push(None);
        Ok(f)
    }

    /// A frame at a constant orientation to `parent`: the rows of `dcm` are the new frame's
    /// basis vectors in `parent`'s basis (`b_i = sum_j dcm[i][j] a_j`). A joint's fixed
    /// offset, say; the matrix is not checked for orthogonality (its entries may be symbols).
    pub fn orient_constant(&mut self, name: &str, parent: Frame, dcm: [[Atom; 3]; 3]) -> Result<Frame> {
        self.frames.check(parent)?;
        for c in dcm.iter().flatten() {
            self.symbols.check_known(c, &format!("the orientation of frame `{name}`"))?;
            if self.symbols.varies(c) {
                return Err(KaneError::Unsupported {
                    what: format!("frame `{name}`: a constant orientation that depends on time, coordinates or speeds"),
                });
            }
        }
        let f = self.frames.add_constant(name, parent, dcm);
        self.angles.push(None);
        Ok(f)
    }

    /// A frame reached from `parent` by a body-fixed sequence of simple rotations: the first
    /// about `parent`'s axis, each next one about the axis of the frame the previous rotation
    /// produced (yaw, then lean, then spin). Intermediate frames are named `name_1`, `name_2`.
    ///
    /// ```
    /// use kane_sym::{Axis, System};
    /// let mut s = System::new("gimbal").unwrap();
    /// let q: Vec<_> = ["a", "b", "c"].iter().map(|n| s.coordinate(n).unwrap()).collect();
    /// let n = s.inertial_frame();
    /// let body = s.orient_body_fixed("B", n, [(Axis::Z, &q[0]), (Axis::X, &q[1]), (Axis::Y, &q[2])]).unwrap();
    /// assert_eq!(s.frames().name(body), "B");
    /// ```
    pub fn orient_body_fixed<const K: usize>(
        &mut self,
        name: &str,
        parent: Frame,
        rotations: [(Axis, &Atom); K],
    ) -> Result<Frame> {
        let mut f = parent;
        for (k, (axis, angle)) in rotations.iter().enumerate() {
            let n = if k + 1 == K { name.to_string() } else { format!("{name}_{}", k + 1) };
            f = self.orient_axis(&n, f, *axis, angle)?;
        }
        Ok(f)
    }

    /// A frame reached from `parent` by a space-fixed sequence: each rotation about an axis of
    /// `parent` (fixed in space), in the order given. A space-fixed sequence equals the
    /// body-fixed sequence of the same rotations in reverse order, which is how it is built.
    pub fn orient_space_fixed<const K: usize>(
        &mut self,
        name: &str,
        parent: Frame,
        rotations: [(Axis, &Atom); K],
    ) -> Result<Frame> {
        let mut reversed = rotations;
        reversed.reverse();
        self.orient_body_fixed(name, parent, reversed)
    }

    fn check_vector(&self, v: &Vector, context: &str) -> Result<()> {
        for (f, _) in &v.terms {
            self.frames.check(Frame(*f))?;
        }
        for c in v.all_components() {
            self.symbols.check_known(c, context)?;
        }
        Ok(())
    }

    fn check_point(&self, p: Point) -> Result<()> {
        if p.0 < self.points.len() { Ok(()) } else { Err(KaneError::undefined(format!("point #{}", p.0))) }
    }

    /// A point located at `r` from point `from`.
    pub fn point_at(&mut self, name: &str, from: Point, r: Vector) -> Result<Point> {
        self.check_point(from)?;
        self.check_vector(&r, &format!("the position of point `{name}`"))?;
        self.points.push(PointData { name: name.into(), motion: PointMotion::From(from, r) });
        Ok(Point(self.points.len() - 1))
    }

    /// A point whose velocity in the inertial frame is `v` (linear in the speeds).
    pub fn point_with_velocity(&mut self, name: &str, v: Vector) -> Result<Point> {
        self.check_vector(&v, &format!("the velocity of point `{name}`"))?;
        self.points.push(PointData { name: name.into(), motion: PointMotion::Velocity(v) });
        Ok(Point(self.points.len() - 1))
    }

    /// A point at `r` from point `from` whose velocity relative to `from` is `v`, given in
    /// terms of the speeds (linear in them) rather than derived from `r`: the origin of a
    /// free-floating base, whose position coordinates' rates are its body-frame speeds
    /// rotated into the inertial frame. `v` must be the time derivative of `r` on the motion
    /// (the kinematic equations make it so); it is not checked.
    pub fn point_tracked(&mut self, name: &str, from: Point, r: Vector, v: Vector) -> Result<Point> {
        self.check_point(from)?;
        self.check_vector(&r, &format!("the position of point `{name}`"))?;
        self.check_vector(&v, &format!("the velocity of point `{name}`"))?;
        self.points.push(PointData { name: name.into(), motion: PointMotion::Tracked(from, r, v) });
        Ok(Point(self.points.len() - 1))
    }

    /// The position of `p` relative to `base`, following the chain of [`System::point_at`]
    /// locations from `p` back to `base`.
    pub fn position(&self, p: Point, base: Point) -> Result<Vector> {
        self.check_point(p)?;
        self.check_point(base)?;
        let mut r = Vector::zero();
        let mut at = p;
        while at != base {
            match &self.points[at.0].motion {
                PointMotion::From(from, step) | PointMotion::Tracked(from, step, _) => {
                    r = r + step.clone();
                    at = *from;
                }
                _ => {
                    return Err(KaneError::undefined(format!(
                        "a location of point `{}` from point `{}`",
                        self.points[p.0].name, self.points[base.0].name
                    )));
                }
            }
        }
        Ok(r)
    }

    /// Report the pose of `frame` with its origin at `origin` under `name`: forward kinematics
    /// and the frame's Jacobian are generated for every such frame, in declaration order (a
    /// robot's links, a tool's tip).
    pub fn kinematic_frame(&mut self, name: &str, frame: Frame, origin: Point) -> Result<()> {
        self.frames.check(frame)?;
        self.check_point(origin)?;
        if self.kinematic_frames.iter().any(|(n, _, _)| n == name) {
            return Err(KaneError::DuplicateName { name: name.into() });
        }
        self.position(origin, self.origin)?;
        self.kinematic_frames.push((name.into(), frame, origin));
        Ok(())
    }

    /// Declare that `coordinates` (a unit quaternion, say) have unit norm: their kinematic
    /// equations keep the norm, and the generated code gets `normalize_coordinates` (and the
    /// `Model` impl `normalize`, which kane-runtime's simulations call before every step) to
    /// remove the integrator's drift from it, and `unit_norm_residuals` to report it.
    pub fn unit_norm(&mut self, coordinates: &[&Atom]) -> Result<()> {
        let group = coordinates.iter().map(|q| self.coordinate_index(q)).collect::<Result<Vec<_>>>()?;
        if group.is_empty() || self.unit_norm.iter().flatten().any(|i| group.contains(i)) {
            return Err(KaneError::ConstraintMismatch {
                detail: "a unit-norm group needs coordinates that are in no other group".into(),
            });
        }
        self.unit_norm.push(group);
        Ok(())
    }

    /// A declared symbol by name (a coordinate, speed, parameter or input, or `t`): for
    /// expressions over a system built elsewhere (the zoo, a URDF import).
    pub fn symbol(&self, name: &str) -> Option<Atom> {
        self.symbols.atom(name)
    }

    /// Name a quantity of the model for printed closed forms: wherever an intermediate of the
    /// closed form (an entry of `A`, of `A' u_I + B'`, of `F - L`, ...) equals `expr` or
    /// `-expr`, the printed forms (the generated docs, `kane derive --markdown`, the
    /// snapshots) call it `name` and build on it, the way the paper writes Example 3 over
    /// `eps`. The generated code computes the same values either way.
    ///
    /// `expr` may use time, coordinates, speeds, parameters and inputs; `name` follows the
    /// name rule and is taken like any declared name.
    ///
    /// ```
    /// use kane_sym::prelude::*;
    /// let mut s = System::new("slider").unwrap();
    /// let (x, a) = (s.coordinate("x").unwrap(), s.parameter("a").unwrap());
    /// s.define("ax", &a * &x).unwrap();
    /// assert!(s.define("ax", a.clone()).is_err()); // the name is taken
    /// ```
    pub fn define(&mut self, name: &str, expr: Atom) -> Result<()> {
        self.symbols.check_known(&expr, &format!("the definition of `{name}`"))?;
        let rate = expr.get_all_symbols(false).into_iter().find(|s| {
            matches!(self.symbols.role(*s), Some(Role::CoordinateRate(_) | Role::SpeedRate(_) | Role::Definition(_)))
        });
        if let Some(sym) = rate {
            return Err(KaneError::UnknownSymbol {
                symbol: sym.get_name().to_string(),
                context: format!("the definition of `{name}` (time, coordinates, speeds, parameters and inputs only)"),
            });
        }
        self.symbols.add_definition(name, expr)
    }

    /// The names of the frames [`System::kinematic_frame`] declared, in order.
    pub fn kinematic_frame_names(&self) -> Vec<&str> {
        self.kinematic_frames.iter().map(|(n, _, _)| n.as_str()).collect()
    }

    /// The point's name.
    pub fn point_name(&self, p: Point) -> &str {
        &self.points[p.0].name
    }

    /// A particle of `mass` at `point`.
    pub fn particle(&mut self, name: &str, point: Point, mass: Atom) -> Result<()> {
        self.check_point(point)?;
        self.symbols.check_known(&mass, &format!("the mass of `{name}`"))?;
        self.bodies.push(Body::Particle { name: name.into(), point, mass });
        Ok(())
    }

    /// A rigid body fixed in `frame`, mass centre `center`, central inertia `inertia`.
    pub fn rigid_body(&mut self, name: &str, frame: Frame, center: Point, mass: Atom, inertia: Inertia) -> Result<()> {
        self.frames.check(frame)?;
        self.frames.check(inertia.frame)?;
        self.check_point(center)?;
        self.symbols.check_known(&mass, &format!("the mass of `{name}`"))?;
        for row in &inertia.matrix {
            for c in row {
                self.symbols.check_known(c, &format!("the inertia of `{name}`"))?;
            }
        }
        self.bodies.push(Body::Rigid { name: name.into(), frame, center, mass, inertia: Box::new(inertia) });
        Ok(())
    }

    /// A force applied at `point`.
    pub fn force(&mut self, point: Point, force: Vector) -> Result<()> {
        self.check_point(point)?;
        let ctx = format!("the force on point `{}`", self.points[point.0].name);
        self.check_vector(&force, &ctx)?;
        self.loads.push(Load::Force { point, force });
        Ok(())
    }

    /// A torque applied to the body fixed in `frame`.
    pub fn torque(&mut self, frame: Frame, torque: Vector) -> Result<()> {
        self.frames.check(frame)?;
        let ctx = format!("the torque on frame `{}`", self.frames.name(frame));
        self.check_vector(&torque, &ctx)?;
        self.loads.push(Load::Torque { frame, torque });
        Ok(())
    }

    /// Gravity: the force `mass * g` at every particle and mass centre declared so far.
    pub fn gravity(&mut self, g: Vector) -> Result<()> {
        let applied: Vec<(Point, Atom)> = self
            .bodies
            .iter()
            .map(|b| match b {
                Body::Particle { point, mass, .. } => (*point, mass.clone()),
                Body::Rigid { center, mass, .. } => (*center, mass.clone()),
            })
            .collect();
        for (p, m) in applied {
            self.force(p, &g * &m)?;
            self.gravity_loads.push(self.loads.len() - 1);
        }
        Ok(())
    }

    /// A configuration (holonomic) constraint `f(q, t) = 0`; it is differentiated into the
    /// velocity form `u_D = A u_I + B` (and reported as a position residual).
    pub fn configuration_constraint(&mut self, f: Atom) -> Result<()> {
        self.symbols.check_known(&f, "a configuration constraint")?;
        if self.symbols.has_speed(&f) {
            return Err(KaneError::ConstraintMismatch {
                detail: format!("configuration constraint `{f}` contains speeds; state it as a velocity constraint"),
            });
        }
        self.constraints.push(Constraint::Configuration(f));
        Ok(())
    }

    /// A velocity (nonholonomic, possibly time-varying) constraint `f(q, u, t) = 0`, linear in
    /// the speeds, solved for the dependent speeds.
    pub fn velocity_constraint(&mut self, f: Atom) -> Result<()> {
        self.symbols.check_known(&f, "a velocity constraint")?;
        self.constraints.push(Constraint::Velocity(f));
        Ok(())
    }

    /// Rolling without slip: the material point of the body fixed in `frame` that is at
    /// `offset` from the body's point `center` (a wheel's centre, `offset` reaching the contact)
    /// has no velocity along each of `directions` (the two tangents of the ground, say). The
    /// velocity of `center` and the angular velocity of `frame` come from the kinematics, so the
    /// model need not write them out: one velocity constraint per direction.
    pub fn no_slip(&mut self, frame: Frame, center: Point, offset: Vector, directions: &[Vector]) -> Result<()> {
        self.frames.check(frame)?;
        self.check_point(center)?;
        self.check_vector(&offset, "the contact offset of a rolling constraint")?;
        for d in directions {
            self.check_vector(d, "the direction of a rolling constraint")?;
            self.constraints.push(Constraint::NoSlip { frame, center, offset: offset.clone(), direction: d.clone() });
        }
        Ok(())
    }

    /// The constraint `u_dep = expr(q, u_I, t)` given directly in the paper's form (Eq. 5).
    pub fn dependent_speed_equals(&mut self, u_dep: &Atom, expr: Atom) -> Result<()> {
        self.speed_index(u_dep)?;
        self.velocity_constraint(u_dep - &expr)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simplify::is_zero;

    /// A space-fixed X(a)-then-Y(b) sequence against its rotation matrix written out by hand:
    /// `R = R_y(b) R_x(a)` rotates N onto B, so B's basis in N (the DCM's rows) is `R^T`.
    #[test]
    fn space_fixed_sequence_matches_the_rotation_matrix() {
        let mut s = System::new("space_fixed_check").unwrap();
        let a = s.coordinate("a").unwrap();
        let b = s.coordinate("b").unwrap();
        let n = s.inertial_frame();
        let body = s.orient_space_fixed("B", n, [(Axis::X, &a), (Axis::Y, &b)]).unwrap();
        let (ca, sa, cb, sb) = (a.cos(), a.sin(), b.cos(), b.sin());
        let z = || Atom::num(0);
        let one = || Atom::num(1);
        let rx = [[one(), z(), z()], [z(), ca.clone(), -sa.clone()], [z(), sa.clone(), ca.clone()]];
        let ry = [[cb.clone(), z(), sb.clone()], [z(), one(), z()], [-sb.clone(), z(), cb.clone()]];
        let dcm = s.frames().dcm(body, n);
        for i in 0..3 {
            for j in 0..3 {
                // R[j][i] = sum_k ry[j][k] rx[k][i]
                let r = (0..3).fold(Atom::num(0), |acc, k| acc + &ry[j][k] * &rx[k][i]);
                assert!(is_zero(&(&dcm[i][j] - &r)), "dcm[{i}][{j}] = {} but R^T = {}", dcm[i][j], r);
            }
        }
        // And it is not the body-fixed X-then-Y sequence (the check can fail).
        let other = s.orient_body_fixed("C", n, [(Axis::X, &a), (Axis::Y, &b)]).unwrap();
        let d2 = s.frames().dcm(other, n);
        assert!((0..3).any(|i| (0..3).any(|j| !is_zero(&(&d2[i][j] - &dcm[i][j])))));
    }
}
