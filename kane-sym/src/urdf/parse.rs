//! The XML of a URDF file read into a [`Description`]: links, joints and their numbers, each
//! number kept as the exact decimal it is written as (and its `f64` for checks), with every
//! problem reported at the element it is found in.

use crate::error::{KaneError, Result};
use crate::tree::{Inertial, JointType as JointKind, Origin as Pose, Value};

#[derive(Clone, Debug)]
pub(crate) struct Link {
    pub(crate) name: String,
    pub(crate) inertial: Option<Inertial>,
}

#[derive(Clone, Debug)]
pub(crate) struct Joint {
    pub(crate) name: String,
    pub(crate) kind: JointKind,
    /// Indices into [`Description::links`].
    pub(crate) parent: usize,
    pub(crate) child: usize,
    pub(crate) origin: Pose,
    pub(crate) axis: [Value; 3],
    /// `<dynamics damping>`, when given.
    pub(crate) damping: Option<Value>,
    /// `<mimic joint>`: the joint this one mimics, when given.
    pub(crate) mimic: Option<String>,
    /// `<dynamics friction>`, when given (not modelled: refused when nonzero and damping is
    /// asked for).
    pub(crate) friction: Option<Value>,
}

/// A robot as the file states it, links and joints in file order.
#[derive(Clone, Debug)]
pub(crate) struct Description {
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
}

/// Where errors are reported: the file's name.
pub(crate) struct Reader<'a> {
    pub(crate) source: &'a str,
}

impl Reader<'_> {
    pub(crate) fn error(&self, at: impl Into<String>, problem: impl Into<String>) -> KaneError {
        KaneError::Urdf { source_name: self.source.into(), at: at.into(), problem: problem.into() }
    }

    /// Parse the whole file.
    pub(crate) fn description(&self, xml: &str) -> Result<Description> {
        if xml.len() as u64 > super::MAX_FILE_BYTES {
            return Err(self.error("the file", format!("is longer than {} MiB", super::MAX_FILE_BYTES >> 20)));
        }
        let doc = roxmltree::Document::parse(xml).map_err(|e| self.error("the XML", e.to_string()))?;
        let robot = doc.root_element();
        if robot.tag_name().name() != "robot" {
            return Err(self.error("the root element", format!("is <{}>, not <robot>", robot.tag_name().name())));
        }
        let name = self.required(robot, "name", "the <robot> element")?.to_string();
        let elements = |tag: &'static str| robot.children().filter(move |c| c.has_tag_name(tag));
        for tag in ["link", "joint"] {
            let n = elements(tag).count();
            if n > super::MAX_LINKS {
                let limit = super::MAX_LINKS;
                return Err(self.error(format!("robot `{name}`"), format!("has {n} <{tag}> elements; at most {limit}")));
            }
        }
        let links = elements("link").map(|l| self.link(l)).collect::<Result<Vec<_>>>()?;
        let by_name = self.unique(links.iter().map(|l| l.name.as_str()), "link")?;
        let joints = elements("joint").map(|j| self.joint(j, &by_name, &links)).collect::<Result<Vec<_>>>()?;
        self.unique(joints.iter().map(|j| j.name.as_str()), "joint")?;
        Ok(Description { name, links, joints })
    }

    /// Each name's index, or the first name declared twice named.
    fn unique<'n>(
        &self,
        names: impl Iterator<Item = &'n str>,
        what: &str,
    ) -> Result<std::collections::HashMap<&'n str, usize>> {
        let mut index = std::collections::HashMap::new();
        for (k, name) in names.enumerate() {
            if index.insert(name, k).is_some() {
                return Err(self.error(format!("{what} `{name}`"), "is declared twice"));
            }
        }
        Ok(index)
    }

    fn required<'n>(&self, node: roxmltree::Node<'n, '_>, attribute: &str, at: &str) -> Result<&'n str> {
        node.attribute(attribute).ok_or_else(|| self.error(at, format!("has no `{attribute}` attribute")))
    }

    fn link(&self, node: roxmltree::Node) -> Result<Link> {
        let name = self.required(node, "name", "a <link>")?.to_string();
        let at = format!("link `{name}`");
        let inertial = match child(node, "inertial") {
            None => None,
            Some(i) => Some(self.inertial(i, &at)?),
        };
        Ok(Link { name, inertial })
    }

    fn inertial(&self, node: roxmltree::Node, at: &str) -> Result<Inertial> {
        let origin = self.pose(child(node, "origin"), &format!("{at}, inertial origin"))?;
        let mass_node = child(node, "mass").ok_or_else(|| self.error(at, "<inertial> has no <mass>"))?;
        let mass = self.number(self.required(mass_node, "value", at)?, &format!("{at}, mass"))?;
        let inertia_node = child(node, "inertia").ok_or_else(|| self.error(at, "<inertial> has no <inertia>"))?;
        let inertia = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
            .map(|a| self.required(inertia_node, a, at).and_then(|v| self.number(v, &format!("{at}, inertia {a}"))));
        let [ixx, ixy, ixz, iyy, iyz, izz] = inertia;
        Ok(Inertial { origin, mass, inertia: [ixx?, ixy?, ixz?, iyy?, iyz?, izz?] })
    }

    fn joint(
        &self,
        node: roxmltree::Node,
        by_name: &std::collections::HashMap<&str, usize>,
        links: &[Link],
    ) -> Result<Joint> {
        let name = self.required(node, "name", "a <joint>")?.to_string();
        let at = format!("joint `{name}`");
        let kind = match self.required(node, "type", &at)? {
            "revolute" | "continuous" => JointKind::Revolute,
            "prismatic" => JointKind::Prismatic,
            "fixed" => JointKind::Fixed,
            other @ ("planar" | "floating") => {
                return Err(self.error(
                    at,
                    format!(
                        "`{other}` joints are not supported inside the tree (revolute, continuous, prismatic \
                         and fixed are); a free-floating base is asked for on the import, not in the file"
                    ),
                ));
            }
            other => return Err(self.error(at, format!("`{other}` is not a URDF joint type"))),
        };
        let link_of = |tag: &str| -> Result<usize> {
            let element = child(node, tag).ok_or_else(|| self.error(&at, format!("has no <{tag}>")))?;
            let link = self.required(element, "link", &format!("{at}, <{tag}>"))?;
            by_name.get(link).copied().ok_or_else(|| {
                self.error(&at, format!("its {tag} link `{link}` is not declared (no <link name=\"{link}\">)"))
            })
        };
        let (parent, child_link) = (link_of("parent")?, link_of("child")?);
        if parent == child_link {
            return Err(self.error(at, format!("joins link `{}` to itself", links[parent].name)));
        }
        let origin = self.pose(child(node, "origin"), &format!("{at}, origin"))?;
        let axis = match child(node, "axis") {
            None => [Value::one(), Value::zero(), Value::zero()],
            Some(a) => self.triple(self.required(a, "xyz", &at)?, &format!("{at}, axis"))?,
        };
        let damping = match child(node, "dynamics").and_then(|d| d.attribute("damping")) {
            None => None,
            Some(d) => Some(self.number(d, &format!("{at}, damping"))?),
        };
        let mimic = match child(node, "mimic") {
            None => None,
            Some(m) => Some(self.required(m, "joint", &format!("{at}, <mimic>"))?.to_string()),
        };
        let friction = match child(node, "dynamics").and_then(|d| d.attribute("friction")) {
            None => None,
            Some(f) => Some(self.number(f, &format!("{at}, friction"))?),
        };
        Ok(Joint { name, kind, parent, child: child_link, origin, axis, damping, mimic, friction })
    }

    fn pose(&self, node: Option<roxmltree::Node>, at: &str) -> Result<Pose> {
        let mut pose = Pose::identity();
        if let Some(n) = node {
            if let Some(xyz) = n.attribute("xyz") {
                pose.xyz = self.triple(xyz, &format!("{at} xyz"))?;
            }
            if let Some(rpy) = n.attribute("rpy") {
                pose.rpy = self.triple(rpy, &format!("{at} rpy"))?;
            }
        }
        Ok(pose)
    }

    fn triple(&self, text: &str, at: &str) -> Result<[Value; 3]> {
        let values = text.split_whitespace().map(|t| self.number(t, at)).collect::<Result<Vec<_>>>()?;
        <[Value; 3]>::try_from(values).map_err(|v| self.error(at, format!("`{text}` has {} numbers, not 3", v.len())))
    }

    fn number(&self, text: &str, at: &str) -> Result<Value> {
        Value::parse(text).map_err(|why| self.error(at, why))
    }
}

fn child<'a, 'i>(node: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(tag))
}
