//! A contact set's `u'` on the graph, in closed form: the paper's `T u' = rhs` solved by its
//! structure, with the tree's sparsity kept.
//!
//! The constraint rows of `T` give `u_D' = A u_I' + e` (`e = -J_D^{-1} J' u`, shifted by the
//! caller for Baumgarte's form), so `u' = C u_I' + [0; e]` with `C = [I; A]` and the rest of
//! `T`, `A2 M u' = A2 f` (`A2 = C^T`, `f = F - L`), becomes
//! `K u_I' = C^T (f - M [0; e])` with `K = C^T M C`, symmetric positive definite. `K` keeps the
//! tree's pattern over the independent speeds: `K_ij` is nonzero only if one of `i`, `j` is an
//! ancestor of the other (`A_ri` is nonzero only for an ancestor `i` of contact `r`'s frame,
//! and so is `u_D`'s pivot; `M` couples only ancestors), so the tree's `L^T D L`
//! ([`super::ltdl::tree_solve`]) over the independent speeds, each speed's parent its nearest
//! independent ancestor, solves it without fill-in: a humanoid on two soles pays for its
//! arms and torso what the free tree pays, not a dense `p × p` solve. Near a toggle position
//! of the partition `A` is large and `K` holds it squared, so the solution is refined once
//! against Kane's equations themselves, the residual `C^T (f - M u')` (no squares of `A`),
//! solved again with the same factors (the graph shares them).

use super::ltdl::tree_solve;
use kane_codegen::{Graph, NodeId};

/// A solve's result: `u` in the order `[u_I; u_D]`, and the residual of Kane's equations at
/// it, `f - M u` (the tree's order of speeds: zero along `C`, the constraints' generalized
/// forces across it).
pub(crate) struct Solved {
    pub(crate) u: Vec<NodeId>,
    pub(crate) residual: Vec<NodeId>,
}

/// What the reduction reads: `M` (row-major, the tree's speeds), `f = w - bias`, `A` (`m × p`),
/// the independent and dependent speeds (the latter in row order), and each speed's parent.
pub(crate) struct Reduction<'a> {
    pub(crate) mass: &'a [NodeId],
    pub(crate) force: &'a [NodeId],
    pub(crate) a: &'a [Vec<NodeId>],
    pub(crate) independent: &'a [usize],
    pub(crate) dependent: &'a [usize],
    pub(crate) parents: &'a [Option<usize>],
}

impl Reduction<'_> {
    /// `u'` in the order `[u_I; u_D]`, for the constraints' right-hand side `e`, with Kane's
    /// residual there, `f - M u'`: `-F^c` (Eq. 96), what the contact forces are formed from.
    pub(crate) fn accelerations(&self, g: &mut Graph, e: &[NodeId]) -> Solved {
        self.solve(g, self.force, e)
    }

    /// The speeds just after a plastic impact onto the set's constraints, from `before` (the
    /// tree's order), in the order `[u_I; u_D]`: the closest consistent speeds in the inertia
    /// metric, `min (u+ - u-)^T M (u+ - u-)` with `J u+ = 0`, so `u+ = C x` with
    /// `C^T M C x = C^T M u-` (kinetic energy is lost, never gained); the residual is
    /// `M (u- - u+)`, minus the impulse's generalized momentum.
    pub(crate) fn impact(&self, g: &mut Graph, before: &[NodeId]) -> Solved {
        let n = self.force.len();
        let momentum: Vec<NodeId> = (0..n).map(|row| self.mass_times(g, row, before)).collect();
        let zero = vec![g.int(0); self.dependent.len()];
        self.solve(g, &momentum, &zero)
    }

    /// `(M x)_row`, structural zeros skipped.
    pub(crate) fn mass_times(&self, g: &mut Graph, row: usize, x: &[NodeId]) -> NodeId {
        let n = x.len();
        let mut terms = vec![];
        for (col, &v) in x.iter().enumerate() {
            if !super::inverse::is_zero(g, self.mass[row * n + col]) {
                terms.push(g.mul([self.mass[row * n + col], v]));
            }
        }
        g.add_kept(terms)
    }

    /// `u = C x + [0; e]` with `C^T M C x = C^T (f - M [0; e])`, refined once against
    /// `C^T (f - M u)`, in the order `[u_I; u_D]`, with the residual at the refined `u`. `M u`
    /// is `(M C) x + M [0; e]`, so the residuals need `M C` (formed for `K` already) and
    /// `M [0; e]` once, and the refined one follows from the first by `- (M C) dx`: no product
    /// with the whole of `M` after the factors.
    pub(crate) fn solve(&self, g: &mut Graph, f: &[NodeId], e: &[NodeId]) -> Solved {
        let (n, p) = (f.len(), self.independent.len());
        let mc = self.mass_times_c(g);
        let mut k = Vec::with_capacity(p * p);
        for i in 0..p {
            for j in 0..p {
                k.push(self.c_transpose(g, i, &|r| mc[r][j]));
            }
        }
        let parents = self.solve_order(g, &k);
        let mut offset = vec![g.int(0); n];
        for (r, &d) in self.dependent.iter().enumerate() {
            offset[d] = e[r];
        }
        // `v - (M C) x` row by row, structural zeros skipped.
        let less_mc = |g: &mut Graph, v: &[NodeId], x: &[NodeId]| -> Vec<NodeId> {
            (0..n)
                .map(|row| {
                    let nonzero: Vec<usize> = (0..p)
                        .filter(|&j| !super::inverse::is_zero(g, mc[row][j]) && !super::inverse::is_zero(g, x[j]))
                        .collect();
                    let products: Vec<NodeId> = nonzero.into_iter().map(|j| g.mul([mc[row][j], x[j]])).collect();
                    let product = g.add_kept(products);
                    let minus = g.neg(product);
                    g.add_kept([v[row], minus])
                })
                .collect()
        };
        let reduced = |g: &mut Graph, v: &[NodeId]| -> Vec<NodeId> {
            (0..p).map(|i| self.c_transpose(g, i, &|s| v[s])).collect()
        };
        let first: Vec<NodeId> = (0..n)
            .map(|row| {
                let m_offset = self.mass_times(g, row, &offset);
                let minus = g.neg(m_offset);
                g.add_kept([f[row], minus])
            })
            .collect();
        let rhs = reduced(g, &first);
        let x = tree_solve(g, &parents, &k, &rhs);
        let r = less_mc(g, &first, &x);
        let rhs = reduced(g, &r);
        let dx = tree_solve(g, &parents, &k, &rhs);
        let x: Vec<NodeId> = x.iter().zip(&dx).map(|(&a, &b)| g.add_kept([a, b])).collect();
        let full = self.expand(g, &x, e);
        let residual = less_mc(g, &r, &dx);
        Solved { u: self.independent.iter().chain(self.dependent).map(|&s| full[s]).collect(), residual }
    }

    /// `(C^T v)_i = v[I_i] + Σ_r A_ri v[D_r]` for `v` given by the tree's speed.
    pub(crate) fn c_transpose(&self, g: &mut Graph, i: usize, v: &dyn Fn(usize) -> NodeId) -> NodeId {
        let mut terms = vec![v(self.independent[i])];
        for (r, &d) in self.dependent.iter().enumerate() {
            if !super::inverse::is_zero(g, self.a[r][i]) {
                terms.push(g.mul([self.a[r][i], v(d)]));
            }
        }
        g.add_kept(terms)
    }

    /// `M C`, by the tree's speed (rows) and independent speed (columns).
    fn mass_times_c(&self, g: &mut Graph) -> Vec<Vec<NodeId>> {
        let n = self.force.len();
        (0..n)
            .map(|row| {
                (0..self.independent.len())
                    .map(|j| {
                        let mut terms = vec![self.mass[row * n + self.independent[j]]];
                        for (r, &d) in self.dependent.iter().enumerate() {
                            if !super::inverse::is_zero(g, self.a[r][j]) {
                                terms.push(g.mul([self.mass[row * n + d], self.a[r][j]]));
                            }
                        }
                        g.add_kept(terms)
                    })
                    .collect()
            })
            .collect()
    }

    /// Every speed of the tree from `u_I' = x`: `u_D' = A x + e`.
    fn expand(&self, g: &mut Graph, x: &[NodeId], e: &[NodeId]) -> Vec<NodeId> {
        let mut full = vec![g.int(0); self.force.len()];
        for (i, &s) in self.independent.iter().enumerate() {
            full[s] = x[i];
        }
        for (r, &d) in self.dependent.iter().enumerate() {
            let mut terms = vec![e[r]];
            for (i, &xi) in x.iter().enumerate() {
                if !super::inverse::is_zero(g, self.a[r][i]) {
                    terms.push(g.mul([self.a[r][i], xi]));
                }
            }
            full[d] = g.add_kept(terms);
        }
        full
    }

    /// The parents the `L^T D L` of `k` is taken over: the tree's among the independent speeds
    /// when `k` keeps the tree's pattern (contacts with the ground), else a chain, a dense
    /// factorization (a loop closure couples its two branches).
    fn solve_order(&self, g: &Graph, k: &[NodeId]) -> Vec<Option<usize>> {
        let p = self.independent.len();
        let parents = self.independent_parents();
        let ancestor = |a: usize, b: usize| {
            let mut up = Some(b);
            while let Some(x) = up {
                if x == a {
                    return true;
                }
                up = parents[x];
            }
            false
        };
        let tree = (0..p)
            .all(|i| (0..p).all(|j| super::inverse::is_zero(g, k[i * p + j]) || ancestor(i, j) || ancestor(j, i)));
        if tree { parents } else { (0..p).map(|i| i.checked_sub(1)).collect() }
    }

    /// Each independent speed's parent among the independent speeds: its nearest independent
    /// ancestor in the tree.
    fn independent_parents(&self) -> Vec<Option<usize>> {
        let at = |s: usize| self.independent.iter().position(|&i| i == s);
        self.independent
            .iter()
            .map(|&s| {
                let mut up = self.parents[s];
                while let Some(a) = up {
                    if let Some(i) = at(a) {
                        return Some(i);
                    }
                    up = self.parents[a];
                }
                None
            })
            .collect()
    }
}
