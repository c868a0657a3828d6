//! Printing graph nodes as Rust expressions, with common subexpressions bound once.
//!
//! A function's outputs are the roots; every node they reach that is used more than once
//! (and is not a bare variable or constant) becomes a `let` binding, in topological order.
//! Everything else is printed inline, with only the parentheses precedence requires. The
//! expressions are `syn` trees (built by [`ast`](super::ast)), ready for `prettyplease`.

use super::ast::{self, Op};
use super::counts::OpCounts;
use super::{Config, EmitError, MathBackend};
use crate::ir::{Func, Graph, Node, NodeId, Var};
use crate::rational::{Precision, Rational};
use std::collections::HashMap;
use syn::{Expr, Stmt};

/// A function body: `let` bindings, then one expression per root.
pub(crate) struct Body {
    /// The temporaries, in order: `let k3 = ...;` (or `let (k4, k5) = sincos(..);`), or
    /// `kk[3] = ...;` when they live in an array (and are not computed by parts).
    pub lets: Vec<Stmt>,
    /// The temporaries live in one array (`kk[i]`): bodies with more than [`MAX_LETS`]
    /// temporaries, whose thousands of nested `let` scopes would overflow the compiler's
    /// stack. Past [`MAX_IN_ONE`], whose one function the compiler's optimizer takes minutes
    /// over (it takes time faster than linear in a function's length), the body is computed
    /// by parts ([`super::function`]): `lets` are `let` bindings, with the temporaries each
    /// defines and reads (by number; `reads` has one entry more, the roots'), and the roots
    /// read theirs from the array.
    pub array: bool,
    /// Computed by parts (more than [`MAX_IN_ONE`] temporaries), laid out so; otherwise a
    /// large body's temporaries are assigned in the array (`kk[3] = ..;`) in one function.
    pub layout: Option<super::parts::Layout>,
    pub defines: Vec<Vec<usize>>,
    pub reads: Vec<Vec<usize>>,
    /// Number of temporaries (a `sincos` pair binds two in one `let`).
    pub n_temps: usize,
    pub roots: Vec<Expr>,
    pub counts: OpCounts,
    pub vars: Vec<Var>,
}

/// The most temporaries bound with `let` in one function.
pub(crate) const MAX_LETS: usize = 2000;

/// The most temporaries of a body computed in one function: past it, by parts. Parts cost
/// run time (the temporaries a part passes on go through memory, and the optimizer no
/// longer sees the whole: the panda's derivatives, 3,200 and 3,800 temporaries, ran 34-40 %
/// slower by parts) and save compile time (the same took 3-4 s instead of 10-14 s): a body
/// this large compiles in minutes in one function (BENCHMARKS.md, "Module compile times").
pub(crate) const MAX_IN_ONE: usize = 5000;

/// The array that holds the temporaries of a large body.
pub(crate) const TEMP_ARRAY: &str = "_kk";

/// The deepest expression printed inline before a temporary is introduced.
const MAX_INLINE_DEPTH: usize = 24;

/// The longest chain of `+` printed without grouping parentheses.
const MAX_CHAIN: usize = 16;

const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const UNARY: u8 = 3;
const ATOM: u8 = 4;

struct Printer<'a> {
    graph: &'a Graph,
    cfg: &'a Config,
    idents: &'a HashMap<Var, String>,
    temps: HashMap<NodeId, Expr>,
    /// Each temporary's number, and the numbers the expression being printed reads.
    numbers: HashMap<NodeId, usize>,
    read: Vec<usize>,
    counts: OpCounts,
}

/// Schedule and print the expressions for `roots`; `prefix` names the temporaries.
pub(crate) fn body(
    graph: &Graph,
    roots: &[NodeId],
    cfg: &Config,
    idents: &HashMap<Var, String>,
    prefix: &str,
) -> Result<Body, EmitError> {
    // Factor pairs shared by several products are multiplied once (`products.rs`).
    let (shared, roots) = crate::products::share_products(graph, roots);
    let (graph, roots) = (&shared, &roots[..]);
    let (uses, reached) = reach(graph, roots);
    let partner = sincos_partners(graph, &reached);
    let bound = to_bind(graph, &post_order(graph, roots), &uses, &reached, &partner);
    let mut p = Printer {
        graph,
        cfg,
        idents,
        temps: HashMap::new(),
        numbers: HashMap::new(),
        read: vec![],
        counts: OpCounts::default(),
    };
    let (mut lets, mut defines, mut reads) = (Vec::new(), Vec::new(), Vec::new());
    let (array, parts) = (bound.len() > MAX_LETS, bound.len() > MAX_IN_ONE);
    let mut n_temps = 0;
    let mut fresh = || {
        n_temps += 1;
        n_temps - 1
    };
    // Temporary `i`: `k3` (named by `prefix`), or `kk[3]` in the array (in a body computed
    // by parts, only in its roots).
    let name = |i: usize| format!("{prefix}{i}");
    let in_array = array && !parts;
    let temp = |i: usize| if in_array { ast::index(ast::ident(TEMP_ARRAY), i) } else { ast::ident(&name(i)) };
    // `let k3 = value;` / `let (k4, k5) = value;`, or `kk[3] = value;` / `(kk[4], kk[5]) = value;`.
    let bind = |temps: &[usize], value: Expr| -> Stmt {
        if in_array {
            let mut targets: Vec<Expr> = temps.iter().map(|&i| temp(i)).collect();
            let target = if targets.len() == 1 { targets.remove(0) } else { ast::tuple(targets) };
            ast::assign_stmt(target, value)
        } else {
            let names: Vec<String> = temps.iter().map(|&i| name(i)).collect();
            ast::let_stmt(&names.iter().map(String::as_str).collect::<Vec<_>>(), value)
        }
    };
    for id in bound {
        if p.temps.contains_key(&id) {
            continue; // bound with its sincos partner
        }
        p.read.clear();
        let (value, temps) = if let Some(&other) = partner.get(&id) {
            let (sin, cos) = if matches!(graph.node(id), Node::Call(Func::Sin, _)) { (id, other) } else { (other, id) };
            let Node::Call(_, x) = *graph.node(sin) else { unreachable!("partners are calls") };
            let x = p.expr(x)?.0;
            *p.counts.calls.entry("sincos").or_default() += 1;
            let (s, c) = (fresh(), fresh());
            (ast::call(p.sincos_path(), vec![x]), vec![(sin, s), (cos, c)])
        } else {
            (p.print_node(id)?.0, vec![(id, fresh())])
        };
        for &(node, t) in &temps {
            p.temps.insert(node, temp(t));
            p.numbers.insert(node, t);
        }
        let numbers: Vec<usize> = temps.iter().map(|&(_, t)| t).collect();
        lets.push(bind(&numbers, value));
        if parts {
            defines.push(numbers);
            reads.push(std::mem::take(&mut p.read));
        }
    }
    // By parts, the roots read what they use from the array, each temporary at its slot: a
    // first printing of the roots (its counts dropped) finds what they read.
    let layout = if parts {
        let counted = p.counts.clone();
        p.read.clear();
        for r in roots {
            p.expr(*r)?;
        }
        reads.push(std::mem::take(&mut p.read));
        p.counts = counted;
        let layout = super::parts::layout(n_temps, &defines, &reads);
        for (node, &t) in &p.numbers {
            if let Some(slot) = layout.slot[t] {
                p.temps.insert(*node, ast::index(ast::ident(TEMP_ARRAY), slot));
            }
        }
        Some(layout)
    } else {
        None
    };
    let mut out = Vec::new();
    for r in roots {
        out.push(p.expr(*r)?.0);
    }
    let vars = graph.vars_used(roots);
    Ok(Body { lets, array, layout, defines, reads, n_temps, roots: out, counts: p.counts, vars })
}

/// How often each node is used over the sub-DAG the roots reach (a root counts once), and
/// whether it is reached.
fn reach(graph: &Graph, roots: &[NodeId]) -> (Vec<usize>, Vec<bool>) {
    let mut uses = vec![0usize; graph.nodes().len()];
    let mut reached = vec![false; graph.nodes().len()];
    let mut stack: Vec<NodeId> = roots.to_vec();
    for r in roots {
        uses[r.index()] += 1;
    }
    while let Some(id) = stack.pop() {
        if std::mem::replace(&mut reached[id.index()], true) {
            continue;
        }
        for c in graph.children(id) {
            uses[c.index()] += 1;
            stack.push(c);
        }
    }
    (uses, reached)
}

/// The nodes in a post-order walk from the roots over the canonically ordered children: an
/// order fixed by the expressions alone (node ids follow creation order, which follows
/// Symbolica's term order, which can depend on what the process derived before).
fn post_order(graph: &Graph, roots: &[NodeId]) -> Vec<NodeId> {
    let mut order = Vec::new();
    let mut seen = vec![false; graph.nodes().len()];
    for r in roots {
        let mut stack = vec![(*r, false)];
        while let Some((id, finished)) = stack.pop() {
            if finished {
                order.push(id);
                continue;
            }
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            stack.push((id, true));
            for c in graph.children(id).iter().rev() {
                if !seen[c.index()] {
                    stack.push((*c, false));
                }
            }
        }
    }
    order
}

/// The sine and the cosine of one argument, each mapped to the other: they come from one
/// `sincos` call (one argument reduction instead of two: libm's sin + cos cost about 1.7
/// times its sincos).
fn sincos_partners(graph: &Graph, reached: &[bool]) -> HashMap<NodeId, NodeId> {
    let mut partner = HashMap::new();
    let mut sines: HashMap<NodeId, NodeId> = HashMap::new();
    for (i, node) in graph.nodes().iter().enumerate() {
        if let (true, Node::Call(Func::Sin, x)) = (reached[i], node) {
            sines.insert(*x, NodeId(i as u32));
        }
    }
    for (i, node) in graph.nodes().iter().enumerate() {
        if let (true, Node::Call(Func::Cos, x)) = (reached[i], node)
            && let Some(s) = sines.get(x)
        {
            partner.insert(*s, NodeId(i as u32));
            partner.insert(NodeId(i as u32), *s);
        }
    }
    partner
}

/// The nodes bound to temporaries, in `order`: those used twice, the sincos partners, and
/// those whose inline form would nest deeper than [`MAX_INLINE_DEPTH`] (compilers recurse on
/// nesting; unexpanded forms can be deep).
fn to_bind(
    graph: &Graph,
    order: &[NodeId],
    uses: &[usize],
    reached: &[bool],
    partner: &HashMap<NodeId, NodeId>,
) -> Vec<NodeId> {
    let mut depth = vec![0usize; graph.nodes().len()];
    let mut bound = Vec::new();
    for &id in order {
        let (i, node) = (id.index(), graph.node(id));
        if !reached[i] || matches!(node, Node::Num(_) | Node::Float(_) | Node::Var(_)) {
            continue;
        }
        if partner.contains_key(&id) {
            bound.push(id);
            continue;
        }
        // A chain of k operands nests k deep (grouped in MAX_CHAIN-long parts for sums).
        let children = graph.children(id);
        let chain = if matches!(node, Node::Add(_)) { children.len().min(MAX_CHAIN) } else { children.len() };
        let d = chain.max(1) + children.iter().map(|c| depth[c.index()]).max().unwrap_or(0);
        if uses[i] < 2 && d <= MAX_INLINE_DEPTH {
            depth[i] = d;
            continue;
        }
        bound.push(id);
    }
    bound
}

impl Printer<'_> {
    /// An operand: a temporary's name, or the node printed inline.
    fn expr(&mut self, id: NodeId) -> Result<(Expr, u8), EmitError> {
        if let Some(t) = self.temps.get(&id) {
            self.read.push(self.numbers[&id]);
            return Ok((t.clone(), ATOM));
        }
        self.print_node(id)
    }

    /// `|r|` as a float literal.
    fn literal(&self, r: Rational) -> Result<Expr, EmitError> {
        let v = r.abs().to_float(self.cfg.precision).map_err(|e| EmitError::Literal(format!("{r}: {e}")))?;
        let repr = match self.cfg.precision {
            Precision::F64 => format!("{v:?}"),
            Precision::F32 => format!("{:?}", v as f32),
        };
        if !v.is_finite() || (self.cfg.precision == Precision::F32 && !(v as f32).is_finite()) {
            return Err(EmitError::Literal(format!("{r}: not finite as {repr}")));
        }
        Ok(ast::float(&repr))
    }

    fn paren(s: (Expr, u8), min: u8) -> Expr {
        if s.1 < min { ast::paren(s.0) } else { s.0 }
    }

    /// `|c| * x` printed without its sign; the caller places the sign.
    fn scaled_magnitude(&mut self, c: Rational, x: NodeId) -> Result<(Expr, u8), EmitError> {
        let inner = self.expr(x)?;
        if c.abs() == Rational::integer(1) {
            return Ok(inner);
        }
        self.counts.muls += 1;
        let lit = self.literal(c)?;
        // A quotient on the right of `*` keeps its grouping.
        let min =
            if matches!(self.graph.node(x), Node::Div(..)) && !self.temps.contains_key(&x) { ATOM } else { PRODUCT };
        Ok((ast::binary(lit, Op::Mul, Self::paren(inner, min)), PRODUCT))
    }

    /// The path of the function computing `f`: `::libm::sin`, `::libm::sinf`, `f64::sin`.
    fn call_path(&self, f: Func) -> Expr {
        let base = f.name();
        match (self.cfg.math, self.cfg.precision) {
            (MathBackend::Libm, Precision::F64) => ast::path(true, &["libm", base]),
            (MathBackend::Libm, Precision::F32) => ast::path(true, &["libm", &format!("{base}f")]),
            (MathBackend::Std, p) => ast::path(false, &[p.type_name(), if f == Func::Ln { "ln" } else { base }]),
        }
    }

    /// The function returning `(sin x, cos x)`.
    fn sincos_path(&self) -> Expr {
        match (self.cfg.math, self.cfg.precision) {
            (MathBackend::Libm, Precision::F64) => ast::path(true, &["libm", "sincos"]),
            (MathBackend::Libm, Precision::F32) => ast::path(true, &["libm", "sincosf"]),
            (MathBackend::Std, p) => ast::path(false, &[p.type_name(), "sin_cos"]),
        }
    }

    /// `t0 + t1 - t2 ...`: negative terms become subtractions.
    fn sum(&mut self, terms: &[NodeId]) -> Result<Expr, EmitError> {
        let mut acc: Option<Expr> = None;
        for t in terms {
            let (negative, body) = match self.graph.node(*t).clone() {
                Node::Scale(c, x) if c.is_negative() && !self.temps.contains_key(t) => {
                    (true, self.scaled_magnitude(c, x)?)
                }
                Node::Num(r) if r.is_negative() => (true, (self.literal(r)?, ATOM)),
                _ => (false, self.expr(*t)?),
            };
            acc = Some(match (acc, negative) {
                (None, false) => body.0,
                (None, true) => {
                    self.counts.negs += 1;
                    ast::neg(Self::paren(body, UNARY))
                }
                (Some(a), negative) => {
                    self.counts.adds += 1;
                    ast::binary(a, if negative { Op::Sub } else { Op::Add }, Self::paren(body, PRODUCT))
                }
            });
        }
        acc.ok_or_else(|| EmitError::Shape("a sum without terms".into()))
    }

    fn print_node(&mut self, id: NodeId) -> Result<(Expr, u8), EmitError> {
        let node = self.graph.node(id).clone();
        Ok(match node {
            Node::Num(r) => {
                let lit = self.literal(r)?;
                if r.is_negative() { (ast::neg(lit), UNARY) } else { (lit, ATOM) }
            }
            Node::Float(bits) => {
                let v = f64::from_bits(bits);
                let repr = match self.cfg.precision {
                    Precision::F64 => format!("{v:?}"),
                    Precision::F32 => format!("{:?}", v as f32),
                };
                (ast::float(&repr), ATOM)
            }
            Node::Var(v) => (ast::ident(&self.idents[&v]), ATOM),
            Node::Add(terms) => {
                // Long sums print as parenthesized groups, so the left-nested chain a compiler
                // builds from `a + b + c + ...` stays shallow.
                if terms.len() <= MAX_CHAIN {
                    (self.sum(&terms)?, SUM)
                } else {
                    let mut acc: Option<Expr> = None;
                    for chunk in terms.chunks(MAX_CHAIN) {
                        let group = ast::paren(self.sum(chunk)?);
                        acc = Some(match acc {
                            None => group,
                            Some(a) => {
                                self.counts.adds += 1;
                                ast::binary(a, Op::Add, group)
                            }
                        });
                    }
                    (acc.expect("a long sum has terms"), SUM)
                }
            }
            Node::Mul(factors) => {
                let mut acc: Option<Expr> = None;
                for (k, f) in factors.iter().enumerate() {
                    let e = self.expr(*f)?;
                    let is_div = matches!(self.graph.node(*f), Node::Div(..)) && !self.temps.contains_key(f);
                    let min = if k > 0 && is_div { ATOM } else { PRODUCT };
                    let part = Self::paren(e, min);
                    acc = Some(match acc {
                        None => part,
                        Some(a) => ast::binary(a, Op::Mul, part),
                    });
                }
                self.counts.muls += factors.len() - 1;
                (acc.ok_or_else(|| EmitError::Shape("a product without factors".into()))?, PRODUCT)
            }
            Node::Scale(c, x) => {
                let body = self.scaled_magnitude(c, x)?;
                if c.is_negative() {
                    self.counts.negs += 1;
                    (ast::neg(Self::paren(body, UNARY)), UNARY)
                } else {
                    body
                }
            }
            Node::Div(a, b) => {
                // A constant zero divisor is a model that cannot be evaluated anywhere: kane's
                // checks refuse those at derivation, so reaching one here is kane's bug, never
                // code to emit.
                if matches!(self.graph.node(b), Node::Num(r) if r.num() == 0) {
                    return Err(EmitError::Unsupported("a division by the constant zero (kane's bug)".into()));
                }
                let a = self.expr(a)?;
                let b = self.expr(b)?;
                self.counts.divs += 1;
                (ast::binary(Self::paren(a, PRODUCT), Op::Div, Self::paren(b, UNARY)), PRODUCT)
            }
            Node::PowRational(x, e) => {
                let x = self.expr(x)?;
                let lit = self.literal(e)?;
                *self.counts.calls.entry("pow").or_default() += 1;
                let exponent = if e.is_negative() { ast::neg(lit) } else { lit };
                let f = match (self.cfg.math, self.cfg.precision) {
                    (MathBackend::Libm, Precision::F64) => ast::path(true, &["libm", "pow"]),
                    (MathBackend::Libm, Precision::F32) => ast::path(true, &["libm", "powf"]),
                    (MathBackend::Std, p) => ast::path(false, &[p.type_name(), "powf"]),
                };
                (ast::call(f, vec![x.0, exponent]), ATOM)
            }
            Node::Call(f, x) => {
                let x = self.expr(x)?;
                *self.counts.calls.entry(f.name()).or_default() += 1;
                (ast::call(self.call_path(f), vec![x.0]), ATOM)
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::VarKind;

    /// The sine and cosine of one argument are bound by one `sincos` call, counted once; a
    /// lone sine stays a `sin` call.
    #[test]
    fn sine_and_cosine_of_one_argument_share_a_sincos() {
        let mut g = Graph::new();
        let (a, b) = (Var { kind: VarKind::Coordinate, index: 0 }, Var { kind: VarKind::Coordinate, index: 1 });
        g.name_var(a, "q1");
        g.name_var(b, "q2");
        let (xa, xb) = (g.var(a), g.var(b));
        let (sa, ca, sb) = (g.call(Func::Sin, xa), g.call(Func::Cos, xa), g.call(Func::Sin, xb));
        let root = g.mul([sa, ca, sb]);
        let idents: HashMap<Var, String> = [(a, "q1".to_string()), (b, "q2".to_string())].into();
        let body = body(&g, &[root], &crate::Config::new(), &idents, "k").unwrap();
        let root = ast::assign_stmt(ast::ident("out"), body.roots[0].clone());
        assert_eq!(ast::print(body.lets.clone()), "fn f() {\n    let (k0, k1) = ::libm::sincos(q1);\n}\n");
        assert_eq!(ast::print(vec![root]), "fn f() {\n    out = ::libm::sin(q2) * k0 * k1;\n}\n");
        assert_eq!(
            (body.n_temps, body.counts.calls.get("sincos"), body.counts.calls.get("sin")),
            (2, Some(&1), Some(&1))
        );
        assert_eq!(body.counts.calls.get("cos"), None);
    }

    /// A division by a constant zero is refused at emission, never printed as `x / 0.0`.
    #[test]
    fn a_constant_zero_divisor_is_refused() {
        let mut g = Graph::new();
        let a = Var { kind: VarKind::Coordinate, index: 0 };
        g.name_var(a, "q1");
        let (x, zero) = (g.var(a), g.int(0));
        // `x / 0`, and `0 / 0`, which folding must not turn into `0`.
        for q in [g.div(x, zero), g.div(zero, zero)] {
            let idents: HashMap<Var, String> = [(a, "q1".to_string())].into();
            let err = body(&g, &[q], &crate::Config::new(), &idents, "k").err().expect("refused");
            assert!(err.to_string().contains("constant zero"), "{err}");
        }
    }

    /// The same expressions built with their nodes created in opposite orders print the same
    /// program: temporaries are scheduled by structure, not by node ids. (Node creation order
    /// follows Symbolica's term order during lowering, which is not fixed by the math.)
    #[test]
    fn schedule_ignores_creation_order() {
        let print = |reverse: bool| {
            let mut g = Graph::new();
            let (a, b) = (Var { kind: VarKind::Coordinate, index: 0 }, Var { kind: VarKind::Coordinate, index: 1 });
            g.name_var(a, "q1");
            g.name_var(b, "q2");
            let (xa, xb) = if reverse {
                let xb = g.var(b);
                (g.var(a), xb)
            } else {
                let xa = g.var(a);
                (xa, g.var(b))
            };
            let (ca, cb) = if reverse {
                let cb = g.call(Func::Cos, xb);
                (g.call(Func::Cos, xa), cb)
            } else {
                let ca = g.call(Func::Cos, xa);
                (ca, g.call(Func::Cos, xb))
            };
            // Each cosine is used twice, so both become temporaries.
            let (p, s) = (g.mul([ca, cb]), g.add([ca, cb]));
            let idents: HashMap<Var, String> = [(a, "q1".to_string()), (b, "q2".to_string())].into();
            let body = body(&g, &[p, s], &crate::Config::new(), &idents, "k").unwrap();
            let mut stmts = body.lets;
            stmts.extend(body.roots.into_iter().map(|r| ast::assign_stmt(ast::ident("out"), r)));
            (stmts.len(), ast::print(stmts))
        };
        let (forward, backward) = (print(false), print(true));
        assert_eq!(forward.0, 4, "two temporaries and two roots: {}", forward.1);
        assert_eq!(forward, backward);
    }
}
