//! One node of the graph as a formula for people: plain text (`^` for powers, exact rationals)
//! or LaTeX, with named nodes written by name and, on request, only the first levels.

use super::style::{Label, Style};
use crate::ir::{Graph, Node, NodeId, VarKind};
use crate::rational::Rational;
use std::collections::HashMap;

/// Binding strength of a printed form: sums 1, products and quotients 2, negations 3, atoms 4.
type Prec = u8;

/// Prints nodes of one graph in one style, writing the nodes of `names` by name.
pub(crate) struct Printer<'a> {
    pub(crate) graph: &'a Graph,
    pub(crate) names: &'a HashMap<NodeId, Label>,
    pub(crate) style: Style,
    /// Below this depth a compound node is written as its operation count (`[12 ops]`).
    pub(crate) depth: Option<usize>,
}

/// At most this many terms of a sum are written in a first-levels form.
const FIRST_TERMS: usize = 6;

impl Printer<'_> {
    /// The definition of `id` (its own structure even when it is named), or `None` past
    /// `budget` characters.
    pub(crate) fn body(&self, id: NodeId, budget: usize) -> Option<String> {
        let mut b = budget.min(isize::MAX as usize) as isize;
        self.node(id, 0, &mut b).map(|(s, _)| s)
    }

    /// `id` by name when it has one, else as [`Printer::body`].
    pub(crate) fn child_formula(&self, id: NodeId, budget: usize) -> Option<String> {
        let mut b = budget.min(isize::MAX as usize) as isize;
        self.child(id, 0, &mut b).map(|(s, _)| s)
    }

    /// `id` by name when it has one, else its structure.
    fn child(&self, id: NodeId, depth: usize, budget: &mut isize) -> Option<(String, Prec)> {
        if let Some(n) = self.names.get(&id) {
            return Some((self.style.label(n), 4));
        }
        if self.depth.is_some_and(|d| depth > d) && !self.graph.children(id).is_empty() {
            return Some((self.style.elided(ops(self.graph, id, self.names)), 4));
        }
        self.node(id, depth, budget)
    }

    fn node(&self, id: NodeId, depth: usize, budget: &mut isize) -> Option<(String, Prec)> {
        if *budget < 0 {
            return None;
        }
        let st = self.style;
        let d = depth + 1;
        let out = match self.graph.node(id) {
            Node::Num(r) => st.number(*r),
            Node::Float(bits) => (format!("{:?}", f64::from_bits(*bits)), 4),
            Node::Var(v) => {
                let name = self.graph.var_name(*v);
                match v.kind {
                    VarKind::Acceleration => (st.rate(name.strip_suffix("_dot").unwrap_or(&name)), 4),
                    _ => (st.name(&name), 4),
                }
            }
            Node::Add(xs) => self.sum(xs, false, d, budget)?,
            Node::Mul(xs) => {
                // Equal factors are adjacent (canonical order): runs print as powers.
                let mut parts = Vec::new();
                let mut i = 0;
                while i < xs.len() {
                    let run = xs[i..].iter().take_while(|x| **x == xs[i]).count();
                    let f = self.child(xs[i], d, budget)?;
                    parts.push(if run > 1 {
                        st.power(&wrap(f, 4), &run.to_string())
                    } else {
                        let min = if f.0.starts_with('-') { 4 } else { 2 };
                        wrap(f, min)
                    });
                    i += run;
                }
                let prec = if parts.len() == 1 { 4 } else { 2 };
                (parts.join(st.times()), prec)
            }
            // `-(a + b)` as `-a - b`.
            Node::Scale(c, x) if *c == Rational::integer(-1) && matches!(self.graph.node(*x), Node::Add(_)) => {
                let Node::Add(xs) = self.graph.node(*x) else { unreachable!() };
                self.sum(xs, true, d, budget)?
            }
            Node::Scale(c, x) => {
                let body = self.scaled(c.abs(), *x, d, budget)?;
                // A product needs no parentheses after a minus sign (`-a*b`), a sum does.
                if c.is_negative() { (format!("-{}", wrap(body, 2)), 3) } else { body }
            }
            Node::Div(a, b) => {
                let (a, b) = (self.child(*a, d, budget)?, self.child(*b, d, budget)?);
                st.quotient(a, b)
            }
            Node::PowRational(x, e) => {
                let b = self.child(*x, d, budget)?;
                (st.power(&wrap(b, 4), &st.number(*e).0), 4)
            }
            Node::Call(f, x) => (st.call(f.name(), &self.child(*x, d, budget)?.0), 4),
        };
        *budget -= out.0.len() as isize;
        if *budget < 0 { None } else { Some(out) }
    }

    /// The terms `xs` added, or subtracted when `negate`.
    fn sum(&self, xs: &[NodeId], negate: bool, d: usize, budget: &mut isize) -> Option<(String, Prec)> {
        let shown = if self.depth.is_some() && xs.len() > FIRST_TERMS { FIRST_TERMS - 1 } else { xs.len() };
        let mut s = String::new();
        for (k, x) in xs[..shown].iter().enumerate() {
            let (neg, body) = match self.graph.node(*x) {
                Node::Scale(c, y) if c.is_negative() && !self.names.contains_key(x) => {
                    (true, self.scaled(c.abs(), *y, d, budget)?)
                }
                Node::Num(r) if r.is_negative() => (true, self.style.number(r.abs())),
                // `a - b/c` rather than `a + -b/c`.
                Node::Div(a, b) if !self.names.contains_key(x) && !self.names.contains_key(a) => {
                    match self.graph.node(*a) {
                        Node::Scale(c, y) if c.is_negative() => {
                            let num = self.scaled(c.abs(), *y, d + 1, budget)?;
                            (true, self.style.quotient(num, self.child(*b, d + 1, budget)?))
                        }
                        _ => (false, self.child(*x, d, budget)?),
                    }
                }
                _ => (false, self.child(*x, d, budget)?),
            };
            s.push_str(match (k, neg != negate) {
                (0, false) => "",
                (0, true) => "-",
                (_, false) => " + ",
                (_, true) => " - ",
            });
            s.push_str(&wrap(body, 2));
        }
        if shown < xs.len() {
            let rest: usize = xs[shown..].iter().map(|x| ops(self.graph, *x, self.names) + 1).sum();
            let sign = if negate { '-' } else { '+' };
            s.push_str(&format!(" {sign} {}", self.style.more_terms(xs.len() - shown, rest)));
        }
        Some((s, 1))
    }

    fn scaled(&self, c: Rational, x: NodeId, d: usize, budget: &mut isize) -> Option<(String, Prec)> {
        let body = self.child(x, d, budget)?;
        if c == Rational::integer(1) {
            return Some(body);
        }
        Some(self.style.scaled(c, body))
    }
}

/// `s`, parenthesized when it binds more loosely than `min`.
pub(crate) fn wrap((s, p): (String, Prec), min: Prec) -> String {
    if p < min { format!("({s})") } else { s }
}

/// The arithmetic operations of `id` counted once per distinct node, not entering named nodes:
/// a sum or product of `k` operands is `k - 1`, a quotient, multiple, root or call one.
///
/// A doc's first levels ask this of every node they elide, each a walk of all below it: on a
/// robot's derivatives, thousands of walks of a hundred thousand nodes. So the walk marks
/// nodes in a buffer kept for the thread (a node is seen when its mark is this walk's number)
/// instead of a hash set it fills and frees each time, and pushes children without a `Vec`
/// per node.
pub(crate) fn ops<T>(graph: &Graph, id: NodeId, names: &HashMap<NodeId, T>) -> usize {
    if names.is_empty()
        && let Some(n) = MEMO.with(|m| m.borrow().as_ref().and_then(|m| m.get(&id).copied()))
    {
        return n;
    }
    let n = walk(graph, id, names);
    if names.is_empty() {
        MEMO.with(|m| m.borrow_mut().as_mut().map(|m| m.insert(id, n)));
    }
    n
}

thread_local! {
    /// [`ops`] without names, by node, while [`remembering_ops`] runs.
    static MEMO: std::cell::RefCell<Option<HashMap<NodeId, usize>>> = const { std::cell::RefCell::new(None) };
}

/// Run `f` with [`ops`] remembering its counts without names, by node: for many formulas of
/// one graph that does not change meanwhile (a doc's first levels of every output, whose
/// elided parts recur from one output to the next).
pub(crate) fn remembering_ops<R>(f: impl FnOnce() -> R) -> R {
    struct Forget;
    impl Drop for Forget {
        fn drop(&mut self) {
            MEMO.with(|m| *m.borrow_mut() = None);
        }
    }
    MEMO.with(|m| *m.borrow_mut() = Some(HashMap::new()));
    let _forget = Forget;
    f()
}

/// [`ops`]'s walk.
fn walk<T>(graph: &Graph, id: NodeId, names: &HashMap<NodeId, T>) -> usize {
    thread_local! {
        /// Each node's mark and the last walk's number.
        static SEEN: std::cell::RefCell<(Vec<u32>, u32)> = const { std::cell::RefCell::new((Vec::new(), 0)) };
    }
    SEEN.with(|cell| {
        let (marks, walk) = &mut *cell.borrow_mut();
        if *walk == u32::MAX || marks.len() < graph.nodes().len() {
            *marks = vec![0; graph.nodes().len()];
            *walk = 0;
        }
        *walk += 1;
        let mut stack = vec![id];
        let mut n = 0;
        while let Some(x) = stack.pop() {
            if std::mem::replace(&mut marks[x.index()], *walk) == *walk || (x != id && names.contains_key(&x)) {
                continue;
            }
            let node = graph.node(x);
            n += own_ops(node);
            match node {
                Node::Num(_) | Node::Float(_) | Node::Var(_) => {}
                Node::Add(xs) | Node::Mul(xs) => stack.extend_from_slice(xs),
                Node::Scale(_, y) | Node::PowRational(y, _) | Node::Call(_, y) => stack.push(*y),
                Node::Div(a, b) => stack.extend([*a, *b]),
            }
        }
        n
    })
}

/// The operations of one node, its children aside.
pub(crate) fn own_ops(node: &Node) -> usize {
    match node {
        Node::Num(_) | Node::Float(_) | Node::Var(_) => 0,
        Node::Add(xs) | Node::Mul(xs) => xs.len() - 1,
        Node::Scale(c, _) => usize::from(*c != Rational::integer(-1)),
        Node::Div(..) | Node::PowRational(..) | Node::Call(..) => 1,
    }
}

/// Printing a node as a formula for people (exact rationals, `^` for powers).
impl Graph {
    /// The node as a formula, or `None` when the tree form would exceed `max_len` characters
    /// (a DAG with much sharing can be exponentially larger as a tree).
    pub fn formula(&self, id: NodeId, max_len: usize) -> Option<String> {
        let names = HashMap::new();
        Printer { graph: self, names: &names, style: Style::Plain, depth: None }.body(id, max_len)
    }
}
