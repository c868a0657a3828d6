//! Outputs written as a short program, the way the paper writes its examples: every quantity
//! that is used more than once (an intermediate of the closed form, an output another output
//! builds on, a repeated subexpression) is defined on its own line and used by name after.

use super::formula::{Printer, ops, own_ops};
use super::style::{Label, Style};
use crate::ir::{Graph, Node, NodeId};
use std::collections::{HashMap, HashSet};

/// Printed lines longer than this are written by their first levels instead.
pub(crate) const LINE_MAX: usize = 400;
/// How many levels a first-levels form shows.
const FIRST_LEVELS: usize = 3;

/// A titled group of outputs (the kinematic equations, `u'`, ...).
pub(crate) struct Section {
    pub(crate) title: String,
    pub(crate) outputs: Vec<(Label, NodeId)>,
}

/// One printed line: `label = formula of node`.
pub(crate) struct Line {
    pub(crate) label: Label,
    pub(crate) node: NodeId,
    /// Defines a named quantity (printed from its structure), rather than an output written in
    /// terms of names.
    pub(crate) definition: bool,
    /// Is one of the section's outputs (not only a quantity they use).
    pub(crate) output: bool,
}

/// The sections as lines, with the names their formulas use.
pub(crate) struct Program<'g> {
    pub(crate) graph: &'g Graph,
    names: HashMap<NodeId, Label>,
    pub(crate) sections: Vec<(String, Vec<Line>)>,
}

impl<'g> Program<'g> {
    /// Plan the program of `sections`, naming the given `intermediates` that they reach.
    pub(crate) fn new(graph: &'g Graph, intermediates: &[(String, NodeId)], sections: Vec<Section>) -> Self {
        let roots: Vec<NodeId> = sections.iter().flat_map(|s| s.outputs.iter().map(|o| o.1)).collect();
        let uses = uses(graph, &roots);
        let mut taken: HashSet<String> = graph.var_names().collect();
        for s in &sections {
            for (l, _) in &s.outputs {
                if let Label::Name(n) = l {
                    taken.insert(n.clone());
                }
            }
        }
        let mut names: HashMap<NodeId, Label> = HashMap::new();
        for (label, id) in intermediates {
            if uses.contains_key(id) && !names.contains_key(id) {
                let mut n = label.clone();
                while taken.contains(&n) && !is_output_named(&sections, &n, *id) {
                    n.push('_');
                }
                taken.insert(n.clone());
                names.insert(*id, Label::Name(n));
            }
        }
        // Outputs other formulas use are referred to by their own label.
        for s in &sections {
            for (label, id) in &s.outputs {
                if uses[id] > 1 && !graph.children(*id).is_empty() {
                    names.entry(*id).or_insert_with(|| label.clone());
                }
            }
        }
        // Repeated subexpressions of two operations or more, numbered as they first appear.
        let mut order = Vec::new();
        let mut seen = HashSet::new();
        for r in &roots {
            post_order(graph, *r, &mut seen, &mut order);
        }
        let denominators = denominators(graph, &order);
        let (mut ks, mut kd) = (0, 0);
        // Operations of each node as a tree down to the names (children come first).
        let mut size: HashMap<NodeId, usize> = HashMap::new();
        for id in order {
            let below: usize = graph
                .children(id)
                .iter()
                .filter(|c| !names.contains_key(c))
                .map(|c| size.get(c).copied().unwrap_or(0))
                .fold(0, usize::saturating_add);
            size.insert(id, own_ops(graph.node(id)).saturating_add(below));
            if uses[&id] > 1 && !names.contains_key(&id) && worth_a_name(graph.node(id), size[&id]) {
                let (prefix, k) = if denominators.contains(&id) { ("d", &mut kd) } else { ("s", &mut ks) };
                let n = loop {
                    *k += 1;
                    let n = format!("{prefix}_{k}");
                    if !taken.contains(&n) {
                        break n;
                    }
                };
                taken.insert(n.clone());
                names.insert(id, Label::Name(n));
            }
        }
        let mut p = Program { graph, names, sections: vec![] };
        let mut printed = HashSet::new();
        for s in sections {
            let mut lines = Vec::new();
            for (label, id) in s.outputs {
                let was_printed = printed.contains(&id);
                p.define_names_in(id, &mut printed, &mut lines);
                if p.names.get(&id) != Some(&label) {
                    lines.push(Line { label, node: id, definition: false, output: true });
                } else if was_printed {
                    lines.push(Line { label, node: id, definition: true, output: true });
                } else if let Some(last) = lines.last_mut() {
                    last.output = true;
                }
            }
            p.sections.push((s.title, lines));
        }
        p
    }

    /// Lines for the named quantities `id` uses (and `id` itself when named) not printed yet,
    /// each after the names it uses.
    fn define_names_in(&self, id: NodeId, printed: &mut HashSet<NodeId>, lines: &mut Vec<Line>) {
        if printed.contains(&id) {
            return;
        }
        let mut stack = vec![id];
        let mut inside = Vec::new();
        let mut seen = HashSet::new();
        // The named nodes directly under `id`, in print order.
        while let Some(x) = stack.pop() {
            if !seen.insert(x) {
                continue;
            }
            if x != id && self.names.contains_key(&x) {
                inside.push(x);
                continue;
            }
            stack.extend(self.graph.children(x).into_iter().rev());
        }
        for x in inside {
            self.define_names_in(x, printed, lines);
        }
        if let Some(label) = self.names.get(&id)
            && printed.insert(id)
        {
            lines.push(Line { label: label.clone(), node: id, definition: true, output: false });
        }
    }

    /// The formula of `line`, and whether it is only its first levels (when the whole, written
    /// as plain text, would pass [`LINE_MAX`]: both styles elide the same lines).
    pub(crate) fn formula(&self, line: &Line, style: Style) -> (String, bool) {
        let print = |style, depth, budget| {
            let p = Printer { graph: self.graph, names: &self.names, style, depth };
            if line.definition { p.body(line.node, budget) } else { p.child_formula(line.node, budget) }
        };
        // The budget bounds the work on a DAG whose tree form is huge; the length decides.
        match print(Style::Plain, None, 8 * LINE_MAX).filter(|s| s.len() <= LINE_MAX) {
            Some(plain) if style == Style::Plain => (plain, false),
            Some(_) => (print(style, None, usize::MAX).unwrap_or_default(), false),
            None => (print(style, Some(FIRST_LEVELS), usize::MAX).unwrap_or_default(), true),
        }
    }

    /// The operations of a line's own formula (not counting the names it uses).
    pub(crate) fn ops(&self, line: &Line) -> usize {
        if line.definition || !self.names.contains_key(&line.node) {
            ops(self.graph, line.node, &self.names)
        } else {
            0
        }
    }

    /// Whether the program is too long to read whole (more than [`LARGE`] lines): then
    /// printed forms show its structure.
    pub(crate) fn large(&self) -> bool {
        self.sections.iter().map(|s| s.1.len()).sum::<usize>() > LARGE
    }

    /// How many named quantities the program defines.
    pub(crate) fn n_names(&self) -> usize {
        self.names.len()
    }
}

/// Programs of more lines than this are printed by their structure.
pub(crate) const LARGE: usize = 100;

/// A generated function's docs list at most this many lines of closed forms.
pub(crate) const DOC_LINES: usize = 40;

/// The first levels of `id`, without names (for docs too short for the whole program).
pub(crate) fn first_levels(graph: &Graph, id: NodeId) -> String {
    let names = HashMap::new();
    let p = Printer { graph, names: &names, style: Style::Plain, depth: Some(FIRST_LEVELS) };
    p.body(id, usize::MAX).unwrap_or_default()
}

/// Whether a repeated subexpression of `ops` operations reads better named: a sum of two or
/// more (sums are what make a formula long and parenthesized), anything else of four or more
/// (short products and calls such as `m*g` or `sin(q)` read best in place).
fn worth_a_name(node: &Node, ops: usize) -> bool {
    match node {
        Node::Add(_) => ops >= 2,
        Node::Scale(..) => false,
        _ => ops >= 4,
    }
}

/// The divisors among `nodes` and their factors: named, they are `d_1, d_2, ...` (the paper's
/// `d`), the rest `s_1, s_2, ...`.
fn denominators(graph: &Graph, nodes: &[NodeId]) -> HashSet<NodeId> {
    let mut out = HashSet::new();
    for id in nodes {
        if let Node::Div(_, b) = graph.node(*id) {
            out.insert(*b);
            if let Node::Mul(xs) = graph.node(*b) {
                out.extend(xs.iter().copied());
            }
        }
    }
    out
}

/// Whether output `n` of `sections` is the node `id` itself (then it may keep its name).
fn is_output_named(sections: &[Section], n: &str, id: NodeId) -> bool {
    sections.iter().flat_map(|s| &s.outputs).any(|(l, x)| *x == id && *l == Label::Name(n.into()))
}

/// For every node reachable from `roots`: its parents among them, plus one per root it is.
fn uses(graph: &Graph, roots: &[NodeId]) -> HashMap<NodeId, usize> {
    let mut uses: HashMap<NodeId, usize> = HashMap::new();
    let mut stack = Vec::new();
    for r in roots {
        *uses.entry(*r).or_default() += 1;
        stack.push(*r);
    }
    let mut seen = HashSet::new();
    while let Some(x) = stack.pop() {
        if !seen.insert(x) {
            continue;
        }
        for c in graph.children(x) {
            *uses.entry(c).or_default() += 1;
            stack.push(c);
        }
    }
    uses
}

fn post_order(graph: &Graph, id: NodeId, seen: &mut HashSet<NodeId>, out: &mut Vec<NodeId>) {
    let mut stack = vec![(id, false)];
    while let Some((x, children_done)) = stack.pop() {
        if children_done {
            out.push(x);
            continue;
        }
        if !seen.insert(x) {
            continue;
        }
        stack.push((x, true));
        stack.extend(graph.children(x).into_iter().rev().filter(|c| !seen.contains(c)).map(|c| (c, false)));
    }
}
