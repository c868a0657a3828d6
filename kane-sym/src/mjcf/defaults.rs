//! MJCF's `<default>` classes as far as the dynamics read them: each class's `<joint>` and
//! `<geom>` attributes, a nested class inheriting its parent's and overriding them, and which class
//! an element takes (its own `class`, else the nearest enclosing body's `childclass`, else
//! `main`, the top-level `<default>`).

use super::parse::Reader;
use crate::error::Result;
use roxmltree::Node;
use std::collections::HashMap;

/// The attributes of a `<joint>` default, by name.
type Attributes = HashMap<String, String>;

/// The elements whose defaults are read.
const ELEMENTS: [&str; 2] = ["joint", "geom"];

/// Every class's resolved defaults, by element.
#[derive(Debug, Default)]
pub(crate) struct Defaults {
    classes: HashMap<String, [Attributes; 2]>,
}

impl Defaults {
    /// The classes of the model's `<default>` elements (children of `<mujoco>`).
    pub(crate) fn read(reader: &Reader, mujoco: Node) -> Result<Defaults> {
        let mut defaults = Defaults::default();
        defaults.classes.insert("main".into(), Default::default());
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
                Some(p) => defaults.classes[p].clone(),
                None => defaults.classes.get(&name).cloned().unwrap_or_default(),
            };
            if parent.is_some() && defaults.classes.contains_key(&name) {
                return Err(reader.error(format!("<default class=\"{name}\">"), "is declared twice"));
            }
            for (tag, own) in ELEMENTS.iter().zip(attributes.iter_mut()) {
                for element in node.children().filter(|c| c.has_tag_name(*tag)) {
                    own.extend(element.attributes().map(|a| (a.name().to_string(), a.value().to_string())));
                }
            }
            defaults.classes.insert(name.clone(), attributes);
            stack.extend(node.children().filter(|c| c.has_tag_name("default")).map(|d| (d, Some(name.clone()))));
        }
        Ok(defaults)
    }

    /// The defaults of class `class` for `element` (`joint` or `geom`), or the error naming
    /// the class at `at`.
    pub(crate) fn of(&self, reader: &Reader, element: &str, class: &str, at: &str) -> Result<&Attributes> {
        let k = ELEMENTS.iter().position(|e| *e == element).expect("an element with defaults");
        self.classes.get(class).map(|c| &c[k]).ok_or_else(|| {
            reader.error(at, format!("its class `{class}` is not declared (no <default class=\"{class}\">)"))
        })
    }

    /// Check that a body's `childclass` names a class.
    pub(crate) fn check_class(&self, reader: &Reader, class: &str, at: &str) -> Result<()> {
        self.of(reader, "joint", class, at).map(|_| ())
    }
}
