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
//! nonzero diagonal at the configuration ([`super::inverse`] inverts it by blocks, and
//! eliminates in that order only a block too large for its adjugate).

use super::bodies::Bodies;
use super::contact::{Contact, constraint_rows};
use super::local::{base_sizes, local};
use super::recursive::declare;
use kane_codegen::{Graph, Var, VarKind};

/// The constraint rows a contact set keeps (`(contact, row)`, in order: a row no joint moves
/// is left out) and their dependent speeds, by index into the tree's speeds: `dependent[r]` is
/// the pivot of kept row `r`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Partition {
    pub(crate) rows: Vec<(usize, usize)>,
    pub(crate) dependent: Vec<usize>,
}

/// A pivot smaller than this fraction of its row's largest entry is not taken while a larger
/// one is on offer: the preference for deep joints gives way to conditioning.
const PIVOT_FRACTION: f64 = 0.25;

/// A row whose entries left after elimination are below this fraction of its own largest
/// entry (at O(1) lengths and angles) is dependent: round-off of a few operations per entry
/// is 1e-15, an independent row's leftover O(1).
const DEPENDENT: f64 = 1e-9;

/// A row whose entries are all below this fraction of the set's largest is one no joint
/// moves (a planar mechanism's out-of-plane rows are exactly zero; round-off would be 1e-16).
pub(crate) const NO_MOTION: f64 = 1e-12;

/// What is wrong with a set: the contact, the row if it is one row, the problem.
pub(crate) type Refusal = (usize, Option<&'static str>, String);

/// The partition of `contacts` (held at `links`) on the tree's `bodies`, or the first problem. The rows of
/// contact `spare`, if given, prefer the opposite way (a free base's speeds first, then the
/// shallowest joints): that partition's toggle positions are not where the contact's own leg
/// folds or stretches, so it can take over there. The speeds `driven` (actuated joints') are
/// never pivots: a row that only they could take is refused.
pub(crate) fn partition(
    bodies: &Bodies,
    contacts: &[Contact],
    links: &[(usize, Option<usize>)],
    spare: Option<usize>,
    driven: &[usize],
) -> Result<Partition, Refusal> {
    let jacobian = rows_at_generic_state(bodies, contacts, links).map_err(|e| (0, None, e.to_string()))?;
    let (nb, n) = (base_sizes(bodies).0, base_sizes(bodies).0 + bodies.joints.len());
    let preference = preference(bodies, n);
    let largest = jacobian.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
    let mut candidates: Vec<(usize, usize, &Vec<f64>)> = vec![];
    let mut at = 0;
    for (k, c) in contacts.iter().enumerate() {
        let moved: Vec<usize> =
            (0..c.kind.rows()).filter(|&r| jacobian[at + r].iter().any(|x| x.abs() > NO_MOTION * largest)).collect();
        if moved.is_empty() {
            let problem = "no joint moves the frame relative to what holds it: the contact constrains nothing";
            return Err((k, None, problem.into()));
        }
        candidates.extend(moved.into_iter().map(|r| (k, r, &jacobian[at + r])));
        at += c.kind.rows();
    }
    let mut kept: Vec<(usize, usize)> = vec![];
    let (mut dependent, mut reduced): (Vec<usize>, Vec<Vec<f64>>) = (vec![], vec![]);
    for (k, r, row) in candidates {
        let name = contacts[k].kind.row_names()[r];
        let scale = row.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        let mut row = row.clone();
        for (pivot_row, &col) in reduced.iter().zip(&dependent) {
            let factor = row[col] / pivot_row[col];
            row.iter_mut().zip(pivot_row).for_each(|(x, p)| *x -= factor * p);
        }
        // The joints first, then a free base's speeds: their entries have other units (a
        // base's linear speed moves every frame by 1, a joint by its lever arm), so each
        // tier's pivot is weighed against its own tier only.
        let mut col = None;
        let reversed: Vec<usize> = preference[..n - nb].iter().rev().copied().collect();
        let tiers: [&[usize]; 2] = if spare == Some(k) {
            [&preference[n - nb..], &reversed]
        } else {
            [&preference[..n - nb], &preference[n - nb..]]
        };
        for tier in tiers {
            let free = || tier.iter().copied().filter(|c| !dependent.contains(c) && !driven.contains(c));
            let largest = free().fold(0.0f64, |s, c| s.max(row[c].abs()));
            if largest > DEPENDENT * scale {
                col = free().find(|&c| row[c].abs() >= PIVOT_FRACTION * largest);
                break;
            }
        }
        let Some(col) = col else {
            // (Actuated speeds are never pivots, so none of them is among `dependent`.)
            if driven.iter().any(|&c| row[c].abs() > DEPENDENT * scale) {
                let problem = "can be held only by moving an actuated joint as a dependent speed: the actuated joints cannot all be driven independently under this set (name fewer, or others)";
                return Err((k, Some(name), problem.into()));
            }
            let problem = "is a combination of the set's rows before it (at a generic configuration): the set is redundant, and its contact forces would not be unique";
            return Err((k, Some(name), problem.into()));
        };
        kept.push((k, r));
        dependent.push(col);
        reduced.push(row);
    }
    Ok(Partition { rows: kept, dependent })
}

/// The tree's speeds, most preferred first: joints by depth (deepest first, later before
/// earlier among equals), then a free base's six.
fn preference(bodies: &Bodies, n: usize) -> Vec<usize> {
    let nb = base_sizes(bodies).0;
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

/// Every row of the set's `J` ([`constraint_rows`]) at a generic configuration (a fixed
/// pseudo-random one: joint angles in ±1.2, a free base turned by a unit quaternion) that
/// closes the set's loops: a closure's rows can be independent at configurations it does not
/// hold and dependent at every one it does (two arms welded tip to tip: their last joints'
/// axes fall on one line), so the rank is judged where the loops are closed.
fn rows_at_generic_state(
    bodies: &Bodies,
    contacts: &[Contact],
    links: &[(usize, Option<usize>)],
) -> crate::error::Result<Vec<Vec<f64>>> {
    let mut g = Graph::new();
    let vars = declare(&mut g, bodies, &[], None);
    let kin = local(&mut g, bodies, &vars.q, &vars.parameters)?;
    let (rows, _) = constraint_rows(&mut g, bodies, &kin, contacts, links, &vars.u)?;
    let closure = super::closure::Closure::new(&mut g, bodies, &kin, contacts, links)?;
    let n = vars.u.len();
    let rows = rows.concat();
    let evaluate = |q: &[f64]| -> Vec<Vec<f64>> {
        let values = g.eval(&rows, &|v: Var| if v.kind == VarKind::Coordinate { q[v.index] } else { 0.0 });
        values.chunks(n.max(1)).map(<[f64]>::to_vec).collect()
    };
    let mut q = generic_configuration(vars.q.len(), &bodies.quaternions());
    if let Some(closure) = closure {
        q = closure.close(&g, q, &|q| evaluate(q), bodies).ok_or_else(|| crate::KaneError::Unsupported {
            what: "the set's loops could not be closed from a generic configuration (Newton's method did not converge): can the frames meet?".into(),
        })?;
    }
    Ok(evaluate(&q))
}

/// `nq` coordinates in ±1.2 from a fixed xorshift sequence, each unit quaternion (starting
/// where `quaternions` says: a free base's, a ball joint's) made unit.
pub(crate) fn generic_configuration(nq: usize, quaternions: &[usize]) -> Vec<f64> {
    configuration(nq, quaternions, 0)
}

/// [`generic_configuration`] from the xorshift sequence numbered `seed`.
pub(crate) fn configuration(nq: usize, quaternions: &[usize], seed: u64) -> Vec<f64> {
    let mut state = 0x9e37_79b9_7f4a_7c15u64 ^ seed.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    let mut q: Vec<f64> = (0..nq)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            -1.2 + 2.4 * ((state >> 11) as f64 / (1u64 << 53) as f64)
        })
        .collect();
    for &i in quaternions {
        let norm = q[i..i + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
        q[i..i + 4].iter_mut().for_each(|x| *x /= norm);
    }
    q
}
