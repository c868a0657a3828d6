//! Spatial vectors on the code generator's graph, each in a body's own axes about its origin.
//!
//! A twist `(ω, v)` is a body's angular velocity and the velocity of its point at the
//! origin; a wrench `(n, f)` is a moment about the origin and a force. Their pairing
//! `ω·n + v·f` is the power. Between a parent's axes and a child's (child axes `M` in the
//! parent's, child origin at `r`), twists go down ([`Spatial::to_child`]) and wrenches and
//! inertias up ([`Spatial::to_parent`], [`Inertia::to_parent`]). In a body's own axes its
//! inertia, its joint's axis and the joint's place are the file's constants, and zeros fold
//! as the graph builds them (a product with `0` is `0`, a sum drops it), so an axis along
//! `z` or a right-angle `rpy` costs only its nonzero parts.

use kane_codegen::{Graph, NodeId};

/// A 3-vector of nodes.
pub(super) type V3 = [NodeId; 3];
/// A 3 × 3 matrix of nodes, row-major.
pub(super) type M3 = [[NodeId; 3]; 3];

pub(super) fn zero3(g: &mut Graph) -> V3 {
    let z = g.int(0);
    [z, z, z]
}

pub(super) fn add3(g: &mut Graph, a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| g.add([a[i], b[i]]))
}

pub(super) fn scale3(g: &mut Graph, k: NodeId, a: &V3) -> V3 {
    std::array::from_fn(|i| g.mul([k, a[i]]))
}

pub(super) fn dot(g: &mut Graph, a: &V3, b: &V3) -> NodeId {
    let terms: Vec<NodeId> = (0..3).map(|i| g.mul([a[i], b[i]])).collect();
    g.add(terms)
}

pub(super) fn cross(g: &mut Graph, a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let (p, q) = (g.mul([a[j], b[k]]), g.mul([a[k], b[j]]));
        let minus_q = g.neg(q);
        g.add([p, minus_q])
    })
}

/// `m v`.
pub(super) fn apply(g: &mut Graph, m: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| dot(g, &m[i], v))
}

/// `a b`.
pub(super) fn matmul(g: &mut Graph, a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let terms: Vec<NodeId> = (0..3).map(|l| g.mul([a[i][l], b[l][k]])).collect();
            g.add(terms)
        })
    })
}

/// `a^T`.
pub(super) fn transpose(a: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|k| a[k][i]))
}

/// A twist `(ω, v)` or a wrench `(n, f)`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Spatial {
    pub(super) angular: V3,
    pub(super) linear: V3,
}

impl Spatial {
    pub(super) fn zero(g: &mut Graph) -> Spatial {
        Spatial { angular: zero3(g), linear: zero3(g) }
    }

    pub(super) fn add(&self, g: &mut Graph, other: &Spatial) -> Spatial {
        Spatial { angular: add3(g, &self.angular, &other.angular), linear: add3(g, &self.linear, &other.linear) }
    }

    pub(super) fn scale(&self, g: &mut Graph, k: NodeId) -> Spatial {
        Spatial { angular: scale3(g, k, &self.angular), linear: scale3(g, k, &self.linear) }
    }

    /// The power of twist `self` on wrench `w`: `ω·n + v·f`.
    pub(super) fn pair(&self, g: &mut Graph, w: &Spatial) -> NodeId {
        let (a, b) = (dot(g, &self.angular, &w.angular), dot(g, &self.linear, &w.linear));
        g.add([a, b])
    }

    /// `self ×m m` for a twist `self` and a twist `m`: `(ω × ω', ω × v' + v × ω')`, the rate of
    /// a twist fixed in a body that moves with `self`.
    pub(super) fn cross_motion(&self, g: &mut Graph, m: &Spatial) -> Spatial {
        let angular = cross(g, &self.angular, &m.angular);
        let (a, b) = (cross(g, &self.angular, &m.linear), cross(g, &self.linear, &m.angular));
        Spatial { angular, linear: add3(g, &a, &b) }
    }

    /// The twist `self` of the parent's axes in the child's: `(M^T ω, M^T (v - r × ω))`.
    pub(super) fn to_child(self, g: &mut Graph, m: &M3, r: &V3) -> Spatial {
        let mt = transpose(m);
        let r_w = cross(g, r, &self.angular);
        let minus = r_w.map(|x| g.neg(x));
        let v = add3(g, &self.linear, &minus);
        Spatial { angular: apply(g, &mt, &self.angular), linear: apply(g, &mt, &v) }
    }

    /// The wrench `self` of the child's axes in the parent's, about the parent's origin:
    /// `(M n + r × M f, M f)`.
    pub(super) fn to_parent(self, g: &mut Graph, m: &M3, r: &V3) -> Spatial {
        let f = apply(g, m, &self.linear);
        let mn = apply(g, m, &self.angular);
        let r_f = cross(g, r, &f);
        Spatial { angular: add3(g, &mn, &r_f), linear: f }
    }

    /// `self ×* w` for a twist `self` and a wrench `w`: `(ω × n + v × f, ω × f)`, the rate of
    /// a wrench (a momentum) carried along by `self`.
    pub(super) fn cross_force(&self, g: &mut Graph, w: &Spatial) -> Spatial {
        let (a, b) = (cross(g, &self.angular, &w.angular), cross(g, &self.linear, &w.linear));
        Spatial { angular: add3(g, &a, &b), linear: cross(g, &self.angular, &w.linear) }
    }
}

/// A body's (or a subtree's) inertia about an origin, in some axes: mass `m`, first moment
/// `h = m c` and the inertia `I_O` about the origin (symmetric). Inertias in one frame add.
#[derive(Clone, Copy, Debug)]
pub(super) struct Inertia {
    pub(super) mass: NodeId,
    pub(super) moment: V3,
    pub(super) about_origin: M3,
}

impl Inertia {
    /// The inertia of the child's axes in the parent's, about the parent's origin: `h' = M h`,
    /// `m r + h'` and `M I_O M^T + (2 r·h' 1 - r h'^T - h' r^T) + m (|r|^2 1 - r r^T)`.
    pub(super) fn to_parent(self, g: &mut Graph, m: &M3, r: &V3) -> Inertia {
        let h = apply(g, m, &self.moment);
        let mi = matmul(g, m, &self.about_origin);
        let rotated = matmul(g, &mi, &transpose(m));
        let mr = scale3(g, self.mass, r);
        let (rh, rr) = (dot(g, r, &h), dot(g, r, r));
        let two_rh = g.scale(kane_codegen::Rational::integer(2), rh);
        let m_rr = g.mul([self.mass, rr]);
        let about_origin = std::array::from_fn(|i| {
            std::array::from_fn(|k| {
                let mut terms = vec![rotated[i][k]];
                for (a, b) in [(r[i], h[k]), (h[i], r[k]), (mr[i], r[k])] {
                    let p = g.mul([a, b]);
                    terms.push(g.neg(p));
                }
                if i == k {
                    terms.extend([two_rh, m_rr]);
                }
                g.add(terms)
            })
        });
        Inertia { mass: self.mass, moment: add3(g, &mr, &h), about_origin }
    }

    pub(super) fn add(&self, g: &mut Graph, other: &Inertia) -> Inertia {
        Inertia {
            mass: g.add([self.mass, other.mass]),
            moment: add3(g, &self.moment, &other.moment),
            about_origin: std::array::from_fn(|i| {
                std::array::from_fn(|k| g.add([self.about_origin[i][k], other.about_origin[i][k]]))
            }),
        }
    }

    /// The momentum of twist `t`: angular about `O` `I_O ω + h × v`, linear `m v + ω × h`.
    /// (For a twist's rate it is the inertia force's part without the velocity product.)
    pub(super) fn times(&self, g: &mut Graph, t: &Spatial) -> Spatial {
        let io_w = apply(g, &self.about_origin, &t.angular);
        let h_v = cross(g, &self.moment, &t.linear);
        let mv = scale3(g, self.mass, &t.linear);
        let w_h = cross(g, &t.angular, &self.moment);
        Spatial { angular: add3(g, &io_w, &h_v), linear: add3(g, &mv, &w_h) }
    }
}
