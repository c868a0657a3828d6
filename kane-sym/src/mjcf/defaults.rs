//! MJCF's `<default>` classes as far as the dynamics read them: each class's `<joint>`
//! attributes, a nested class inheriting its parent's and overriding them, and which class
//! an element takes (its own `class`, else the nearest enclosing body's `childclass`, else
//! `main`, the top-level `<default>`).

use super::parse::Reader;
use crate::error::Result;
use roxmltree::Node;
use std::collections::HashMap;

/// The attributes of a `<joint>` default, by name.
type Attributes = HashMap<String, String>;

/// Every class's resolved `<joint>` defaults.
#[derive(Debug, Default)]
pub(crate) struct Defaults {
    joint: HashMap<String, Attributes>,
}

impl Defaults {
    /// The classes of the model's `<default>` elements (children of `<mujoco>`).
    pub(crate) fn read(reader: &Reader, mujoco: Node) -> Result<Defaults> {
        let mut defaults = Defaults::default();
        defaults.joint.insert("main".into(), Attributes::new());
        let mut stack: Vec<(Node, Option<String>)> =
            mujoco.children().filter(|c| c.has_tag_name("default")).map(|d| (d, None)).collect();
        while let Some((node, parent)) = stack.pop() {
            let name = match (node.attribute("class"), &parent) {
                (Some(c), _) => c.to_string(),
                (None, None) => "main".to_string(),
                (None, Some(p)) => {
                    return Err(reader.error(format!("a <default> in class `{p}`"), "has no `class` attribute"));
                }
            };
            let mut attributes = match &parent {
                Some(p) => defaults.joint[p].clone(),
                None => defaults.joint.get(&name).cloned().unwrap_or_default(),
            };
            if parent.is_some() && defaults.joint.contains_key(&name) {
                return Err(reader.error(format!("<default class=\"{name}\">"), "is declared twice"));
            }
            for joint in node.children().filter(|c| c.has_tag_name("joint")) {
                for a in joint.attributes() {
                    attributes.insert(a.name().to_string(), a.value().to_string());
                }
            }
            defaults.joint.insert(name.clone(), attributes);
            stack.extend(node.children().filter(|c| c.has_tag_name("default")).map(|d| (d, Some(name.clone()))));
        }
        Ok(defaults)
    }

    /// The `<joint>` defaults of class `class`, or the error naming it at `at`.
    pub(crate) fn joint(&self, reader: &Reader, class: &str, at: &str) -> Result<&Attributes> {
        self.joint.get(class).ok_or_else(|| {
            reader.error(at, format!("its class `{class}` is not declared (no <default class=\"{class}\">)"))
        })
    }

    /// Check that a body's `childclass` names a class.
    pub(crate) fn check_class(&self, reader: &Reader, class: &str, at: &str) -> Result<()> {
        self.joint(reader, class, at).map(|_| ())
    }
}
