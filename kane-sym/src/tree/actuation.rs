//! A closed chain's inverse dynamics: the efforts its actuated joints need for the
//! accelerations a caller asks of them ([`super::Tree::actuate`]), the rest of the mechanism
//! moving as the dynamics make it.
//!
//! A parallel robot is driven by a few of its joints (a delta's three motors) and every other
//! joint is passive. With the set's independent speeds `u_I` split into the actuated ones `α`
//! (never dependent: the partition keeps them independent) and the free ones `φ` (a delta's
//! rods spinning about their own axes), Kane's equations for the independent speeds are
//! `K u_I' = r + S τ` with `K = C^T M C`, `r = C^T (f - M [0; e])` ([`super::reduced`]) and
//! the actuators' efforts `τ` entering the rows `α` only (`C^T` is the identity on the
//! independent speeds, and `τ` acts on none of the dependent ones). Given `u_α' = a`:
//!
//! ```text
//! K_φφ u_φ' = r_φ - K_φα a           (the free speeds: no effort of their own)
//! τ         = (C^T (M u' - f))_α     (what the actuated rows lack)
//! ```
//!
//! The first is the reduction itself with the actuated speeds' accelerations prescribed: they
//! join the dependent ones with rows `u_α' = a` (no `φ` terms), and the dependent rows take
//! `A_Dα a` into their right-hand side, so the same solve (refined once, the tree's `L^T D L`
//! where the pattern allows) gives every `u'`. `τ` is then Eq. 96's generalized constraint
//! force read along the actuated speeds: the efforts beyond the inputs `w` that make the
//! prescribed accelerations happen. Where every independent speed is actuated, `u'` is the
//! constraints' alone and `τ` is the whole of `K a - r`.

use super::reduced::Reduction;
use crate::derivatives::vector;
use kane_codegen::{Graph, NodeId};

/// The actuators' efforts `τ` (one per actuated speed, in `actuated`'s order) and every
/// speed's `u'` (the tree's order), for the actuated speeds' accelerations `wanted` (one per
/// actuated speed) on the set `reduction` describes, whose constraints' right-hand side is `e`.
pub(crate) fn inverse_dynamics(
    g: &mut Graph,
    reduction: &Reduction<'_>,
    e: &[NodeId],
    actuated: &[usize],
    wanted: &[NodeId],
) -> (Vec<NodeId>, Vec<NodeId>) {
    let n = reduction.force.len();
    let column = |s: usize| reduction.independent.iter().position(|&i| i == s).expect("an independent speed");
    let free: Vec<usize> = reduction.independent.iter().copied().filter(|s| !actuated.contains(s)).collect();
    let free_columns: Vec<usize> = free.iter().map(|&s| column(s)).collect();
    let zero = g.int(0);
    // The prescribed rows first (`u_α' = a`), then the dependent ones restricted to `φ`, their
    // right-hand side `e + A_Dα a`.
    let mut a: Vec<Vec<NodeId>> = actuated.iter().map(|_| vec![zero; free.len()]).collect();
    let mut offset: Vec<NodeId> = wanted.to_vec();
    for (r, row) in reduction.a.iter().enumerate() {
        a.push(free_columns.iter().map(|&c| row[c]).collect());
        let mut terms = vec![e[r]];
        for (&s, &x) in actuated.iter().zip(wanted) {
            if !super::inverse::is_zero(g, row[column(s)]) {
                terms.push(g.mul([row[column(s)], x]));
            }
        }
        offset.push(g.add_kept(terms));
    }
    let dependent: Vec<usize> = actuated.iter().chain(reduction.dependent).copied().collect();
    let prescribed = Reduction { a: &a, independent: &free, dependent: &dependent, ..*reduction };
    let solved = prescribed.accelerations(g, &offset);
    let mut u_dot = vec![zero; n];
    for (&s, &x) in free.iter().chain(&dependent).zip(&solved.u) {
        u_dot[s] = x;
    }
    // `M u' - f` is minus the solve's residual.
    let residual = &solved.residual;
    let efforts = actuated
        .iter()
        .map(|&s| {
            let lack = reduction.c_transpose(g, column(s), &|k| residual[k]);
            g.neg(lack)
        })
        .collect();
    (efforts, u_dot)
}

/// The module's `actuator_efforts` for the set's actuated joints (`actuated`: each joint's
/// name and speeds, tree indices): it reads `u_dot` at the actuated speeds (`vars.u_dot[k]`
/// the tree speed `k`'s acceleration variable) and writes the efforts (named as the tree's
/// inputs, one per speed), then every `u'` in the module's order (`position[k]`: where the
/// tree's speed `k` stands; `speeds`: the module's speed names).
pub(crate) fn output(
    g: &mut Graph,
    reduction: &Reduction<'_>,
    e: &[NodeId],
    actuated: &[(String, Vec<usize>)],
    vars: &super::recursive::Vars,
    position: &[usize],
    speeds: &[String],
) -> kane_codegen::Output {
    let driven: Vec<usize> = actuated.iter().flat_map(|(_, s)| s.iter().copied()).collect();
    let wanted: Vec<NodeId> = driven.iter().map(|&s| vars.u_dot[s]).collect();
    let (efforts, accelerations) = inverse_dynamics(g, reduction, e, &driven, &wanted);
    let mut ordered = accelerations.clone();
    for (k, &x) in accelerations.iter().enumerate() {
        ordered[position[k]] = x;
    }
    let names: Vec<String> = driven.iter().map(|&s| vars.inputs[s].clone()).collect();
    let arrays = vec![
        vector(
            "efforts",
            "N_ACTUATED",
            names.len(),
            "the actuated joints' efforts, beyond their inputs in `w`, in the order of [`ACTUATED`]",
        ),
        vector("accelerations", "NU", ordered.len(), "every speed's `u'` that results, in the order of [`SPEEDS`]"),
    ];
    let doc = "The inverse dynamics of the closed chain: the efforts its actuated joints ([`ACTUATED`]) need, beyond their\ninputs in `w`, for the accelerations `u_dot` asks of their speeds, while every other independent speed\nmoves as the dynamics make it (no effort of its own beyond `w`) and the dependent ones as the constraints\nmake them. It reads `u_dot` at the actuated speeds only (the rest of `u_dot` is what this function\nsolves for, written to `accelerations`). The efforts are Eq. 96's generalized constraint forces along\nthe actuated speeds, `(C^T (M u' - f))_α`; with them added to `w`, [`u_dot`] gives `accelerations`.";
    let entry_names = names.iter().cloned().chain(speeds.iter().map(|s| format!("{s}'"))).collect();
    kane_codegen::Output {
        name: "actuator_efforts".into(),
        doc: doc.into(),
        reads: kane_codegen::Reads { u: true, u_dot: true, w: true },
        len: "N_ACTUATED + NU".into(),
        entries: efforts.into_iter().chain(ordered).collect(),
        entry_names,
        arrays,
    }
}
