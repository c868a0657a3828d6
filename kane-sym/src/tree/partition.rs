//! A contact set's dependent speeds: which `m` of the tree's `n` speeds the set's `m`
//! constraints `J u = 0` determine, `u_D = A u_I` with `A = -J_D^{-1} J_I`.
//!
//! Chosen once, where the set is declared, by Gaussian elimination on `J` at a generic
//! configuration (a fixed pseudo-random one): row by row, in the set's order, the pivot is
//! the most preferred joint speed among those whose entry is at least a quarter of the row's
//! largest joint entry, deepest joints first; a free base's speeds only where no joint is
//! left to take the row: a quadruped's dependent speeds are its stance legs' joints and its base stays
//! independent, so `J_D` is block diagonal (a leg's Jacobian per foot) and singular only
//! where a leg is (stretched straight), the partition's toggle positions. A row with no
//! pivot left is a combination of the rows before it: the set is redundant and is refused,
//! the row named. Because each row's pivot is its own speed, `J_D` taken in this order has a
//! nonzero diagonal at the configuration, and [`super::constrained`] eliminates it in that
//! order on the graph.

use super::contact::Contact;
use super::kinematics::{frame_jacobians, poses, world};
use super::local::{base_sizes, local};
use super::model::Tree;
use super::recursive::declare;
use kane_codegen::{Graph, Var, VarKind};

/// The dependent speeds of a contact set, by index into the tree's speeds, in row order:
/// `dependent[r]` is the pivot of constraint row `r`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Partition {
    pub(crate) dependent: Vec<usize>,
}

/// A pivot smaller than this fraction of its row's largest entry is not taken while a larger
/// one is on offer: the preference for deep joints gives way to conditioning.
const PIVOT_FRACTION: f64 = 0.25;

/// A row whose entries left after elimination are below this fraction of its own largest
/// entry (at O(1) lengths and angles) is dependent: round-off of a few operations per entry
/// is 1e-15, an independent row's leftover O(1).
const DEPENDENT: f64 = 1e-9;

/// The partition of `contacts` (held at `links`) on `tree`, or the first dependent row:
/// `(contact, row name, what is wrong)`.
pub(crate) fn partition(
    tree: &Tree,
    contacts: &[Contact],
    links: &[usize],
) -> Result<Partition, (usize, &'static str, String)> {
    let jacobian = jacobian_at_generic_state(tree, links).map_err(|e| (0, "fx", e.to_string()))?;
    let bodies = tree.bodies();
    let n = base_sizes(&bodies).0 + bodies.joints.len();
    let preference = preference(tree, n);
    let nb = base_sizes(&bodies).0;
    let mut rows: Vec<(usize, &'static str, Vec<f64>)> = vec![];
    for (k, c) in contacts.iter().enumerate() {
        let block = &jacobian[k];
        for (r, name) in c.kind.row_names().iter().enumerate() {
            rows.push((k, name, block[r * n..(r + 1) * n].to_vec()));
        }
    }
    let mut dependent: Vec<usize> = vec![];
    let mut reduced: Vec<Vec<f64>> = vec![];
    for (k, name, row) in rows {
        let scale = row.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        let mut row = row;
        for (pivot_row, &col) in reduced.iter().zip(&dependent) {
            let factor = row[col] / pivot_row[col];
            row.iter_mut().zip(pivot_row).for_each(|(x, p)| *x -= factor * p);
        }
        if scale == 0.0 {
            return Err((k, name, "no joint moves the frame in this direction: the row constrains nothing".into()));
        }
        // The joints first, then a free base's speeds: their entries have other units (a
        // base's linear speed moves every frame by 1, a joint by its lever arm), so each
        // tier's pivot is weighed against its own tier only.
        let mut col = None;
        for tier in [&preference[..n - nb], &preference[n - nb..]] {
            let free = || tier.iter().copied().filter(|c| !dependent.contains(c));
            let largest = free().fold(0.0f64, |s, c| s.max(row[c].abs()));
            if largest > DEPENDENT * scale {
                col = free().find(|&c| row[c].abs() >= PIVOT_FRACTION * largest);
                break;
            }
        }
        let Some(col) = col else {
            let problem = "is a combination of the set's rows before it (at a generic configuration): the set is redundant, and its contact forces would not be unique";
            return Err((k, name, problem.into()));
        };
        dependent.push(col);
        reduced.push(row);
    }
    Ok(Partition { dependent })
}

/// The tree's speeds, most preferred first: joints by depth (deepest first, later before
/// earlier among equals), then a free base's six.
fn preference(tree: &Tree, n: usize) -> Vec<usize> {
    let bodies = tree.bodies();
    let nb = base_sizes(&bodies).0;
    let mut depth = vec![0usize; bodies.joints.len()];
    for (k, j) in bodies.joints.iter().enumerate() {
        depth[k] = if j.parent == 0 { 1 } else { depth[j.parent - 1] + 1 };
    }
    let mut joints: Vec<usize> = (0..bodies.joints.len()).collect();
    joints.sort_by_key(|&k| (std::cmp::Reverse(depth[k]), std::cmp::Reverse(k)));
    let mut order: Vec<usize> = joints.into_iter().map(|k| nb + k).collect();
    order.extend(0..nb);
    debug_assert_eq!(order.len(), n);
    order
}

/// Each contact link's Jacobian (`6 × n` row-major, linear rows first, world axes) at a fixed
/// pseudo-random configuration: joint angles in ±1.2, a free base turned by a unit quaternion.
fn jacobian_at_generic_state(tree: &Tree, links: &[usize]) -> crate::error::Result<Vec<Vec<f64>>> {
    let bodies = tree.bodies();
    let mut g = Graph::new();
    let vars = declare(&mut g, &bodies, &[], None);
    let kin = local(&mut g, &bodies, &vars.q, &vars.parameters)?;
    let (rotation, origin) = world(&mut g, &bodies, &kin);
    let poses = poses(&mut g, &bodies, links, &rotation, &origin)?;
    let jacobians = frame_jacobians(&mut g, &bodies, &kin, links, (&rotation, &origin), &poses);
    let q = generic_configuration(vars.q.len(), bodies.floating);
    let values = g.eval(&jacobians, &|v: Var| if v.kind == VarKind::Coordinate { q[v.index] } else { 0.0 });
    Ok(values.chunks(values.len() / links.len().max(1)).map(<[f64]>::to_vec).collect())
}

/// `nq` coordinates in ±1.2 from a fixed xorshift sequence, a free base's quaternion made unit.
pub(crate) fn generic_configuration(nq: usize, floating: bool) -> Vec<f64> {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut q: Vec<f64> = (0..nq)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            -1.2 + 2.4 * ((state >> 11) as f64 / (1u64 << 53) as f64)
        })
        .collect();
    if floating {
        let quaternion = super::quaternion::COORDINATES;
        let norm = quaternion.iter().map(|&i| q[i] * q[i]).sum::<f64>().sqrt();
        quaternion.iter().for_each(|&i| q[i] /= norm);
    }
    q
}
