//! The expression graph: kane's Symbolica-free description of equations.
//!
//! `kane-sym` lowers each symbolic result into a [`Graph`]; every structurally equal
//! subexpression becomes one node (hash-consing), so sharing found anywhere in the derivation is
//! kept and the code generator never sees an expanded tree. Children of sums and products are
//! stored in a canonical order that depends only on variable *names* and structure, never on the
//! order in which a CAS happened to create symbols, so the same model always gives the same
//! graph and the same emitted bytes.

use crate::rational::{Precision, Rational};
use std::collections::HashMap;

/// Index of a node in a [`Graph`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub(crate) u32);

impl NodeId {
    /// The position of the node in [`Graph::nodes`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Which argument of a generated function a variable is read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VarKind {
    /// Time `t`.
    Time,
    /// A generalized coordinate `q[i]`.
    Coordinate,
    /// A generalized speed `u[i]`.
    Speed,
    /// The time derivative of a generalized speed, `u'[i]` (inputs to constraint forces).
    Acceleration,
    /// A constant parameter `p[i]`.
    Parameter,
    /// A specified input `w[i]` (forces, prescribed functions of time and their derivatives).
    Input,
    /// The shift `shift[k]` of the `k`-th acceleration-level constraint in `u_dot_corrected`
    /// (`u_D' - A u_I' - A' u_I - B' = shift`), which Baumgarte stabilization chooses.
    Correction,
}

/// A variable: its kind and its index within that kind's array.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var {
    /// Which array.
    pub kind: VarKind,
    /// Position in that array (0 for time).
    pub index: usize,
}

/// Elementary functions generated code may call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// Exponential.
    Exp,
    /// Natural logarithm.
    Ln,
    /// Square root.
    Sqrt,
}

impl Func {
    /// The function's name as written in formulas and in `libm`.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Ln => "log",
            Func::Sqrt => "sqrt",
        }
    }
}

/// One node of the graph.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// An exact rational constant.
    Num(Rational),
    /// A positive constant known to `f64` precision (its bits): a coefficient whose exact
    /// rational has more than 64-bit numerator or denominator, rounded once at lowering.
    Float(u64),
    /// An input variable.
    Var(Var),
    /// A sum of two or more terms.
    Add(Vec<NodeId>),
    /// A product of two or more factors (no numeric factor other than in `Scale`).
    Mul(Vec<NodeId>),
    /// A rational multiple `c * x` with `c` not 0 or 1 (`-1` prints as negation).
    Scale(Rational, NodeId),
    /// A quotient `a / b`.
    Div(NodeId, NodeId),
    /// `x^e` for a non-integer rational exponent other than 1/2.
    PowRational(NodeId, Rational),
    /// An elementary function.
    Call(Func, NodeId),
}

/// A hash-consed expression DAG with names for its variables.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    keys: Vec<u64>,
    dedup: HashMap<Node, NodeId>,
    names: HashMap<Var, String>,
}

/// FNV-1a, so canonical keys are the same in every process and on every platform.
pub(crate) fn fnv(mut h: u64, bytes: &[u8]) -> u64 {
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}
pub(crate) const FNV_OFFSET: u64 = 0xcbf29ce484222325;

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// Give `var` a name (used in generated `let` bindings and in formulas).
    pub fn name_var(&mut self, var: Var, name: impl Into<String>) {
        self.names.insert(var, name.into());
    }

    /// The name of `var` (`q[3]`-style when none was given).
    pub fn var_name(&self, var: Var) -> String {
        if let Some(n) = self.names.get(&var) {
            return n.clone();
        }
        match var.kind {
            VarKind::Time => "t".into(),
            VarKind::Coordinate => format!("q{}", var.index),
            VarKind::Speed => format!("u{}", var.index),
            VarKind::Acceleration => format!("u{}_dot", var.index),
            VarKind::Parameter => format!("p{}", var.index),
            VarKind::Input => format!("w{}", var.index),
            VarKind::Correction => format!("shift{}", var.index),
        }
    }

    /// The names given to variables.
    pub(crate) fn var_names(&self) -> impl Iterator<Item = String> + '_ {
        self.names.values().cloned()
    }

    /// An empty graph that names variables as `other` does (for passes that rebuild a graph).
    pub(crate) fn with_names_of(other: &Graph) -> Self {
        Graph { names: other.names.clone(), ..Graph::default() }
    }

    /// `node` interned as given: the children of a sum or product are put in canonical order
    /// but neither flattened nor folded, so a pass can nest products on purpose.
    pub(crate) fn intern_as_is(&mut self, mut node: Node) -> NodeId {
        if let Node::Add(xs) | Node::Mul(xs) = &mut node {
            xs.sort_by_key(|id| self.canonical_rank(*id));
        }
        self.intern(node)
    }

    /// All nodes, in creation order (children always precede parents).
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node behind `id`.
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.index()]
    }

    /// The canonical key of a node: a structural hash over names, kinds and constants only.
    pub fn key(&self, id: NodeId) -> u64 {
        self.keys[id.index()]
    }

    fn intern(&mut self, node: Node) -> NodeId {
        if let Some(id) = self.dedup.get(&node) {
            return *id;
        }
        let key = self.compute_key(&node);
        let id = NodeId(self.nodes.len() as u32);
        self.nodes.push(node.clone());
        self.keys.push(key);
        self.dedup.insert(node, id);
        id
    }

    fn compute_key(&self, node: &Node) -> u64 {
        let h = FNV_OFFSET;
        let kid = |h: u64, id: &NodeId| fnv(h, &self.keys[id.index()].to_le_bytes());
        match node {
            Node::Num(r) => fnv(fnv(h, b"num"), r.to_string().as_bytes()),
            Node::Float(bits) => fnv(fnv(h, b"float"), &bits.to_le_bytes()),
            Node::Var(v) => fnv(fnv(h, b"var"), self.var_name(*v).as_bytes()),
            Node::Add(xs) => xs.iter().fold(fnv(h, b"add"), kid),
            Node::Mul(xs) => xs.iter().fold(fnv(h, b"mul"), kid),
            Node::Scale(c, x) => kid(fnv(fnv(h, b"scale"), c.to_string().as_bytes()), x),
            Node::Div(a, b) => kid(kid(fnv(h, b"div"), a), b),
            Node::PowRational(x, e) => kid(fnv(fnv(h, b"powq"), e.to_string().as_bytes()), x),
            Node::Call(f, x) => kid(fnv(fnv(h, b"call"), f.name().as_bytes()), x),
        }
    }

    /// The order children of sums and products are kept in: constants, then variables by kind
    /// and index, then compound nodes by canonical key.
    fn canonical_rank(&self, id: NodeId) -> (u8, u8, usize, u64) {
        match self.node(id) {
            Node::Num(_) => (0, 0, 0, self.key(id)),
            Node::Float(_) => (0, 1, 0, self.key(id)),
            Node::Var(v) => (1, var_rank(v.kind), v.index, 0),
            _ => (2, 0, 0, self.key(id)),
        }
    }

    /// A rational constant (rounded to `f64` when its numerator or denominator is beyond 64
    /// bits, where no literal holds it exactly anyway).
    pub fn num(&mut self, r: Rational) -> NodeId {
        if !literal_fits(r) {
            return self.rounded(r);
        }
        self.intern(Node::Num(r))
    }

    /// The constant `x` to `f64` precision (for coefficients too large to keep exact): a
    /// [`Node::Float`], negated when `x` is negative.
    pub fn float(&mut self, x: f64) -> NodeId {
        if x == 0.0 {
            return self.int(0);
        }
        let magnitude = self.intern(Node::Float(x.abs().to_bits()));
        if x < 0.0 { self.neg(magnitude) } else { magnitude }
    }

    /// The rational `r` rounded to `f64`, as a constant.
    fn rounded(&mut self, r: Rational) -> NodeId {
        self.float(approx(r))
    }

    /// An integer constant.
    pub fn int(&mut self, n: i128) -> NodeId {
        self.num(Rational::integer(n))
    }

    /// A variable.
    pub fn var(&mut self, var: Var) -> NodeId {
        self.intern(Node::Var(var))
    }

    fn as_num(&self, id: NodeId) -> Option<Rational> {
        match self.node(id) {
            Node::Num(r) => Some(*r),
            _ => None,
        }
    }

    /// The sum of `terms` (flattened, constants folded, canonically ordered).
    pub fn add(&mut self, terms: impl IntoIterator<Item = NodeId>) -> NodeId {
        self.sum_terms(terms, true)
    }

    /// The sum of `terms` with each operand kept as one term: a term that is itself a sum is
    /// not opened up (constants still fold, zeros drop). For a sum that is also used on its
    /// own, such as a running total passed along a chain of bodies: flattened, each partial
    /// total would repeat the terms of the one before, and a chain of `n` would cost `n²`
    /// additions where kept it costs `n`.
    pub fn add_kept(&mut self, terms: impl IntoIterator<Item = NodeId>) -> NodeId {
        self.sum_terms(terms, false)
    }

    /// [`Graph::add`] (`open`: a sum's terms become terms) or [`Graph::add_kept`].
    fn sum_terms(&mut self, terms: impl IntoIterator<Item = NodeId>, open: bool) -> NodeId {
        let mut flat = Vec::new();
        let mut constant = Rational::integer(0);
        for t in terms {
            match self.node(t).clone() {
                Node::Add(xs) if open => flat.extend(xs),
                Node::Num(r) => match add_rational(constant, r) {
                    Some(sum) => constant = sum,
                    // Beyond 128-bit numerators: the sum so far becomes a rounded term.
                    None => {
                        flat.push(self.rounded(constant));
                        constant = r;
                    }
                },
                _ => flat.push(t),
            }
        }
        if constant.num() != 0 {
            flat.push(self.num(constant));
        }
        match flat.len() {
            0 => self.int(0),
            1 => flat[0],
            _ => {
                flat.sort_by_key(|id| self.canonical_rank(*id));
                self.intern(Node::Add(flat))
            }
        }
    }

    /// The product of `factors` (flattened, numeric factors pulled into one `Scale`).
    pub fn mul(&mut self, factors: impl IntoIterator<Item = NodeId>) -> NodeId {
        let mut flat = Vec::new();
        let mut coeff = Rational::integer(1);
        for f in factors {
            let mut fold = |g: &mut Graph, flat: &mut Vec<NodeId>, r: Rational| match mul_rational(coeff, r) {
                Some(product) => coeff = product,
                // Beyond 128-bit numerators: the coefficient so far becomes a rounded factor.
                None => {
                    flat.push(g.rounded(coeff));
                    coeff = r;
                }
            };
            match self.node(f).clone() {
                Node::Mul(xs) => flat.extend(xs),
                Node::Num(r) => fold(self, &mut flat, r),
                Node::Scale(c, x) => {
                    fold(self, &mut flat, c);
                    match self.node(x).clone() {
                        Node::Mul(xs) => flat.extend(xs),
                        _ => flat.push(x),
                    }
                }
                _ => flat.push(f),
            }
        }
        if coeff.num() == 0 {
            return self.int(0);
        }
        let body = match flat.len() {
            0 => return self.num(coeff),
            1 => flat[0],
            _ => {
                flat.sort_by_key(|id| self.canonical_rank(*id));
                self.intern(Node::Mul(flat))
            }
        };
        self.scale(coeff, body)
    }

    /// `c * x`.
    pub fn scale(&mut self, c: Rational, x: NodeId) -> NodeId {
        if c == Rational::integer(1) {
            return x;
        }
        if c.num() == 0 {
            return self.int(0);
        }
        if !literal_fits(c) {
            // No literal holds `c` exactly: a rounded factor instead of a coefficient.
            let k = self.rounded(c);
            return self.mul([k, x]);
        }
        if let Some(r) = self.as_num(x) {
            return match mul_rational(c, r) {
                Some(product) => self.num(product),
                None => self.float(
                    c.to_float(Precision::F64).unwrap_or(f64::NAN) * r.to_float(Precision::F64).unwrap_or(f64::NAN),
                ),
            };
        }
        if let Node::Scale(c2, y) = self.node(x).clone()
            && let Some(product) = mul_rational(c, c2)
        {
            return self.scale(product, y);
        }
        self.intern(Node::Scale(c, x))
    }

    /// `-x`.
    pub fn neg(&mut self, x: NodeId) -> NodeId {
        self.scale(Rational::integer(-1), x)
    }

    /// `a / b` (a quotient by a constant becomes a `Scale`; `0 / b` is `0` unless `b` is the
    /// constant zero, which stays a quotient for the emitter to refuse).
    pub fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let divisor = self.as_num(b);
        if let Some(r) = divisor
            && r.num() != 0
        {
            let inv = Rational::new(r.den(), r.num()).expect("nonzero numerator");
            return self.scale(inv, a);
        }
        if let Some(r) = self.as_num(a)
            && r.num() == 0
            && divisor.is_none()
        {
            return a;
        }
        self.intern(Node::Div(a, b))
    }

    /// `x^n` for an integer `n`, as a chain of shared squarings (`x^4 = (x^2)^2`).
    pub fn powi(&mut self, x: NodeId, n: i64) -> NodeId {
        if n < 0 {
            let one = self.int(1);
            let p = self.powi(x, -n);
            return self.div(one, p);
        }
        match n {
            0 => self.int(1),
            1 => x,
            _ => {
                let half = self.powi(x, n / 2);
                let sq = self.intern_mul_pair(half, half);
                if n % 2 == 1 { self.intern_mul_pair(sq, x) } else { sq }
            }
        }
    }

    fn intern_mul_pair(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let mut v = vec![a, b];
        v.sort_by_key(|id| self.canonical_rank(*id));
        self.intern(Node::Mul(v))
    }

    /// `x^e` for a rational exponent (`1/2` becomes `sqrt`).
    pub fn pow_rational(&mut self, x: NodeId, e: Rational) -> NodeId {
        if e.is_integer() {
            return self.powi(x, e.num() as i64);
        }
        if e.is_negative() {
            let one = self.int(1);
            let p = self.pow_rational(x, e.abs());
            return self.div(one, p);
        }
        if e == Rational::new(1, 2).expect("valid") {
            return self.call(Func::Sqrt, x);
        }
        self.intern(Node::PowRational(x, e))
    }

    /// `f(x)`. Arguments of the odd and even functions are brought to a canonical sign
    /// (`sin(-x) = -sin(x)`, `cos(q2 - q1) = cos(q1 - q2)`), exact in IEEE arithmetic because
    /// libm's sine and tangent are odd and its cosine even; so equal values share one node.
    pub fn call(&mut self, f: Func, x: NodeId) -> NodeId {
        if matches!(f, Func::Sin | Func::Cos | Func::Tan)
            && let Some(neg_x) = self.negated_if_leading_minus(x)
        {
            let inner = self.intern(Node::Call(f, neg_x));
            return if f == Func::Cos { inner } else { self.neg(inner) };
        }
        self.intern(Node::Call(f, x))
    }

    /// `-x` when `x`'s canonically first term carries a minus sign.
    fn negated_if_leading_minus(&mut self, x: NodeId) -> Option<NodeId> {
        let leading_negative = |g: &Graph, id: NodeId| match g.node(id) {
            Node::Scale(c, _) => c.is_negative(),
            Node::Num(r) => r.is_negative(),
            _ => false,
        };
        // The term whose unsigned part ranks first decides, so x and -x agree on it.
        let unsigned_rank = |g: &Graph, id: NodeId| match g.node(id) {
            Node::Scale(_, y) => g.canonical_rank(*y),
            Node::Num(_) => (0, 0, 0, 0),
            _ => g.canonical_rank(id),
        };
        match self.node(x).clone() {
            Node::Add(terms)
                if leading_negative(
                    self,
                    *terms.iter().min_by_key(|t| unsigned_rank(self, **t)).expect("a sum has terms"),
                ) =>
            {
                let negated: Vec<NodeId> = terms.iter().map(|t| self.neg(*t)).collect();
                Some(self.add(negated))
            }
            _ if leading_negative(self, x) => Some(self.neg(x)),
            _ => None,
        }
    }

    /// Whether `f` holds for any direct child of a node (without collecting them: the graph
    /// passes that visit every node ask this once per node).
    pub(crate) fn any_child(&self, id: NodeId, f: impl Fn(NodeId) -> bool) -> bool {
        match self.node(id) {
            Node::Num(_) | Node::Float(_) | Node::Var(_) => false,
            Node::Add(xs) | Node::Mul(xs) => xs.iter().any(|x| f(*x)),
            Node::Scale(_, x) | Node::PowRational(x, _) | Node::Call(_, x) => f(*x),
            Node::Div(a, b) => f(*a) || f(*b),
        }
    }

    /// The direct children of a node.
    pub fn children(&self, id: NodeId) -> Vec<NodeId> {
        match self.node(id) {
            Node::Num(_) | Node::Float(_) | Node::Var(_) => vec![],
            Node::Add(xs) | Node::Mul(xs) => xs.clone(),
            Node::Scale(_, x) | Node::PowRational(x, _) | Node::Call(_, x) => vec![*x],
            Node::Div(a, b) => vec![*a, *b],
        }
    }

    /// The arithmetic operations that computing `roots` takes, each node counted once (as the
    /// emitted code shares them): additions, multiplications (a scale is one), divisions and
    /// calls. Negations and constants are free. A quick measure of a form's cost before it is
    /// emitted (the emitted counts can differ a little: the emitter regroups products).
    pub fn cost(&self, roots: &[NodeId]) -> usize {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<NodeId> = roots.to_vec();
        let mut total = 0;
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            total += match self.node(id) {
                Node::Add(xs) | Node::Mul(xs) => xs.len() - 1,
                Node::Div(..) | Node::Call(..) | Node::PowRational(..) => 1,
                Node::Scale(c, _) => usize::from(*c != Rational::integer(-1)),
                Node::Num(_) | Node::Float(_) | Node::Var(_) => 0,
            };
            stack.extend(self.children(id));
        }
        total
    }

    /// Every variable the given roots read.
    pub fn vars_used(&self, roots: &[NodeId]) -> Vec<Var> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<NodeId> = roots.to_vec();
        let mut vars = Vec::new();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            if let Node::Var(v) = self.node(id) {
                vars.push(*v);
            }
            stack.extend(self.children(id));
        }
        vars.sort();
        vars
    }
}

/// Parameters and inputs read first in products (`m*g*l*sin(q1)`), then time and state.
fn var_rank(kind: VarKind) -> u8 {
    match kind {
        VarKind::Parameter => 0,
        VarKind::Input => 1,
        VarKind::Time => 2,
        VarKind::Coordinate => 3,
        VarKind::Speed => 4,
        VarKind::Acceleration => 5,
        VarKind::Correction => 6,
    }
}

/// Whether `r` prints as a literal: numerator and denominator within 64 bits (a cheap test,
/// run on every constant; such a value is always within `f64`'s range).
fn literal_fits(r: Rational) -> bool {
    r.num().unsigned_abs() <= u128::from(u64::MAX) && r.den().unsigned_abs() <= u128::from(u64::MAX)
}

/// `r` in `f64`: correctly rounded where `to_float` can, else within two roundings (a
/// numerator or denominator beyond 64 bits, each rounded once, then their quotient).
fn approx(r: Rational) -> f64 {
    r.to_float(Precision::F64).unwrap_or_else(|_| r.num() as f64 / r.den() as f64)
}

/// `a + b`, or `None` when it does not fit 128-bit numerators and denominators.
fn add_rational(a: Rational, b: Rational) -> Option<Rational> {
    let num = a.num().checked_mul(b.den())?.checked_add(b.num().checked_mul(a.den())?)?;
    Rational::new(num, a.den().checked_mul(b.den())?).ok()
}

/// `a b`, or `None` when it does not fit 128-bit numerators and denominators.
fn mul_rational(a: Rational, b: Rational) -> Option<Rational> {
    Rational::new(a.num().checked_mul(b.num())?, a.den().checked_mul(b.den())?).ok()
}

/// Evaluating nodes numerically (an interpreter for the IR, used for checks and tests; the
/// generated code is what runs in production).
impl Graph {
    /// The values of `roots` with variables read from `value(var)`.
    pub fn eval(&self, roots: &[NodeId], value: &dyn Fn(Var) -> f64) -> Vec<f64> {
        let mut vals = vec![f64::NAN; self.nodes.len()];
        let mut need = vec![false; self.nodes.len()];
        let mut stack: Vec<NodeId> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if !std::mem::replace(&mut need[id.index()], true) {
                stack.extend(self.children(id));
            }
        }
        for (i, node) in self.nodes.iter().enumerate() {
            if !need[i] {
                continue;
            }
            let v = |id: &NodeId| vals[id.index()];
            vals[i] = match node {
                Node::Num(r) => r.num() as f64 / r.den() as f64,
                Node::Float(bits) => f64::from_bits(*bits),
                Node::Var(x) => value(*x),
                Node::Add(xs) => xs.iter().map(v).sum(),
                Node::Mul(xs) => xs.iter().map(v).product(),
                Node::Scale(c, x) => c.num() as f64 / c.den() as f64 * v(x),
                Node::Div(a, b) => v(a) / v(b),
                Node::PowRational(x, e) => v(x).powf(e.num() as f64 / e.den() as f64),
                Node::Call(f, x) => {
                    let x = v(x);
                    match f {
                        Func::Sin => x.sin(),
                        Func::Cos => x.cos(),
                        Func::Tan => x.tan(),
                        Func::Exp => x.exp(),
                        Func::Ln => x.ln(),
                        Func::Sqrt => x.sqrt(),
                    }
                }
            };
        }
        roots.iter().map(|r| vals[r.index()]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(kind: VarKind, index: usize) -> Var {
        Var { kind, index }
    }

    /// Folding constants whose exact result is beyond 128-bit numerators (a robot's merged
    /// inertias times its offsets) rounds to `f64` instead of overflowing, and a constant no
    /// literal holds exactly is a rounded one. Against `f64` arithmetic on the same values:
    /// each result is a few roundings from the exact one, so 8 ulps is ample, while a
    /// dropped or wrapped factor would be off by orders of magnitude.
    #[test]
    fn folds_beyond_128_bits_round_instead_of_overflowing() {
        let mut g = Graph::new();
        let x = g.var(v(VarKind::Coordinate, 0));
        let primes = [1_000_000_007i128, 998_244_353, 1_000_000_009, 754_974_721, 167_772_161, 469_762_049];
        let inverses: Vec<NodeId> = primes.iter().map(|p| g.num(Rational::new(1, *p).unwrap())).collect();
        let mut factors = inverses.clone();
        factors.push(x);
        let product = g.mul(factors);
        let sum = g.add(inverses.clone());
        let huge = g.num(Rational::new(i128::MAX / 3, 7).unwrap());
        assert!(matches!(g.node(huge), Node::Float(_)), "beyond 64 bits: a rounded literal");
        let scaled = g.scale(Rational::new(1, primes[0] * primes[1] * primes[2]).unwrap(), x);
        let got = g.eval(&[product, sum, scaled], &|_| 3.0);
        let want = [
            3.0 * primes.iter().map(|p| 1.0 / *p as f64).product::<f64>(),
            primes.iter().map(|p| 1.0 / *p as f64).sum::<f64>(),
            3.0 / (primes[0] * primes[1] * primes[2]) as f64,
        ];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 8.0 * f64::EPSILON * w.abs(), "{g:e} against {w:e}");
        }
    }

    #[test]
    fn equal_subexpressions_are_one_node() {
        let mut g = Graph::new();
        let x = g.var(v(VarKind::Coordinate, 0));
        let y = g.var(v(VarKind::Speed, 1));
        let a = g.add([x, y]);
        let b = g.add([y, x]);
        assert_eq!(a, b, "sums are canonically ordered, so x+y and y+x are one node");
        let s1 = g.call(Func::Sin, a);
        let s2 = g.call(Func::Sin, b);
        assert_eq!(s1, s2);
    }

    #[test]
    fn canonical_order_ignores_creation_order() {
        let build = |first_y: bool| {
            let mut g = Graph::new();
            g.name_var(v(VarKind::Parameter, 0), "m");
            let (x, y) = if first_y {
                let y = g.var(v(VarKind::Speed, 0));
                (g.var(v(VarKind::Coordinate, 0)), y)
            } else {
                let x = g.var(v(VarKind::Coordinate, 0));
                (x, g.var(v(VarKind::Speed, 0)))
            };
            let m = g.var(v(VarKind::Parameter, 0));
            let sx = g.call(Func::Cos, x);
            let p = g.mul([y, sx, m]);
            let s = g.add([p, y]);
            g.key(s)
        };
        assert_eq!(build(true), build(false));
    }

    #[test]
    fn constants_fold_and_scale() {
        let mut g = Graph::new();
        let x = g.var(v(VarKind::Coordinate, 0));
        let two = g.int(2);
        let half = g.num(Rational::new(1, 2).unwrap());
        let e = g.mul([two, x, half]);
        assert_eq!(e, x, "2 * x * 1/2 is x");
        let three = g.int(3);
        let d = g.div(x, three);
        assert_eq!(g.node(d), &Node::Scale(Rational::new(1, 3).unwrap(), x));
        let zero = g.add([]);
        assert_eq!(g.node(zero), &Node::Num(Rational::integer(0)));
    }

    #[test]
    fn trig_arguments_get_a_canonical_sign() {
        let mut g = Graph::new();
        let a = g.var(v(VarKind::Coordinate, 0));
        let b = g.var(v(VarKind::Coordinate, 1));
        let nb = g.neg(b);
        let na = g.neg(a);
        let ab = g.add([a, nb]);
        let ba = g.add([b, na]);
        assert_eq!(g.call(Func::Cos, ab), g.call(Func::Cos, ba));
        let s1 = g.call(Func::Sin, ab);
        let s2 = g.call(Func::Sin, ba);
        let neg_s2 = g.neg(s2);
        assert_eq!(s1, neg_s2);
        let vals = g.eval(&[s1, s2], &|var| if var.index == 0 { 0.3 } else { 1.1 });
        assert_eq!(vals[0], (0.3f64 - 1.1).sin());
        assert_eq!(vals[1], (1.1f64 - 0.3).sin());
    }

    #[test]
    fn powers_share_squares() {
        let mut g = Graph::new();
        let x = g.var(v(VarKind::Coordinate, 0));
        let x4 = g.powi(x, 4);
        let x2 = g.powi(x, 2);
        assert_eq!(g.node(x4), &Node::Mul(vec![x2, x2]));
    }
}
