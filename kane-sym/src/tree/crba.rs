//! The composite inertias: the mass matrix `M_rs = S_r · (I^c_s S_s)`, with `I^c_s` the
//! inertia of `s`'s subtree (summed from the leaves up), for `r` on the path from the root to
//! `s`, zero for joints on different branches. Written over a [`Ring`]: on the graph for the
//! generated `mass_matrix` and `u'`, in `f64` for the checks before a derivation.

use super::bodies::Bodies;
use super::local::{Local, base_sizes};
use super::ltdl::TreeMatrix;
use super::spatial::{Ring, Spatial, SpatialInertia};

/// The free base's six unit twists, in the order of its speeds: `v_x, v_y, v_z, ω_x, ω_y, ω_z`.
pub(crate) fn base_columns<R: Ring>(g: &mut R) -> [Spatial<R::T>; 6] {
    let (zero, one) = (g.int(0), g.int(1));
    let unit = |i: usize| std::array::from_fn(|k| if k == i { one } else { zero });
    std::array::from_fn(|c| {
        if c < 3 {
            Spatial { angular: [zero; 3], linear: unit(c) }
        } else {
            Spatial { angular: unit(c - 3), linear: [zero; 3] }
        }
    })
}

/// `M` row-major: `M_rs = S_r · (I^c_s S_s)`, the wrench carried from `s`'s axes up to `r`'s,
/// for `r` an ancestor of `s` or `s` itself.
pub(crate) fn mass_matrix<R: Ring>(g: &mut R, bodies: &Bodies, local: &Local<R::T>) -> Vec<R::T> {
    let zero = g.int(0);
    mass_matrix_on_tree(g, bodies, local).dense(zero)
}

/// [`mass_matrix`]'s entries that are not zero by the tree's structure, kept as the tree's
/// `L^T D L` reads them ([`TreeMatrix`]): what the checks before a derivation evaluate.
pub(crate) fn mass_matrix_on_tree<R: Ring>(g: &mut R, bodies: &Bodies, local: &Local<R::T>) -> TreeMatrix<R::T> {
    let (nb, nj) = (base_sizes(bodies).0, bodies.joints.len());
    let n = nb + nj;
    let zero = g.int(0);
    let mut composite: Vec<Option<SpatialInertia<R::T>>> = local.inertia.clone();
    for (k, j) in bodies.joints.iter().enumerate().rev() {
        if let Some(c) = composite[k + 1] {
            let up = c.to_parent(g, &local.axes[k], &local.offset[k]);
            composite[j.parent] = Some(match composite[j.parent] {
                Some(p) => p.add(g, &up),
                None => up,
            });
        }
    }
    let base = base_columns(g);
    let mut m = TreeMatrix::new(&super::ltdl::parents(bodies), zero);
    debug_assert_eq!(m.len(), n);
    let mut set = |row: usize, col: usize, entry: R::T| m.set(row, col, entry);
    for s in 0..nj {
        let Some(ic) = composite[s + 1] else { continue };
        let mut f = ic.times(g, &local.subspace[s]);
        set(nb + s, nb + s, local.subspace[s].pair(g, &f));
        let mut j = s;
        while let Some(parent) = bodies.joints[j].parent.checked_sub(1) {
            f = f.to_parent(g, &local.axes[j], &local.offset[j]);
            set(nb + parent, nb + s, local.subspace[parent].pair(g, &f));
            j = parent;
        }
        if bodies.floating {
            f = f.to_parent(g, &local.axes[j], &local.offset[j]);
            for (r, column) in base.iter().enumerate() {
                set(r, nb + s, column.pair(g, &f));
            }
        }
    }
    if let (true, Some(ic)) = (bodies.floating, composite[0]) {
        for c in 0..6 {
            let f = ic.times(g, &base[c]);
            for r in 0..=c {
                set(r, c, base[r].pair(g, &f));
            }
        }
    }
    m
}
