//! The articulated-body form of `u'`: Featherstone's articulated-body algorithm written out
//! on the graph for the tree at hand, in each body's own axes.
//!
//! The same equations as `M u' = w - bias` ([`super::ltdl`]), solved by eliminating the
//! joints from the leaves up instead of factoring `M`: a body's *articulated* inertia
//! `I^A` is its own plus what each child's subtree passes through its joint
//! (`I^a = I^A - U U^T / D` with `U = I^A S`, `D = S · U`), so the work is a bounded amount
//! per body (O(n)) where the tree's `L^T D L` of a long chain costs the sum of the depths
//! squared (O(n³) for a chain: its mass matrix is dense).
//!
//! - down the tree: twists `V_k`, the velocity-product accelerations `c_k = V_k ×m S_k u_k`,
//!   and each body's bias force `p_k = V_k ×* I_k V_k`;
//! - up it: `U_k`, `D_k`, `u_k = τ_k - S_k · p^A_k`, and the parent's `I^A`, `p^A` gain the
//!   child's `I^a`, `p^a = p^A + I^a c + U u / D` carried to its axes;
//! - down again: `a'_k = X_k a_parent + c_k`, `u'_k = (u_k - U_k · a'_k) / D_k`,
//!   `a_k = a'_k + S_k u'_k`, from the root's acceleration (gravity as `-g` on a fixed base;
//!   a free root's from its 6 × 6 articulated inertia, solved by [`tree_solve`]).

use super::bodies::Bodies;
use super::local::{Local, base_sizes};
use super::ltdl::tree_solve;
use super::spatial::{M3, Ring, Spatial, SpatialInertia, V3, add3, apply, matmul, transpose};
use kane_codegen::{Graph, NodeId};

/// A symmetric operator from twists to wrenches, in blocks: `n = A ω + B v`,
/// `f = B^T ω + C v` (a rigid body's inertia, or a subtree's articulated one).
#[derive(Clone, Copy)]
struct Articulated<T = NodeId> {
    a: M3<T>,
    b: M3<T>,
    c: M3<T>,
}

/// `[x]×`, the matrix of `x ×`.
fn skew<R: Ring>(g: &mut R, x: &V3<R::T>) -> M3<R::T> {
    let zero = g.int(0);
    let minus = x.map(|e| g.negative(e));
    [[zero, minus[2], x[1]], [x[2], zero, minus[0]], [minus[1], x[0], zero]]
}

fn add_m3<R: Ring>(g: &mut R, a: &M3<R::T>, b: &M3<R::T>) -> M3<R::T> {
    std::array::from_fn(|i| add3(g, &a[i], &b[i]))
}

fn sub_m3<R: Ring>(g: &mut R, a: &M3<R::T>, b: &M3<R::T>) -> M3<R::T> {
    std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let minus = g.negative(b[i][k]);
            g.sum(&[a[i][k], minus])
        })
    })
}

/// `x y^T k`.
fn outer<R: Ring>(g: &mut R, x: &V3<R::T>, y: &V3<R::T>, k: R::T) -> M3<R::T> {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let xy = g.product(x[i], y[j]);
            g.product(xy, k)
        })
    })
}

/// A symmetric matrix from its entries on and above the diagonal, `f(i, k)` for `i <= k`.
fn symmetric<R: Ring>(g: &mut R, mut f: impl FnMut(&mut R, usize, usize) -> R::T) -> M3<R::T> {
    let zero = g.int(0);
    let mut m = [[zero; 3]; 3];
    for i in 0..3 {
        for k in i..3 {
            m[i][k] = f(g, i, k);
            m[k][i] = m[i][k];
        }
    }
    m
}

/// `x x^T k`: symmetric, its upper half computed.
fn outer_symmetric<R: Ring>(g: &mut R, x: &V3<R::T>, k: R::T) -> M3<R::T> {
    symmetric(g, |g, i, j| {
        let xx = g.product(x[i], x[j]);
        g.product(xx, k)
    })
}

/// `m x m^T` for a symmetric `x`: symmetric, its upper half computed.
fn rotate_symmetric<R: Ring>(g: &mut R, m: &M3<R::T>, x: &M3<R::T>) -> M3<R::T> {
    let mx = matmul(g, m, x);
    symmetric(g, |g, i, k| {
        let terms: Vec<R::T> = (0..3).map(|j| g.product(mx[i][j], m[k][j])).collect();
        g.sum(&terms)
    })
}

impl<T: Copy> Articulated<T> {
    /// A rigid body's inertia: `A = I_O`, `B = [h]×`, `C = m 1`.
    fn rigid<R: Ring<T = T>>(g: &mut R, i: &SpatialInertia<T>) -> Self {
        let zero = g.int(0);
        let c = std::array::from_fn(|r| std::array::from_fn(|k| if r == k { i.mass } else { zero }));
        Articulated { a: i.about_origin, b: skew(g, &i.moment), c }
    }

    fn times<R: Ring<T = T>>(&self, g: &mut R, t: &Spatial<T>) -> Spatial<T> {
        let (aw, bv) = (apply(g, &self.a, &t.angular), apply(g, &self.b, &t.linear));
        let (btw, cv) = (apply(g, &transpose(&self.b), &t.angular), apply(g, &self.c, &t.linear));
        Spatial { angular: add3(g, &aw, &bv), linear: add3(g, &btw, &cv) }
    }

    /// `self - U U^T / D`, with `inverse = 1 / D`.
    fn minus_outer<R: Ring<T = T>>(&self, g: &mut R, u: &Spatial<T>, inverse: T) -> Self {
        let (aa, ab) = (outer_symmetric(g, &u.angular, inverse), outer(g, &u.angular, &u.linear, inverse));
        let cc = outer_symmetric(g, &u.linear, inverse);
        Articulated { a: sub_m3(g, &self.a, &aa), b: sub_m3(g, &self.b, &ab), c: sub_m3(g, &self.c, &cc) }
    }

    /// The operator in the parent's axes about its origin (child axes `m` in the parent's,
    /// child origin at `r`): with the blocks rotated, `X' = m X m^T`, and `E = [r]×`,
    /// `A = A' - B' E + E B'^T - E C' E`, `B = B' + E C'`, `C = C'`. `A` and `C` stay
    /// symmetric (`E B'^T = -(B' E)^T`, and `E C' E` is symmetric), so their upper halves are
    /// computed.
    fn to_parent<R: Ring<T = T>>(self, g: &mut R, m: &M3<T>, r: &V3<T>) -> Self {
        let (a, c) = (rotate_symmetric(g, m, &self.a), rotate_symmetric(g, m, &self.c));
        let mb = matmul(g, m, &self.b);
        let b = matmul(g, &mb, &transpose(m));
        let e = skew(g, r);
        let ec = matmul(g, &e, &c);
        let be = matmul(g, &b, &e);
        let a = symmetric(g, |g, i, k| {
            let ece: Vec<T> = (0..3).map(|j| g.product(ec[i][j], e[j][k])).collect();
            let ece = g.sum(&ece);
            let minus = [be[i][k], be[k][i], ece].map(|x| g.negative(x));
            g.sum(&[a[i][k], minus[0], minus[1], minus[2]])
        });
        Articulated { a, b: add_m3(g, &b, &ec), c }
    }
}

/// `a + b` with each component's operands kept whole ([`Graph::add_kept`]): for the running
/// totals passed from body to body, which are also used on their own.
fn kept(g: &mut Graph, a: &Spatial, b: &Spatial) -> Spatial {
    let mut sum = |x: &V3, y: &V3| -> V3 { std::array::from_fn(|i| g.add_kept([x[i], y[i]])) };
    Spatial { angular: sum(&a.angular, &b.angular), linear: sum(&a.linear, &b.linear) }
}

/// [`kept`] for articulated inertias.
fn kept_inertia(g: &mut Graph, a: &Articulated, b: &Articulated) -> Articulated {
    let mut sum =
        |x: &M3, y: &M3| -> M3 { std::array::from_fn(|i| std::array::from_fn(|k| g.add_kept([x[i][k], y[i][k]]))) };
    Articulated { a: sum(&a.a, &b.a), b: sum(&a.b, &b.b), c: sum(&a.c, &b.c) }
}

/// What the root's motion is: its twist, its acceleration with `u' = 0` (gravity as `-g`, in
/// its axes), and, for a free root, the wrench on it (force, then moment, in its axes).
pub(crate) struct Root {
    pub(crate) velocity: Spatial,
    pub(crate) acceleration: Spatial,
    pub(crate) wrench: Option<Spatial>,
}

/// `u'` by the articulated-body algorithm: `tau` is each joint's effort (with its damping),
/// in the joints' order; the free base's six accelerations first, as its speeds are.
pub(crate) fn accelerations(
    g: &mut Graph,
    bodies: &Bodies,
    local: &Local,
    u: &[NodeId],
    tau: &[NodeId],
    root: Root,
) -> Vec<NodeId> {
    let (nb, nj) = (base_sizes(bodies).0, bodies.joints.len());
    let ju = &u[nb..];
    let zero = Spatial::zero(g);
    let (mut inertia, mut bias) = (vec![None::<Articulated>; nj + 1], vec![zero; nj + 1]);
    let mut velocity = vec![root.velocity];
    let mut product = Vec::with_capacity(nj);
    let at = |g: &mut Graph, b: usize, v: &Spatial| {
        let Some(i) = &local.inertia[b] else { return (None, zero) };
        let h = i.times(g, v);
        (Some(Articulated::rigid(g, i)), v.cross_force(g, &h))
    };
    (inertia[0], bias[0]) = at(g, 0, &root.velocity);
    let mut received = super::kinematics::Received::new(root.velocity);
    for (k, j) in bodies.joints.iter().enumerate() {
        let su = local.subspace[k].scale(g, ju[k]);
        let carried = velocity[j.parent].to_child(g, &local.axes[k], &local.offset[k]);
        let v = carried.add(g, &su);
        product.push(received.velocity_product(g, j, carried, &v, &su));
        (inertia[k + 1], bias[k + 1]) = at(g, k + 1, &v);
        velocity.push(v);
    }
    let mut pass = Vec::with_capacity(nj);
    for (k, j) in bodies.joints.iter().enumerate().rev() {
        let s = local.subspace[k];
        let ia = inertia[k + 1].expect("every moving joint carries mass (checked before)");
        let big_u = ia.times(g, &s);
        let d = s.pair(g, &big_u);
        let one = g.int(1);
        let inverse = g.div(one, d);
        let sp = s.pair(g, &bias[k + 1]);
        let minus = g.neg(sp);
        let effort = g.add([tau[k], minus]);
        pass.push((big_u, inverse, effort));
        if j.parent == 0 && !bodies.floating {
            continue;
        }
        let reduced = ia.minus_outer(g, &big_u, inverse);
        let passed = reduced.times(g, &product[k]);
        let ratio = g.mul([effort, inverse]);
        let share = big_u.scale(g, ratio);
        let p = kept(g, &bias[k + 1], &passed);
        let p = kept(g, &p, &share);
        let (m, r) = (&local.axes[k], &local.offset[k]);
        let up = reduced.to_parent(g, m, r);
        inertia[j.parent] = Some(match inertia[j.parent] {
            Some(i) => kept_inertia(g, &i, &up),
            None => up,
        });
        let p = p.to_parent(g, m, r);
        bias[j.parent] = kept(g, &bias[j.parent], &p);
    }
    pass.reverse();
    let mut out = Vec::with_capacity(nb + nj);
    let mut acceleration = vec![root_acceleration(g, &root, inertia[0], bias[0], &mut out)];
    for (k, j) in bodies.joints.iter().enumerate() {
        let (big_u, inverse, effort) = pass[k];
        let carried = acceleration[j.parent].to_child(g, &local.axes[k], &local.offset[k]);
        let a = kept(g, &carried, &product[k]);
        let ua = big_u.pair(g, &a);
        let minus = g.neg(ua);
        let numerator = g.add([effort, minus]);
        let u_dot = g.mul([numerator, inverse]);
        out.push(u_dot);
        let su_dot = local.subspace[k].scale(g, u_dot);
        acceleration.push(kept(g, &a, &su_dot));
    }
    out
}

/// The root's acceleration (with gravity's `-g`): given on a fixed base; for a free one the
/// solution of `I^A a = f - p^A` (its 6 × 6 articulated inertia against the wrench on it),
/// whose six base accelerations (linear, then angular, without `-g`) go into `out`.
fn root_acceleration(
    g: &mut Graph,
    root: &Root,
    inertia: Option<Articulated>,
    bias: Spatial,
    out: &mut Vec<NodeId>,
) -> Spatial {
    let Some(wrench) = &root.wrench else { return root.acceleration };
    let inertia = inertia.expect("a free root carries mass (checked before)");
    let zero = g.int(0);
    let columns = super::crba::base_columns(g);
    let mut m = vec![zero; 36];
    for c in 0..6 {
        let f = inertia.times(g, &columns[c]);
        for r in 0..6 {
            m[r * 6 + c] = columns[r].pair(g, &f);
        }
    }
    let minus_bias = Spatial { angular: bias.angular.map(|x| g.neg(x)), linear: bias.linear.map(|x| g.neg(x)) };
    let net = wrench.add(g, &minus_bias);
    let rhs: Vec<NodeId> = columns.iter().map(|c| c.pair(g, &net)).collect();
    let chain: Vec<Option<usize>> = (0..6).map(|i: usize| i.checked_sub(1)).collect();
    let x = tree_solve(g, &chain, &m, &rhs);
    let a = Spatial { angular: [x[3], x[4], x[5]], linear: [x[0], x[1], x[2]] };
    // The base's own accelerations: the total's, without gravity's part.
    let minus_up = root.acceleration.linear.map(|x| g.neg(x));
    let linear = add3(g, &a.linear, &minus_up);
    out.extend(linear);
    out.extend(a.angular);
    a
}
