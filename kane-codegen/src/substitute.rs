//! Variables replaced by nodes on the shared graph: an expression written in some variables
//! (the inverse dynamics in the accelerations `u'`) evaluated at other expressions (the `u'`
//! of the forward dynamics), each node rebuilt once, so what the two share stays shared.

use crate::ir::{Graph, Node, NodeId, Var};

impl Graph {
    /// `roots` with every variable `by` gives a node for replaced by that node (the others
    /// kept), rebuilt through the graph's own constructors, so sums and products fold again.
    ///
    /// ```
    /// use kane_codegen::{Graph, Var, VarKind};
    /// let mut g = Graph::new();
    /// let (x, y) = (Var { kind: VarKind::Coordinate, index: 0 }, Var { kind: VarKind::Speed, index: 0 });
    /// let (xn, yn) = (g.var(x), g.var(y));
    /// let e = g.mul([xn, yn]); // x y
    /// let two_x = g.scale(kane_codegen::Rational::integer(2), xn);
    /// let at = g.substitute(&[e], &|v| (v == y).then_some(two_x)); // x (2 x)
    /// assert_eq!(g.eval(&at, &|_| 3.0), vec![18.0]);
    /// ```
    pub fn substitute(&mut self, roots: &[NodeId], by: &dyn Fn(Var) -> Option<NodeId>) -> Vec<NodeId> {
        let Some(top) = roots.iter().map(|r| r.index()).max() else { return vec![] };
        // Node ids are topological: one ascending pass rebuilds children before parents.
        let mut map: Vec<NodeId> = Vec::with_capacity(top + 1);
        let mut changed = vec![false; top + 1];
        for i in 0..=top {
            let id = NodeId(i as u32);
            let var = match self.node(id) {
                Node::Var(v) => Some(*v),
                _ => None,
            };
            if var.is_none() && !self.any_child(id, |c| changed[c.index()]) {
                map.push(id);
                continue;
            }
            let node = self.node(id).clone();
            let m = |x: &NodeId| map[x.index()];
            let touched = |xs: &[NodeId]| xs.iter().any(|x| changed[x.index()]);
            let new = match &node {
                Node::Var(v) => by(*v).unwrap_or(id),
                Node::Num(_) | Node::Float(_) => id,
                Node::Add(xs) if touched(xs) => {
                    let terms: Vec<NodeId> = xs.iter().map(m).collect();
                    self.add(terms)
                }
                Node::Mul(xs) if touched(xs) => {
                    let factors: Vec<NodeId> = xs.iter().map(m).collect();
                    self.mul(factors)
                }
                Node::Scale(c, x) if changed[x.index()] => self.scale(*c, m(x)),
                Node::Div(a, b) if changed[a.index()] || changed[b.index()] => self.div(m(a), m(b)),
                Node::PowRational(x, e) if changed[x.index()] => self.pow_rational(m(x), *e),
                Node::Call(f, x) if changed[x.index()] => self.call(*f, m(x)),
                _ => id,
            };
            changed[i] = new != id;
            map.push(new);
        }
        roots.iter().map(|r| map[r.index()]).collect()
    }
}
