//! Exact derivatives on the shared graph (forward mode, symbolic).
//!
//! Differentiating the emitted expressions themselves, node by node, keeps every shared
//! subexpression shared: the derivative of a node is a new node built from the derivatives of
//! its children, and nodes that do not read the variable have derivative zero without being
//! visited twice. Linearizations (Jacobians of `u'`, of the constraints) come from here, exact
//! to rounding rather than finite differences.

use crate::ir::{Func, Graph, Node, NodeId, Var};
use crate::rational::Rational;

impl Graph {
    /// `d root / d var` for every root, as nodes of this graph.
    ///
    /// ```
    /// use kane_codegen::{Func, Graph, Var, VarKind};
    /// let mut g = Graph::new();
    /// let x = g.var(Var { kind: VarKind::Coordinate, index: 0 });
    /// let s = g.call(Func::Sin, x);
    /// let e = g.mul([x, s]); // x sin(x)
    /// let d = g.derivatives(&[e], Var { kind: VarKind::Coordinate, index: 0 });
    /// let at = |v: Var| if v.index == 0 { 0.5 } else { 0.0 };
    /// let exact = 0.5f64.sin() + 0.5 * 0.5f64.cos();
    /// // One rounding per operation: a few ulps of a value near 1.
    /// assert!((g.eval(&d, &at)[0] - exact).abs() < 4.0 * f64::EPSILON);
    /// ```
    pub fn derivatives(&mut self, roots: &[NodeId], var: Var) -> Vec<NodeId> {
        let one = self.int(1);
        self.directional(roots, &[(var, one)])
    }

    /// The derivative of every root along a direction: each variable of `seeds` moves at the
    /// rate its node gives (a node of this graph, itself a function of the state), the others
    /// stay. `Σ_v (d root / d v) seed_v`, in one pass: what a derivative along a curve of
    /// states costs, where one column per variable would take a pass each.
    ///
    /// ```
    /// use kane_codegen::{Graph, Var, VarKind};
    /// let mut g = Graph::new();
    /// let (x, y) = (Var { kind: VarKind::Coordinate, index: 0 }, Var { kind: VarKind::Speed, index: 0 });
    /// let (xn, yn) = (g.var(x), g.var(y));
    /// let e = g.mul([xn, xn, yn]); // x² y
    /// let rate = g.mul([xn, yn]); // x moves at x y, y at 3
    /// let three = g.int(3);
    /// let d = g.directional(&[e], &[(x, rate), (y, three)]);
    /// // 2 x y (x y) + x² 3 at x = 2, y = 0.5: exact in binary.
    /// assert_eq!(g.eval(&d, &|v| if v == x { 2.0 } else { 0.5 }), vec![2.0 * 2.0 * 0.5 * 1.0 + 4.0 * 3.0]);
    /// ```
    pub fn directional(&mut self, roots: &[NodeId], seeds: &[(Var, NodeId)]) -> Vec<NodeId> {
        let Some(top) = roots.iter().map(|r| r.index()).max() else { return vec![] };
        let zero = self.int(0);
        let seed = |v: &Var| seeds.iter().find(|(s, _)| s == v).map(|(_, rate)| *rate);
        // Node ids are topological, so one ascending pass sees children before parents.
        let mut d: Vec<NodeId> = vec![zero; top + 1];
        let mut reads = vec![false; top + 1];
        for i in 0..=top {
            let id = NodeId(i as u32);
            let read = match self.node(id) {
                Node::Var(v) => seed(v).is_some(),
                _ => self.any_child(id, |c| reads[c.index()]),
            };
            reads[i] = read;
            if !read {
                continue;
            }
            let node = self.node(id).clone();
            d[i] = match node {
                Node::Num(_) | Node::Float(_) => zero,
                Node::Var(v) => seed(&v).expect("a variable read is seeded"),
                Node::Add(xs) => {
                    let terms: Vec<NodeId> = xs.iter().map(|x| d[x.index()]).collect();
                    self.add(terms)
                }
                Node::Mul(xs) => {
                    // Product rule; repeated factors (squares) are handled term by term.
                    let mut terms = Vec::new();
                    for k in 0..xs.len() {
                        if !reads[xs[k].index()] {
                            continue;
                        }
                        let mut factors: Vec<NodeId> =
                            xs.iter().enumerate().filter(|(j, _)| *j != k).map(|(_, x)| *x).collect();
                        factors.push(d[xs[k].index()]);
                        terms.push(self.mul(factors));
                    }
                    self.add(terms)
                }
                Node::Scale(c, x) => self.scale(c, d[x.index()]),
                Node::Div(a, b) => {
                    // (a/b)' = (a' - (a/b) b') / b, reusing the quotient node.
                    let db = if reads[b.index()] {
                        let q = self.div(a, b);
                        self.mul([q, d[b.index()]])
                    } else {
                        zero
                    };
                    let neg_db = self.neg(db);
                    let top = self.add([d[a.index()], neg_db]);
                    self.div(top, b)
                }
                Node::PowRational(x, e) => {
                    let e1 = sub_one(e);
                    let p = self.pow_rational(x, e1);
                    let pd = self.mul([p, d[x.index()]]);
                    self.scale(e, pd)
                }
                Node::Call(f, x) => {
                    let dx = d[x.index()];
                    let outer = match f {
                        Func::Sin => self.call(Func::Cos, x),
                        Func::Cos => {
                            let s = self.call(Func::Sin, x);
                            self.neg(s)
                        }
                        Func::Tan => {
                            // 1 + tan^2
                            let t = self.call(Func::Tan, x);
                            let t2 = self.powi(t, 2);
                            let one = self.int(1);
                            self.add([one, t2])
                        }
                        Func::Exp => self.call(Func::Exp, x),
                        Func::Ln => {
                            let one = self.int(1);
                            self.div(one, x)
                        }
                        Func::Sqrt => {
                            let s = self.call(Func::Sqrt, x);
                            let two_s = self.scale(Rational::integer(2), s);
                            let one = self.int(1);
                            self.div(one, two_s)
                        }
                    };
                    self.mul([outer, dx])
                }
            };
        }
        roots.iter().map(|r| d[r.index()]).collect()
    }
}

fn sub_one(e: Rational) -> Rational {
    Rational::new(e.num() - e.den(), e.den()).expect("a rational exponent minus one is representable")
}
