//! The XML of an MJCF file read into a [`Description`]: the compiler's settings, gravity,
//! and every body in MuJoCo's order (depth first, in file order) with its joints and
//! inertial element, `<default>` classes applied; numbers kept as the exact decimals they are
//! written as, every problem reported at the element it is found in.

use super::defaults::Defaults;
use super::geoms::{Geom, Shape};
use super::orientation::{self, Angles};
use crate::error::{KaneError, Result};
use crate::tree::{Inertial, Origin, Value};
use roxmltree::Node;

/// How a joint moves its body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    Hinge,
    Slide,
    Ball,
    Free,
}

#[derive(Clone, Debug)]
pub(crate) struct Joint {
    pub(crate) name: String,
    pub(crate) kind: Kind,
    /// Where it acts, and its axis, in its body's frame.
    pub(crate) pos: [Value; 3],
    pub(crate) axis: [Value; 3],
    pub(crate) damping: Value,
    /// The nonzero passive properties kane does not model: `armature`, `stiffness`,
    /// `frictionloss`, with their values as written.
    pub(crate) unmodelled: Vec<(&'static str, String)>,
}

#[derive(Clone, Debug)]
pub(crate) struct Body {
    pub(crate) name: String,
    /// The parent body's index, `None` for a child of `<worldbody>`.
    pub(crate) parent: Option<usize>,
    /// Its frame in its parent's: `pos`, then the orientation's quaternion (`w x y z`).
    pub(crate) frame: Origin,
    pub(crate) joints: Vec<Joint>,
    pub(crate) inertial: Option<Inertial>,
    /// Its geoms in the compiler's `inertiagrouprange` (MuJoCo's inertia of a body without
    /// `<inertial>`).
    pub(crate) geoms: Vec<Geom>,
}

/// A model as the file states it.
#[derive(Clone, Debug)]
pub(crate) struct Description {
    pub(crate) name: String,
    /// The acceleration of gravity (`<option gravity>`, or zero with its flag disabled).
    pub(crate) gravity: [Value; 3],
    /// Whether a body without `<inertial>` takes its mass from its geoms (`inertiafromgeom`
    /// `auto`, the default) rather than none (`false`).
    pub(crate) inertia_from_geoms: bool,
    /// `<compiler settotalmass>`, when positive.
    pub(crate) total_mass: Option<Value>,
    pub(crate) bodies: Vec<Body>,
    /// Forces MuJoCo applies beyond the joints' that kane does not model, each where it is
    /// and what it is: a body's `gravcomp`, fluid forces (`<option density viscosity wind>`),
    /// tendons (their springs, dampers and friction).
    pub(crate) unmodelled: Vec<(String, String)>,
}

/// The `<compiler>` settings the dynamics depend on.
#[derive(Clone, Debug)]
pub(crate) struct Compiler {
    pub(crate) angles: Angles,
    /// `inertiafromgeom`: `auto` (the default) rather than `false`.
    pub(crate) from_geoms: bool,
    /// `inertiagrouprange`: the geom groups that give a body its mass (default 0 to 5).
    pub(crate) groups: (f64, f64),
    /// `settotalmass`, when positive: every body's mass and inertia scaled to make it the total.
    pub(crate) total_mass: Option<Value>,
}

/// `inner` placed in `outer`: the placement of `outer ∘ inner`, exactly.
fn compose(outer: &Origin, inner: &Origin) -> Origin {
    let xyz = outer.place(&inner.xyz);
    let one = || [Value::one(), Value::zero(), Value::zero(), Value::zero()];
    let (a, b) = (outer.quaternion.clone().unwrap_or_else(one), inner.quaternion.clone().unwrap_or_else(one));
    let product = |i: usize, j: usize| Value { exact: &a[i].exact * &b[j].exact, approx: a[i].approx * b[j].approx };
    let sum = |terms: [(f64, usize, usize); 4]| {
        terms.iter().fold(Value::zero(), |s, &(sign, i, j)| {
            let p = product(i, j);
            if sign > 0.0 { s.add(&p) } else { s.sub(&p) }
        })
    };
    let q = [
        sum([(1.0, 0, 0), (-1.0, 1, 1), (-1.0, 2, 2), (-1.0, 3, 3)]),
        sum([(1.0, 0, 1), (1.0, 1, 0), (1.0, 2, 3), (-1.0, 3, 2)]),
        sum([(1.0, 0, 2), (-1.0, 1, 3), (1.0, 2, 0), (1.0, 3, 1)]),
        sum([(1.0, 0, 3), (1.0, 1, 2), (-1.0, 2, 1), (1.0, 3, 0)]),
    ];
    let rotated = outer.quaternion.is_some() || inner.quaternion.is_some();
    Origin { xyz, quaternion: rotated.then_some(q), ..Origin::identity() }
}

/// Where errors are reported: the file's name.
pub(crate) struct Reader<'a> {
    pub(crate) source: &'a str,
}

/// Elements that make bodies or joints in ways kane does not read: refused by name rather
/// than passed over.
const REFUSED: [&str; 5] = ["include", "replicate", "composite", "flexcomp", "attach"];

/// The deepest nesting of `<frame>` elements read.
const MAX_FRAME_DEPTH: usize = 64;

/// An element of a body (or of the world) with the `<frame>`s it sits in: their composed
/// placement in the body's frame (`None` for none), and the class its contents take.
type Framed<'a, 'i> = (Node<'a, 'i>, Option<Origin>, String);

impl Reader<'_> {
    pub(crate) fn error(&self, at: impl Into<String>, problem: impl Into<String>) -> KaneError {
        KaneError::Mjcf { source_name: self.source.into(), at: at.into(), problem: problem.into() }
    }

    /// Parse the whole file.
    pub(crate) fn description(&self, xml: &str) -> Result<Description> {
        if xml.len() as u64 > super::MAX_FILE_BYTES {
            return Err(self.error("the file", format!("is longer than {} MiB", super::MAX_FILE_BYTES >> 20)));
        }
        let doc = roxmltree::Document::parse(xml).map_err(|e| self.error("the XML", e.to_string()))?;
        let mujoco = doc.root_element();
        if mujoco.tag_name().name() != "mujoco" {
            return Err(self.error("the root element", format!("is <{}>, not <mujoco>", mujoco.tag_name().name())));
        }
        self.refuse_elements(mujoco)?;
        let name = mujoco.attribute("model").unwrap_or("mjcf").to_string();
        let compiler = self.compiler(mujoco)?;
        let gravity = self.gravity(mujoco)?;
        let defaults = Defaults::read(self, mujoco)?;
        let bodies = self.bodies(mujoco, &defaults, &compiler)?;
        let (inertia_from_geoms, total_mass) = (compiler.from_geoms, compiler.total_mass.clone());
        let unmodelled = self.unmodelled(mujoco)?;
        Ok(Description { name, gravity, inertia_from_geoms, total_mass, bodies, unmodelled })
    }

    /// `<include>`, `<frame>` and the generators of bodies anywhere, and constraints between
    /// bodies (`<equality>`), are refused by name.
    fn refuse_elements(&self, mujoco: Node) -> Result<()> {
        let bodies = mujoco.descendants().filter(|n| n.has_tag_name("body")).count();
        if bodies > super::MAX_LINKS {
            let problem = format!("has {bodies} <body> elements; at most {}", super::MAX_LINKS);
            return Err(self.error("the model", problem));
        }
        if let Some(n) = mujoco.descendants().find(|n| REFUSED.iter().any(|t| n.has_tag_name(*t))) {
            let tag = n.tag_name().name();
            let problem = match tag {
                "include" => "is not read: kane reads one self-contained file (paste the included file in)",
                _ => "is not read: kane reads bodies written out as <body> elements",
            };
            return Err(self.error(format!("<{tag}>"), problem));
        }
        if let Some(e) = mujoco.children().filter(|c| c.has_tag_name("equality")).find(|e| e.has_children()) {
            let first = e.children().find(|c| c.is_element()).map_or("", |c| c.tag_name().name());
            let problem = format!("<{first}>: equality constraints are not modelled (kane derives an open tree)");
            return Err(self.error("<equality>", problem));
        }
        Ok(())
    }

    /// The `<compiler>` settings the dynamics depend on (every `<compiler>` in order), the
    /// ones that change the model in ways kane does not follow refused.
    fn compiler(&self, mujoco: Node) -> Result<Compiler> {
        let mut c = Compiler { angles: Angles::default(), from_geoms: true, groups: (0.0, 5.0), total_mass: None };
        for element in mujoco.children().filter(|c| c.has_tag_name("compiler")) {
            for a in element.attributes() {
                let (name, value) = (a.name(), a.value());
                let at = format!("<compiler {name}=\"{value}\">");
                match (name, value) {
                    ("angle", "degree") => c.angles.degree = true,
                    ("angle", "radian") => c.angles.degree = false,
                    ("angle", _) => return Err(self.error(at, "is neither `degree` nor `radian`")),
                    ("eulerseq", s) => c.angles.sequence = self.sequence(s, &at)?,
                    ("inertiafromgeom", "auto") => c.from_geoms = true,
                    ("inertiafromgeom", "false") => c.from_geoms = false,
                    ("inertiagrouprange", v) => {
                        let [low, high] = self.numbers(v, &at)?;
                        c.groups = (low.approx, high.approx);
                    }
                    ("inertiafromgeom", _) => {
                        return Err(
                            self.error(at, "takes the bodies' inertia from their geoms, which kane does not compute")
                        );
                    }
                    ("coordinate", "local") | ("balanceinertia", "false") | ("alignfree", "false") => {}
                    ("coordinate" | "balanceinertia" | "alignfree", _) => {
                        return Err(self.error(at, "changes the bodies' frames or inertias; kane reads the default"));
                    }
                    ("settotalmass", v) => {
                        let total = self.number(v, &at)?;
                        c.total_mass = (total.approx > 0.0).then_some(total);
                    }
                    ("boundmass" | "boundinertia", v) if self.number(v, &at)?.approx > 0.0 => {
                        return Err(self.error(at, "rescales or bounds the masses; kane reads them as written"));
                    }
                    _ => {}
                }
            }
        }
        Ok(c)
    }

    fn sequence(&self, s: &str, at: &str) -> Result<[u8; 3]> {
        match <[u8; 3]>::try_from(s.as_bytes()) {
            Ok(seq) if seq.iter().all(|c| b"xyzXYZ".contains(c)) => Ok(seq),
            _ => Err(self.error(at, "is not three of the letters x, y, z, X, Y, Z")),
        }
    }

    /// `<option gravity>` (default `0 0 -9.81`), zero when `<flag gravity="disable">`.
    fn gravity(&self, mujoco: Node) -> Result<[Value; 3]> {
        let mut gravity = ["0", "0", "-9.81"].map(|t| Value::parse(t).expect("a number"));
        for option in mujoco.children().filter(|c| c.has_tag_name("option")) {
            if let Some(g) = option.attribute("gravity") {
                gravity = self.numbers(g, "<option gravity>")?;
            }
            let flags = option.children().filter(|c| c.has_tag_name("flag"));
            if flags.filter_map(|f| f.attribute("gravity")).any(|v| v == "disable") {
                gravity = std::array::from_fn(|_| Value::zero());
            }
        }
        Ok(gravity)
    }

    /// The forces beyond the joints' that MuJoCo would apply and kane does not model.
    fn unmodelled(&self, mujoco: Node) -> Result<Vec<(String, String)>> {
        let mut found = vec![];
        for body in mujoco.descendants().filter(|n| n.has_tag_name("body")) {
            if let Some(g) = body.attribute("gravcomp") {
                let name = body.attribute("name").unwrap_or("(unnamed)");
                if self.number(g, &format!("body `{name}`, gravcomp"))?.approx != 0.0 {
                    found.push((format!("body `{name}`"), format!("gravcomp=\"{g}\" (gravity compensation)")));
                }
            }
        }
        for option in mujoco.children().filter(|c| c.has_tag_name("option")) {
            for a in ["density", "viscosity", "wind"] {
                let Some(v) = option.attribute(a) else { continue };
                let values = v.split_whitespace().map(|x| self.number(x, &format!("<option {a}>")));
                if values.collect::<Result<Vec<_>>>()?.iter().any(|x| x.approx != 0.0) {
                    found.push(("<option>".into(), format!("{a}=\"{v}\" (fluid forces)")));
                }
            }
        }
        for tendon in mujoco.children().filter(|c| c.has_tag_name("tendon")) {
            if let Some(t) = tendon.children().find(|c| c.is_element()) {
                let what = "its springs, dampers and friction".to_string();
                found.push((format!("<tendon>, <{}>", t.tag_name().name()), what));
            }
        }
        Ok(found)
    }

    /// Every body, depth first in file order (MuJoCo's numbering), each with the class its
    /// children take (`childclass`, inherited).
    fn bodies(&self, mujoco: Node, defaults: &Defaults, compiler: &Compiler) -> Result<Vec<Body>> {
        let angles = &compiler.angles;
        let mut geom_count = 0;
        let mut bodies = vec![];
        let mut joints = 0;
        let worlds: Vec<Node> = mujoco.children().filter(|c| c.has_tag_name("worldbody")).collect();
        for world in &worlds {
            if let Some(j) = world.children().find(|c| c.has_tag_name("joint") || c.has_tag_name("freejoint")) {
                return Err(
                    self.error("<worldbody>", format!("has a <{}>: the world does not move", j.tag_name().name()))
                );
            }
        }
        let mut stack: Vec<(Node, Option<usize>, Option<Origin>, String)> = vec![];
        for world in worlds.iter().rev() {
            let framed = self.framed(*world, "body", "main", defaults, angles, 0)?;
            stack.extend(framed.into_iter().rev().map(|(b, f, c)| (b, None, f, c)));
        }
        while let Some((node, parent, outer, class)) = stack.pop() {
            let index = bodies.len();
            let name = node.attribute("name").map_or_else(|| format!("body{}", index + 1), str::to_string);
            let at = format!("body `{name}`");
            let class = match node.attribute("childclass") {
                Some(c) => {
                    defaults.check_class(self, c, &at)?;
                    c.to_string()
                }
                None => class,
            };
            let mut body_joints = vec![];
            for j in node.children().filter(|c| c.has_tag_name("joint") || c.has_tag_name("freejoint")) {
                body_joints.push(self.joint(j, defaults, &class, joints, &at)?);
                joints += 1;
            }
            let frame = match outer {
                Some(outer) => compose(&outer, &self.frame(node, angles, &at)?),
                None => self.frame(node, angles, &at)?,
            };
            let inertial = match node.children().find(|c| c.has_tag_name("inertial")) {
                Some(i) => Some(self.inertial(i, angles, &at)?),
                None => None,
            };
            let mut geoms = vec![];
            for (g, outer, class) in self.framed(node, "geom", &class, defaults, angles, 0)? {
                let geom = self.geom(g, defaults, &class, compiler, geom_count, &at)?;
                geoms.extend(geom.map(|g| g.placed_in(outer.as_ref())));
                geom_count += 1;
            }
            bodies.push(Body { name, parent, frame, joints: body_joints, inertial, geoms });
            let framed = self.framed(node, "body", &class, defaults, angles, 0)?;
            stack.extend(framed.into_iter().rev().map(|(b, f, c)| (b, Some(index), f, c)));
        }
        Ok(bodies)
    }

    /// The `tag` elements of `node` in file order, looking through `<frame>`s (each placing its
    /// contents by its `pos` and orientation, and giving them its `childclass`).
    fn framed<'a, 'i>(
        &self,
        node: Node<'a, 'i>,
        tag: &str,
        class: &str,
        defaults: &Defaults,
        angles: &Angles,
        depth: usize,
    ) -> Result<Vec<Framed<'a, 'i>>> {
        let mut out = vec![];
        for child in node.children().filter(|c| c.is_element()) {
            if child.has_tag_name(tag) {
                out.push((child, None, class.to_string()));
            } else if child.has_tag_name("frame") {
                let at =
                    format!("<frame{}>", child.attribute("name").map(|n| format!(" name=\"{n}\"")).unwrap_or_default());
                if depth >= MAX_FRAME_DEPTH {
                    return Err(self.error(at, format!("is nested more than {MAX_FRAME_DEPTH} frames deep")));
                }
                if let Some(j) =
                    child.children().find(|c| ["joint", "freejoint", "inertial"].iter().any(|t| c.has_tag_name(*t)))
                {
                    return Err(self.error(at, format!("holds a <{}>, which belongs in a <body>", j.tag_name().name())));
                }
                let class = match child.attribute("childclass") {
                    Some(c) => {
                        defaults.check_class(self, c, &at)?;
                        c
                    }
                    None => class,
                };
                let here = self.frame(child, angles, &at)?;
                for (n, inner, c) in self.framed(child, tag, class, defaults, angles, depth + 1)? {
                    out.push((n, Some(inner.map_or_else(|| here.clone(), |i| compose(&here, &i))), c));
                }
            }
        }
        Ok(out)
    }

    /// A `<joint>` (its class's defaults under its own attributes) or `<freejoint>`.
    fn joint(&self, node: Node, defaults: &Defaults, class: &str, index: usize, body: &str) -> Result<Joint> {
        let name = node.attribute("name").map_or_else(|| format!("joint{index}"), str::to_string);
        let at = format!("{body}, joint `{name}`");
        let zero = || std::array::from_fn(|_| Value::zero());
        if node.has_tag_name("freejoint") {
            if node.attribute("align").is_some_and(|a| a == "true") {
                return Err(self.error(at, "<freejoint align=\"true\"> moves the body's frame; kane reads the default"));
            }
            let (damping, unmodelled) = (Value::zero(), vec![]);
            return Ok(Joint { name, kind: Kind::Free, pos: zero(), axis: zero(), damping, unmodelled });
        }
        let class = node.attribute("class").unwrap_or(class);
        let inherited = defaults.of(self, "joint", class, &at)?;
        let get = |a: &str| node.attribute(a).or_else(|| inherited.get(a).map(String::as_str));
        let kind = match get("type").unwrap_or("hinge") {
            "hinge" => Kind::Hinge,
            "slide" => Kind::Slide,
            "free" => Kind::Free,
            "ball" => Kind::Ball,
            other => return Err(self.error(at, format!("`{other}` is not an MJCF joint type"))),
        };
        let vector = |a: &str, default: &str| self.numbers(get(a).unwrap_or(default), &format!("{at}, {a}"));
        let (pos, axis) = (vector("pos", "0 0 0")?, vector("axis", "0 0 1")?);
        if kind == Kind::Free && pos.iter().any(|p| p.approx != 0.0) {
            return Err(self.error(at, "a free joint's `pos` is not read: give it none"));
        }
        let scalar = |a: &str| self.number(get(a).unwrap_or("0"), &format!("{at}, {a}"));
        if scalar("ref")?.approx != 0.0 {
            return Err(self.error(at, "has a nonzero `ref`: kane's coordinate is zero in the body's frame as written"));
        }
        let mut unmodelled = vec![];
        for a in ["armature", "stiffness", "frictionloss"] {
            if scalar(a)?.approx != 0.0 {
                unmodelled.push((a, get(a).unwrap_or("").to_string()));
            }
        }
        Ok(Joint { name, kind, pos, axis, damping: scalar("damping")?, unmodelled })
    }

    /// A `<geom>` as far as its mass goes (its class's defaults under its own attributes), or
    /// `None` outside the compiler's `inertiagrouprange`.
    fn geom(
        &self,
        node: Node,
        defaults: &Defaults,
        class: &str,
        c: &Compiler,
        index: usize,
        body: &str,
    ) -> Result<Option<Geom>> {
        let name = node.attribute("name").map_or_else(|| format!("geom{index}"), str::to_string);
        let at = format!("{body}, geom `{name}`");
        let inherited = defaults.of(self, "geom", node.attribute("class").unwrap_or(class), &at)?;
        let get = |a: &str| node.attribute(a).or_else(|| inherited.get(a).map(String::as_str));
        let scalar =
            |a: &str, default: &str| self.number(get(a).unwrap_or(default), &format!("{at}, {a}")).map(|v| v.approx);
        let group = scalar("group", "0")?;
        if group < c.groups.0 || group > c.groups.1 {
            return Ok(None);
        }
        if get("shellinertia").is_some_and(|v| v == "true") {
            return Err(self.error(at, "has `shellinertia`: kane computes the inertia of solids only"));
        }
        let size: Vec<f64> = match get("size") {
            Some(t) => t
                .split_whitespace()
                .map(|x| self.number(x, &format!("{at}, size")).map(|v| v.approx))
                .collect::<Result<_>>()?,
            None => vec![],
        };
        if size.iter().any(|x| *x < 0.0) {
            return Err(self.error(at, "has a negative `size`"));
        }
        let kind = get("type").unwrap_or("sphere");
        let (pos, quat, half) = self.placement(node, kind, &c.angles, &at)?;
        let shape = self.shape(kind, &size, half, &at)?;
        let mass = match get("mass") {
            Some(m) => Some(self.number(m, &format!("{at}, mass"))?.approx),
            None => None,
        };
        let density = scalar("density", "1000")?;
        if mass.is_some_and(|m| m < 0.0) || density < 0.0 {
            return Err(self.error(at, "has a negative mass or density"));
        }
        Ok(Some(Geom { name, shape, pos, quat, mass, density }))
    }

    /// A geom's centre and orientation (unit, `w x y z`) in its body's frame: `pos` and its
    /// orientation, or its `fromto` (the middle, the z axis along it) with its half-length.
    fn placement(
        &self,
        node: Node,
        kind: &str,
        angles: &Angles,
        at: &str,
    ) -> Result<([f64; 3], [f64; 4], Option<f64>)> {
        let pos = self.numbers::<3>(node.attribute("pos").unwrap_or("0 0 0"), &format!("{at}, pos"))?;
        let mut quat = [1.0, 0.0, 0.0, 0.0];
        if let Some(q) = self.orientation(node, angles, at)? {
            let q = q.map(|v| v.approx);
            let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            quat = q.map(|x| x / n);
        }
        let Some(fromto) = node.attribute("fromto") else { return Ok((pos.map(|v| v.approx), quat, None)) };
        if !matches!(kind, "capsule" | "cylinder") {
            return Err(self.error(at, format!("a `{kind}` with `fromto` is not read (a capsule's or cylinder's is)")));
        }
        let [a, b, c, d, e, f] = self.numbers::<6>(fromto, &format!("{at}, fromto"))?.map(|v| v.approx);
        let axis = [d - a, e - b, f - c];
        let quat = orientation::z_axis(axis).ok_or_else(|| self.error(at, "its `fromto` has two equal ends"))?;
        let half = axis.iter().map(|x| x * x).sum::<f64>().sqrt() / 2.0;
        Ok(([(a + d) / 2.0, (b + e) / 2.0, (c + f) / 2.0], quat, Some(half)))
    }

    /// A geom's shape from its `type` and `size` (a `fromto`'s half-length instead of the
    /// second number).
    fn shape(&self, kind: &str, size: &[f64], half: Option<f64>, at: &str) -> Result<Shape> {
        let dimension = |k: usize| {
            size.get(k).copied().ok_or_else(|| self.error(at, format!("its `size` has fewer than {} numbers", k + 1)))
        };
        let length = || half.map_or_else(|| dimension(1), Ok);
        Ok(match kind {
            "sphere" => Shape::Sphere(dimension(0)?),
            "capsule" => Shape::Capsule(dimension(0)?, length()?),
            "cylinder" => Shape::Cylinder(dimension(0)?, length()?),
            "box" => Shape::Box([dimension(0)?, dimension(1)?, dimension(2)?]),
            "ellipsoid" => Shape::Ellipsoid([dimension(0)?, dimension(1)?, dimension(2)?]),
            other => Shape::Other(other.to_string()),
        })
    }

    /// A body's frame: `pos`, then its orientation.
    fn frame(&self, node: Node, angles: &Angles, at: &str) -> Result<Origin> {
        let xyz = match node.attribute("pos") {
            Some(p) => self.numbers(p, &format!("{at}, pos"))?,
            None => std::array::from_fn(|_| Value::zero()),
        };
        let origin = Origin { xyz, ..Origin::identity() };
        match self.orientation(node, angles, at)? {
            Some(q) => origin.with_quaternion(q).map_err(|e| self.error(at, e.to_string())),
            None => Ok(origin),
        }
    }

    /// The quaternion (`w x y z`) of an element's orientation attribute, if it has one.
    fn orientation(&self, node: Node, angles: &Angles, at: &str) -> Result<Option<[Value; 4]>> {
        let given: Vec<&str> = ["quat", "axisangle", "euler", "xyaxes", "zaxis"]
            .into_iter()
            .filter(|a| node.attribute(*a).is_some())
            .collect();
        let [kind] = given.as_slice() else {
            return match given.len() {
                0 => Ok(None),
                _ => {
                    Err(self.error(at, format!("has {} orientations ({}): one at most", given.len(), given.join(", "))))
                }
            };
        };
        let text = node.attribute(*kind).expect("given");
        let at = format!("{at}, {kind}");
        if *kind == "quat" {
            return self.numbers::<4>(text, &at).map(Some);
        }
        let f = |v: &[Value]| -> Vec<f64> { v.iter().map(|x| x.approx).collect() };
        let q = match *kind {
            "axisangle" => angles.axis_angle(f(&self.numbers::<4>(text, &at)?).try_into().expect("4")),
            "euler" => Some(angles.euler(f(&self.numbers::<3>(text, &at)?).try_into().expect("3"))),
            "xyaxes" => orientation::xy_axes(f(&self.numbers::<6>(text, &at)?).try_into().expect("6")),
            _ => orientation::z_axis(f(&self.numbers::<3>(text, &at)?).try_into().expect("3")),
        };
        let q = q.ok_or_else(|| self.error(&at, format!("`{text}` has a zero axis")))?;
        q.into_iter().map(|x| Value::of(x, &at)).collect::<Result<Vec<_>>>().map(|v| v.try_into().ok())
    }

    /// `<inertial mass pos [orientation] diaginertia|fullinertia>`: MuJoCo's required
    /// attributes required, `fullinertia`'s order `ixx iyy izz ixy ixz iyz`.
    fn inertial(&self, node: Node, angles: &Angles, body: &str) -> Result<Inertial> {
        let at = format!("{body}, <inertial>");
        let required = |a: &str| node.attribute(a).ok_or_else(|| self.error(&at, format!("has no `{a}` attribute")));
        let mass = self.number(required("mass")?, &format!("{at} mass"))?;
        if mass.approx < 0.0 {
            return Err(self.error(&at, format!("its mass `{}` is negative", mass.approx)));
        }
        let xyz = self.numbers(required("pos")?, &format!("{at} pos"))?;
        let inertia = match (node.attribute("diaginertia"), node.attribute("fullinertia")) {
            (Some(d), None) => {
                let [ixx, iyy, izz] = self.numbers(d, &format!("{at} diaginertia"))?;
                [ixx, Value::zero(), Value::zero(), iyy, Value::zero(), izz]
            }
            (None, Some(f)) => {
                if let Some(kind) =
                    ["quat", "axisangle", "euler", "xyaxes", "zaxis"].iter().find(|a| node.attribute(**a).is_some())
                {
                    return Err(
                        self.error(&at, format!("has both `fullinertia` and `{kind}`: MuJoCo refuses them together"))
                    );
                }
                let [ixx, iyy, izz, ixy, ixz, iyz] = self.numbers(f, &format!("{at} fullinertia"))?;
                [ixx, ixy, ixz, iyy, iyz, izz]
            }
            (None, None) => return Err(self.error(&at, "has neither `diaginertia` nor `fullinertia`")),
            (Some(_), Some(_)) => return Err(self.error(&at, "has both `diaginertia` and `fullinertia`")),
        };
        let origin = Origin { xyz, ..Origin::identity() };
        let origin = match self.orientation(node, angles, &at)? {
            Some(q) => origin.with_quaternion(q).map_err(|e| self.error(&at, e.to_string()))?,
            None => origin,
        };
        Ok(Inertial { origin, mass, inertia })
    }

    /// Exactly `N` numbers separated by white space.
    fn numbers<const N: usize>(&self, text: &str, at: &str) -> Result<[Value; N]> {
        let values = text.split_whitespace().map(|t| self.number(t, at)).collect::<Result<Vec<_>>>()?;
        <[Value; N]>::try_from(values).map_err(|v| self.error(at, format!("`{text}` has {} numbers, not {N}", v.len())))
    }

    fn number(&self, text: &str, at: &str) -> Result<Value> {
        Value::parse(text).map_err(|why| self.error(at, why))
    }
}
