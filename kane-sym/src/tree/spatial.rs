//! Spatial vectors, each in a body's own axes about its origin, in one algebra written once
//! over a [`Ring`]: the code generator's graph (nodes, for the generated code) or `f64`
//! ([`Real`]: numbers at a state, for the checks before a derivation).
//!
//! A twist `(ω, v)` is a body's angular velocity and the velocity of its point at the
//! origin; a wrench `(n, f)` is a moment about the origin and a force. Their pairing
//! `ω·n + v·f` is the power. Between a parent's axes and a child's (child axes `M` in the
//! parent's, child origin at `r`), twists go down ([`Spatial::to_child`]) and wrenches and
//! inertias up ([`Spatial::to_parent`], [`SpatialInertia::to_parent`]). In a body's own axes its
//! inertia, its joint's axis and the joint's place are the file's constants, and zeros fold
//! as the graph builds them (a product with `0` is `0`, a sum drops it), so an axis along
//! `z` or a right-angle `rpy` costs only its nonzero parts.

use kane_codegen::{Graph, NodeId};

/// The arithmetic the algebra is written in.
pub(crate) trait Ring {
    /// A scalar: a graph node, or a number.
    type T: Copy;
    fn int(&mut self, n: i64) -> Self::T;
    fn sum(&mut self, terms: &[Self::T]) -> Self::T;
    fn product(&mut self, a: Self::T, b: Self::T) -> Self::T;
    fn negative(&mut self, a: Self::T) -> Self::T;
    fn double(&mut self, a: Self::T) -> Self::T;
    fn quotient(&mut self, a: Self::T, b: Self::T) -> Self::T;
    /// The model's exact number `x`: a graph constant, or its `f64`.
    fn constant(&mut self, x: &crate::exact::Exact) -> crate::error::Result<Self::T>;
}

/// Symbolic: each operation a node of the graph (constants fold, equal nodes are one).
impl Ring for Graph {
    type T = NodeId;
    fn int(&mut self, n: i64) -> NodeId {
        Graph::int(self, i128::from(n))
    }
    fn sum(&mut self, terms: &[NodeId]) -> NodeId {
        self.add(terms.iter().copied())
    }
    fn product(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.mul([a, b])
    }
    fn negative(&mut self, a: NodeId) -> NodeId {
        self.neg(a)
    }
    fn double(&mut self, a: NodeId) -> NodeId {
        self.scale(kane_codegen::Rational::integer(2), a)
    }
    fn quotient(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.div(a, b)
    }
    fn constant(&mut self, x: &crate::exact::Exact) -> crate::error::Result<NodeId> {
        x.node(self)
    }
}

/// Numbers: the same algebra evaluated at once, in `f64`.
pub(super) struct Real;

impl Ring for Real {
    type T = f64;
    fn int(&mut self, n: i64) -> f64 {
        n as f64
    }
    fn sum(&mut self, terms: &[f64]) -> f64 {
        terms.iter().sum()
    }
    fn product(&mut self, a: f64, b: f64) -> f64 {
        a * b
    }
    fn negative(&mut self, a: f64) -> f64 {
        -a
    }
    fn double(&mut self, a: f64) -> f64 {
        2.0 * a
    }
    fn quotient(&mut self, a: f64, b: f64) -> f64 {
        a / b
    }
    fn constant(&mut self, x: &crate::exact::Exact) -> crate::error::Result<f64> {
        Ok(x.to_f64())
    }
}

/// A 3-vector of nodes (or of another ring's scalars).
pub(super) type V3<T = NodeId> = [T; 3];
/// A 3 × 3 matrix of nodes (or of another ring's scalars), row-major.
pub(super) type M3<T = NodeId> = [[T; 3]; 3];

pub(super) fn zero3<R: Ring>(g: &mut R) -> V3<R::T> {
    let z = g.int(0);
    [z, z, z]
}

pub(super) fn add3<R: Ring>(g: &mut R, a: &V3<R::T>, b: &V3<R::T>) -> V3<R::T> {
    std::array::from_fn(|i| g.sum(&[a[i], b[i]]))
}

pub(super) fn scale3<R: Ring>(g: &mut R, k: R::T, a: &V3<R::T>) -> V3<R::T> {
    std::array::from_fn(|i| g.product(k, a[i]))
}

pub(super) fn dot<R: Ring>(g: &mut R, a: &V3<R::T>, b: &V3<R::T>) -> R::T {
    let terms: Vec<R::T> = (0..3).map(|i| g.product(a[i], b[i])).collect();
    g.sum(&terms)
}

pub(super) fn cross<R: Ring>(g: &mut R, a: &V3<R::T>, b: &V3<R::T>) -> V3<R::T> {
    std::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let (p, q) = (g.product(a[j], b[k]), g.product(a[k], b[j]));
        let minus_q = g.negative(q);
        g.sum(&[p, minus_q])
    })
}

/// `m v`.
pub(super) fn apply<R: Ring>(g: &mut R, m: &M3<R::T>, v: &V3<R::T>) -> V3<R::T> {
    std::array::from_fn(|i| dot(g, &m[i], v))
}

/// `a b`.
pub(super) fn matmul<R: Ring>(g: &mut R, a: &M3<R::T>, b: &M3<R::T>) -> M3<R::T> {
    std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let terms: Vec<R::T> = (0..3).map(|l| g.product(a[i][l], b[l][k])).collect();
            g.sum(&terms)
        })
    })
}

/// `a^T`.
pub(super) fn transpose<T: Copy>(a: &M3<T>) -> M3<T> {
    std::array::from_fn(|i| std::array::from_fn(|k| a[k][i]))
}

/// A twist `(ω, v)` or a wrench `(n, f)`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Spatial<T = NodeId> {
    pub(super) angular: V3<T>,
    pub(super) linear: V3<T>,
}

impl<T: Copy> Spatial<T> {
    pub(super) fn zero<R: Ring<T = T>>(g: &mut R) -> Self {
        Spatial { angular: zero3(g), linear: zero3(g) }
    }

    pub(super) fn add<R: Ring<T = T>>(&self, g: &mut R, other: &Self) -> Self {
        Spatial { angular: add3(g, &self.angular, &other.angular), linear: add3(g, &self.linear, &other.linear) }
    }

    pub(super) fn scale<R: Ring<T = T>>(&self, g: &mut R, k: T) -> Self {
        Spatial { angular: scale3(g, k, &self.angular), linear: scale3(g, k, &self.linear) }
    }

    /// The power of twist `self` on wrench `w`: `ω·n + v·f`.
    pub(super) fn pair<R: Ring<T = T>>(&self, g: &mut R, w: &Self) -> T {
        let (a, b) = (dot(g, &self.angular, &w.angular), dot(g, &self.linear, &w.linear));
        g.sum(&[a, b])
    }

    /// `self ×m m` for a twist `self` and a twist `m`: `(ω × ω', ω × v' + v × ω')`, the rate of
    /// a twist fixed in a body that moves with `self`.
    pub(super) fn cross_motion<R: Ring<T = T>>(&self, g: &mut R, m: &Self) -> Self {
        let angular = cross(g, &self.angular, &m.angular);
        let (a, b) = (cross(g, &self.angular, &m.linear), cross(g, &self.linear, &m.angular));
        Spatial { angular, linear: add3(g, &a, &b) }
    }

    /// The twist `self` of the parent's axes in the child's: `(M^T ω, M^T (v - r × ω))`.
    pub(super) fn to_child<R: Ring<T = T>>(self, g: &mut R, m: &M3<T>, r: &V3<T>) -> Self {
        let mt = transpose(m);
        let r_w = cross(g, r, &self.angular);
        let minus = r_w.map(|x| g.negative(x));
        let v = add3(g, &self.linear, &minus);
        Spatial { angular: apply(g, &mt, &self.angular), linear: apply(g, &mt, &v) }
    }

    /// The wrench `self` of the child's axes in the parent's, about the parent's origin:
    /// `(M n + r × M f, M f)`.
    pub(super) fn to_parent<R: Ring<T = T>>(self, g: &mut R, m: &M3<T>, r: &V3<T>) -> Self {
        let f = apply(g, m, &self.linear);
        let mn = apply(g, m, &self.angular);
        let r_f = cross(g, r, &f);
        Spatial { angular: add3(g, &mn, &r_f), linear: f }
    }

    /// `self ×* w` for a twist `self` and a wrench `w`: `(ω × n + v × f, ω × f)`, the rate of
    /// a wrench (a momentum) carried along by `self`.
    pub(super) fn cross_force<R: Ring<T = T>>(&self, g: &mut R, w: &Self) -> Self {
        let (a, b) = (cross(g, &self.angular, &w.angular), cross(g, &self.linear, &w.linear));
        Spatial { angular: add3(g, &a, &b), linear: cross(g, &self.angular, &w.linear) }
    }
}

/// A body's (or a subtree's) inertia about an origin, in some axes: mass `m`, first moment
/// `h = m c` and the inertia `I_O` about the origin (symmetric). Inertias in one frame add.
#[derive(Clone, Copy, Debug)]
pub(super) struct SpatialInertia<T = NodeId> {
    pub(super) mass: T,
    pub(super) moment: V3<T>,
    pub(super) about_origin: M3<T>,
}

impl<T: Copy> SpatialInertia<T> {
    /// The inertia of the child's axes in the parent's, about the parent's origin: `h' = M h`,
    /// `m r + h'` and `M I_O M^T + (2 r·h' 1 - r h'^T - h' r^T) + m (|r|^2 1 - r r^T)`.
    pub(super) fn to_parent<R: Ring<T = T>>(self, g: &mut R, m: &M3<T>, r: &V3<T>) -> Self {
        let h = apply(g, m, &self.moment);
        let mi = matmul(g, m, &self.about_origin);
        let rotated = matmul(g, &mi, &transpose(m));
        let mr = scale3(g, self.mass, r);
        let (rh, rr) = (dot(g, r, &h), dot(g, r, r));
        let two_rh = g.double(rh);
        let m_rr = g.product(self.mass, rr);
        let about_origin = std::array::from_fn(|i| {
            std::array::from_fn(|k| {
                let mut terms = vec![rotated[i][k]];
                for (a, b) in [(r[i], h[k]), (h[i], r[k]), (mr[i], r[k])] {
                    let p = g.product(a, b);
                    terms.push(g.negative(p));
                }
                if i == k {
                    terms.extend([two_rh, m_rr]);
                }
                g.sum(&terms)
            })
        });
        SpatialInertia { mass: self.mass, moment: add3(g, &mr, &h), about_origin }
    }

    pub(super) fn add<R: Ring<T = T>>(&self, g: &mut R, other: &Self) -> Self {
        SpatialInertia {
            mass: g.sum(&[self.mass, other.mass]),
            moment: add3(g, &self.moment, &other.moment),
            about_origin: std::array::from_fn(|i| {
                std::array::from_fn(|k| g.sum(&[self.about_origin[i][k], other.about_origin[i][k]]))
            }),
        }
    }

    /// The momentum of twist `t`: angular about `O` `I_O ω + h × v`, linear `m v + ω × h`.
    /// (For a twist's rate it is the inertia force's part without the velocity product.)
    pub(super) fn times<R: Ring<T = T>>(&self, g: &mut R, t: &Spatial<T>) -> Spatial<T> {
        let io_w = apply(g, &self.about_origin, &t.angular);
        let h_v = cross(g, &self.moment, &t.linear);
        let mv = scale3(g, self.mass, &t.linear);
        let w_h = cross(g, &t.angular, &self.moment);
        Spatial { angular: add3(g, &io_w, &h_v), linear: add3(g, &mv, &w_h) }
    }
}
