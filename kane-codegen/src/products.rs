//! Common sub-products: a factor pair that occurs in several products is multiplied once.
//!
//! Hash-consing shares equal *nodes*, but a product is one n-ary node, so `m1*l1*u1*k1` and
//! `m1*l1*k0` share nothing although both multiply `m1` by `l1`. [`share_products`] finds the
//! factor pairs that occur in two or more of the products a function evaluates and rebuilds
//! those products over one node per pair. It is greedy (the pair found in most products first)
//! and repeats on its own output, so a frequent longer sub-product such as `m1*l1*g` grows as a
//! nested pair. A pair found in `c` products costs one multiplication and saves `c`, so the
//! multiplication count never grows. Ties are broken by canonical keys, which depend on names
//! and structure only: the same expressions give the same program in every process.
//!
//! Reassociating a product changes its rounding by at most a few ulps (each product is a
//! different order of the same correctly rounded multiplications).

use crate::ir::{FNV_OFFSET, Graph, Node, NodeId, fnv};
use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};

/// A factor: a node of the input graph (below its node count) or the `k`-th pair made here
/// (node count + `k`).
type Factor = u32;

/// An unordered pair of factors, smaller first.
type Pair = (Factor, Factor);

/// A multiplicative hash for the pair tables, which are hashed millions of times for a large
/// model (std's SipHash guards against adversarial keys, which a code generator does not
/// face). Nothing iterates these tables in an order that reaches the output.
#[derive(Default)]
struct PairHasher(u64);

impl Hasher for PairHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        bytes.iter().for_each(|b| self.write_u32(*b as u32));
    }
    fn write_u32(&mut self, i: u32) {
        self.0 = (self.0.rotate_left(5) ^ i as u64).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
}

type PairMap<V> = HashMap<Pair, V, BuildHasherDefault<PairHasher>>;

/// `roots` of `graph` rebuilt in a new graph in which every factor pair shared by two or more
/// products is one node (`m1*l1*u1` and `m1*l1*k0` become `p*u1` and `p*k0` with
/// `p = m1*l1`: four multiplications become three). Only nodes the roots reach are copied.
pub(crate) fn share_products(graph: &Graph, roots: &[NodeId]) -> (Graph, Vec<NodeId>) {
    let n = graph.nodes().len();
    let mut reached = vec![false; n];
    let mut stack = roots.to_vec();
    while let Some(id) = stack.pop() {
        if !std::mem::replace(&mut reached[id.index()], true) {
            stack.extend(graph.children(id));
        }
    }
    let (factors, made) = pair_factors(graph, &reached);
    rebuild(graph, roots, &reached, &factors, &made)
}

/// The factor lists of the reached products over pairs (indexed by node, empty for other
/// nodes), and the pairs made, in order: pair `k` is factor `n + k`, `n` the graph's size.
/// The most frequent pair is made first (ties by canonical key), until no pair is shared.
fn pair_factors(graph: &Graph, reached: &[bool]) -> (Vec<Vec<Factor>>, Vec<Pair>) {
    let n = graph.nodes().len();
    // The factor lists of the reached products, indexed by node (empty for other nodes).
    let mut factors: Vec<Vec<Factor>> = vec![Vec::new(); n];
    let mut products: Vec<usize> = Vec::new();
    for (i, node) in graph.nodes().iter().enumerate() {
        if let (true, Node::Mul(xs)) = (reached[i], node) {
            factors[i] = xs.iter().map(|x| x.0).collect();
            products.push(i);
        }
    }
    let mut keys: Vec<u64> = (0..n).map(|i| graph.key(NodeId(i as u32))).collect();
    let mut made: Vec<Pair> = Vec::new();
    let mut count: PairMap<usize> = PairMap::default();
    let mut holders: PairMap<Vec<usize>> = PairMap::default();
    // (products holding the pair, the pair's canonical key, the pair): popped most frequent
    // first, ties by key; an entry whose count is no longer current is dropped or re-queued
    // (below).
    let mut heap: BinaryHeap<(usize, u64, Pair)> = BinaryHeap::new();
    let pair_key = |keys: &[u64], (a, b): Pair| {
        let (x, y) = (keys[a as usize].min(keys[b as usize]), keys[a as usize].max(keys[b as usize]));
        fnv(fnv(fnv(FNV_OFFSET, b"mul"), &x.to_le_bytes()), &y.to_le_bytes())
    };
    for &m in &products {
        for pr in pairs_of(&factors[m]) {
            *count.entry(pr).or_default() += 1;
            holders.entry(pr).or_default().push(m);
        }
    }
    for (&pr, &c) in &count {
        if c >= 2 {
            heap.push((c, pair_key(&keys, pr), pr));
        }
    }
    while let Some((c, _, pr)) = heap.pop() {
        if c < 2 {
            break;
        }
        // Entries are upper bounds: a count that went up was pushed again, one that went
        // down was not (that would be one push per product rewritten), so an entry above the
        // current count is re-queued at it.
        let current = count.get(&pr).copied().unwrap_or(0);
        if current != c {
            if current < c && current >= 2 {
                heap.push((current, pair_key(&keys, pr), pr));
            }
            continue;
        }
        let p = (n + made.len()) as Factor;
        made.push(pr);
        keys.push(pair_key(&keys, pr));
        let mut hs = holders.remove(&pr).unwrap_or_default();
        hs.sort_unstable();
        hs.dedup();
        let mut grown: Vec<Pair> = Vec::new();
        for m in hs {
            let fs = &mut factors[m];
            if !holds(fs, pr) {
                continue;
            }
            // Only pairs with a factor of `pr` (before) or with `p` (after) change: O(k) per
            // rewrite of a k-factor product instead of O(k^2).
            let before = pairs_with(fs, &[pr.0, pr.1]);
            let take = |fs: &mut Vec<Factor>, f: Factor| {
                let at = fs.iter().position(|x| *x == f).expect("the pair is present");
                fs.remove(at);
            };
            take(fs, pr.0);
            take(fs, pr.1);
            fs.push(p);
            let after = pairs_with(fs, &[pr.0, pr.1, p]);
            for old in before.iter().filter(|q| after.binary_search(q).is_err()) {
                *count.get_mut(old).expect("counted") -= 1;
            }
            for new in after.iter().filter(|q| before.binary_search(q).is_err()) {
                *count.entry(*new).or_default() += 1;
                holders.entry(*new).or_default().push(m);
                grown.push(*new);
            }
        }
        grown.sort_unstable();
        grown.dedup();
        for q in grown {
            let c = count[&q];
            if c >= 2 {
                heap.push((c, pair_key(&keys, q), q));
            }
        }
    }
    (factors, made)
}

/// `roots` rebuilt in a new graph: the reached nodes in creation order (children first),
/// products over the pairs `made`.
fn rebuild(
    graph: &Graph,
    roots: &[NodeId],
    reached: &[bool],
    factors: &[Vec<Factor>],
    made: &[Pair],
) -> (Graph, Vec<NodeId>) {
    let n = graph.nodes().len();
    let mut out = Graph::with_names_of(graph);
    let mut map: Vec<Option<NodeId>> = vec![None; n];
    let mut pair_nodes: Vec<Option<NodeId>> = vec![None; made.len()];
    for (i, node) in graph.nodes().iter().enumerate() {
        if !reached[i] {
            continue;
        }
        let m = |id: &NodeId| map[id.index()].expect("children are rebuilt first");
        let rebuilt = match node {
            Node::Mul(_) => {
                let ids: Vec<NodeId> =
                    factors[i].iter().map(|f| factor_node(*f, n, made, &map, &mut pair_nodes, &mut out)).collect();
                if let [only] = ids[..] {
                    map[i] = Some(only);
                    continue;
                }
                Node::Mul(ids)
            }
            Node::Add(xs) => Node::Add(xs.iter().map(m).collect()),
            Node::Scale(c, x) => Node::Scale(*c, m(x)),
            Node::Div(a, b) => Node::Div(m(a), m(b)),
            Node::PowRational(x, e) => Node::PowRational(m(x), *e),
            Node::Call(f, x) => Node::Call(*f, m(x)),
            Node::Num(_) | Node::Float(_) | Node::Var(_) => node.clone(),
        };
        map[i] = Some(out.intern_as_is(rebuilt));
    }
    let roots = roots.iter().map(|r| map[r.index()].expect("roots are reached")).collect();
    (out, roots)
}

/// The distinct unordered factor pairs of one product (`(x, x)` only when `x` occurs twice).
fn pairs_of(fs: &[Factor]) -> Vec<Pair> {
    let mut v = Vec::with_capacity(fs.len() * fs.len().saturating_sub(1) / 2);
    for (i, &a) in fs.iter().enumerate() {
        for &b in &fs[i + 1..] {
            v.push((a.min(b), a.max(b)));
        }
    }
    v.sort_unstable();
    v.dedup();
    v
}

/// Whether the product `fs` holds the pair (both factors; twice the one of a square).
fn holds(fs: &[Factor], (a, b): Pair) -> bool {
    let n = |f: Factor| fs.iter().filter(|x| **x == f).count();
    if a == b { n(a) >= 2 } else { n(a) >= 1 && n(b) >= 1 }
}

/// The distinct pairs of the product `fs` that contain one of `of`, sorted.
fn pairs_with(fs: &[Factor], of: &[Factor]) -> Vec<Pair> {
    let mut v = Vec::new();
    for &z in of {
        if !fs.contains(&z) {
            continue;
        }
        let mut skipped_self = false;
        for &x in fs {
            // `(z, z)` needs a second `z` besides the one standing for `z` itself.
            if x == z && !std::mem::replace(&mut skipped_self, true) {
                continue;
            }
            v.push((z.min(x), z.max(x)));
        }
    }
    v.sort_unstable();
    v.dedup();
    v
}

/// The node of factor `f` in the rebuilt graph (pairs built on first use, children first).
fn factor_node(
    f: Factor,
    n: usize,
    made: &[Pair],
    map: &[Option<NodeId>],
    pair_nodes: &mut [Option<NodeId>],
    out: &mut Graph,
) -> NodeId {
    let f = f as usize;
    if f < n {
        return map[f].expect("factors precede their products");
    }
    if let Some(id) = pair_nodes[f - n] {
        return id;
    }
    let (a, b) = made[f - n];
    let (a, b) = (factor_node(a, n, made, map, pair_nodes, out), factor_node(b, n, made, map, pair_nodes, out));
    let id = out.intern_as_is(Node::Mul(vec![a, b]));
    pair_nodes[f - n] = Some(id);
    id
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::{Var, VarKind};

    fn vars(g: &mut Graph, names: &[&str]) -> Vec<NodeId> {
        names
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let v = Var { kind: VarKind::Parameter, index: i };
                g.name_var(v, *s);
                g.var(v)
            })
            .collect()
    }

    /// Multiplications in the rebuilt graph, each distinct product node counted once.
    fn muls(g: &Graph, roots: &[NodeId]) -> usize {
        let mut seen = vec![false; g.nodes().len()];
        let mut stack = roots.to_vec();
        let mut total = 0;
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            if let Node::Mul(xs) = g.node(id) {
                total += xs.len() - 1;
            }
            stack.extend(g.children(id));
        }
        total
    }

    /// `m*l*u*k` and `m*l*c` share `m*l`; `m*l*g*s` then shares `m*l` too: 3 + 2 + 3 = 8
    /// multiplications become 1 + 2 + 1 + 2 = 6, and the values are unchanged.
    #[test]
    fn a_shared_pair_is_multiplied_once() {
        let mut g = Graph::new();
        let x = vars(&mut g, &["m", "l", "u", "k", "c", "g", "s"]);
        let a = g.mul([x[0], x[1], x[2], x[3]]);
        let b = g.mul([x[0], x[1], x[4]]);
        let c = g.mul([x[0], x[1], x[5], x[6]]);
        let roots = [a, b, c];
        assert_eq!(muls(&g, &roots), 8);
        let (h, r) = share_products(&g, &roots);
        assert_eq!(muls(&h, &r), 6);
        let value = |v: Var| [1.5, 0.7, -2.25, 3.0, 0.125, 9.81, -0.5][v.index];
        let (before, after) = (g.eval(&roots, &value), h.eval(&r, &value));
        // Reassociated products of these inputs: each result is within 2 ulps of the other
        // (two roundings per reordering at most).
        for (x, y) in before.iter().zip(&after) {
            assert!((x - y).abs() <= 2.0 * f64::EPSILON * x.abs(), "{x} vs {y}");
        }
    }

    /// Many random products over few variables (squares and cubes included, so pairs overlap
    /// and repeat): the values are kept and multiplications only go down. Tolerance: a product
    /// of k <= 7 factors reordered differs by at most 2(k - 1) roundings, so 12 ulps of
    /// relative error (inputs in 0.5..2, no overflow or cancellation).
    #[test]
    fn random_products_keep_their_values() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = |m: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % m
        };
        let mut g = Graph::new();
        let x = vars(&mut g, &["a", "b", "c", "d", "e", "f"]);
        let roots: Vec<NodeId> = (0..300)
            .map(|_| {
                let k = 2 + next(6) as usize;
                let fs: Vec<NodeId> = (0..k).map(|_| x[next(6) as usize]).collect();
                let prod = g.mul(fs);
                let other = x[next(6) as usize];
                g.add([prod, other])
            })
            .collect();
        let (h, r) = share_products(&g, &roots);
        assert!(muls(&h, &r) < muls(&g, &roots), "{} -> {}", muls(&g, &roots), muls(&h, &r));
        let value = |v: Var| [0.61, 1.37, 0.93, 1.91, 0.52, 1.18][v.index];
        for (p, q) in g.eval(&roots, &value).iter().zip(h.eval(&r, &value)) {
            assert!((p - q).abs() <= 12.0 * f64::EPSILON * p.abs(), "{p} vs {q}");
        }
    }

    /// Products with nothing in common are left as they are.
    #[test]
    fn unshared_products_are_unchanged() {
        let mut g = Graph::new();
        let x = vars(&mut g, &["a", "b", "c", "d"]);
        let p = g.mul([x[0], x[1]]);
        let q = g.mul([x[2], x[3]]);
        let (h, r) = share_products(&g, &[p, q]);
        assert_eq!(muls(&h, &r), 2);
        assert_eq!(h.formula(r[0], 100).as_deref(), Some("a*b"));
        assert_eq!(h.formula(r[1], 100).as_deref(), Some("c*d"));
    }

    /// The rebuilt graph does not depend on the order the input's nodes were created in: here
    /// three pairs tie (each in two products) and the canonical keys decide.
    #[test]
    fn result_ignores_creation_order() {
        let build = |reverse: bool| {
            let mut g = Graph::new();
            let names = ["a", "b", "c", "d", "e"];
            let order = |k: usize| -> Vec<usize> { if reverse { (0..k).rev().collect() } else { (0..k).collect() } };
            let mut x = vec![None; names.len()];
            for i in order(names.len()) {
                let v = Var { kind: VarKind::Parameter, index: i };
                g.name_var(v, names[i]);
                x[i] = Some(g.var(v));
            }
            let spec = [[0, 1, 2], [0, 1, 3], [1, 2, 4], [2, 3, 4]];
            let mut ps = vec![None; spec.len()];
            for k in order(spec.len()) {
                ps[k] = Some(g.mul(spec[k].map(|i| x[i].unwrap())));
            }
            let ps: Vec<NodeId> = ps.into_iter().map(Option::unwrap).collect();
            let (h, r) = share_products(&g, &ps);
            (muls(&h, &r), r.iter().map(|id| h.formula(*id, 200).unwrap()).collect::<Vec<_>>())
        };
        let forward = build(false);
        assert!(forward.0 < 8, "8 multiplications before, a pair shared after: {forward:?}");
        assert_eq!(forward, build(true));
    }
}
