//! A joint-space function as the code generator's output: its entries formed on the graph
//! as its form says (the poses' exact Jacobians and `J' u` along `q' = q_dot`).

use super::{Entries, Form};
use kane_codegen::{Graph, NodeId, Var, VarKind};

/// One joint-space function for the code generator, its entries formed on `g` as its form
/// says (the poses' exact Jacobians and `J' u` along `q' = q_dot`, for `nu` speeds).
pub(crate) fn output(g: &mut Graph, e: &Entries<NodeId>, q_dot: &[NodeId], nu: usize) -> kane_codegen::Output {
    let entries = match e.form {
        Form::Direct => e.atoms.clone(),
        Form::Jacobians => frame_jacobians(g, &e.atoms, q_dot, nu),
        Form::JacobianRates => frame_rates(g, &e.atoms, q_dot),
    };
    kane_codegen::Output {
        name: e.name.into(),
        doc: e.doc.into(),
        reads: e.reads,
        len: e.len.into(),
        entries,
        entry_names: e.names.clone(),
        arrays: vec![],
    }
}

/// The angular velocity `vee(R' R^T)` of the rotation `r` (row-major, 9 nodes) whose rate is
/// `r_dot`.
fn angular_velocity(g: &mut Graph, r: &[NodeId], r_dot: &[NodeId]) -> [NodeId; 3] {
    let mut w = |a: usize, b: usize| {
        let terms: Vec<NodeId> = (0..3).map(|c| g.mul([r_dot[3 * a + c], r[3 * b + c]])).collect();
        g.add(terms)
    };
    [w(2, 1), w(0, 2), w(1, 0)]
}

/// The rates of `poses` (12 per frame: origin, rotation) along the motion `q' = q_dot`
/// (explicit time dependence included): `sum_i d pose/d q_i q_i' + d pose/d t`.
fn pose_rates(g: &mut Graph, poses: &[NodeId], q_dot: &[NodeId]) -> Vec<NodeId> {
    let by_q: Vec<Vec<NodeId>> =
        (0..q_dot.len()).map(|i| g.derivatives(poses, Var { kind: VarKind::Coordinate, index: i })).collect();
    let by_t = g.derivatives(poses, Var { kind: VarKind::Time, index: 0 });
    (0..poses.len())
        .map(|c| {
            let mut terms: Vec<NodeId> = (0..q_dot.len()).map(|i| g.mul([by_q[i][c], q_dot[i]])).collect();
            terms.push(by_t[c]);
            g.add(terms)
        })
        .collect()
}

/// Per frame, the 6 × `nu` Jacobian (row-major; origin velocity, then angular velocity, in
/// the inertial frame's axes) of the poses: the velocity's coefficient of each speed, read
/// off exactly by differentiating the rates with respect to the speeds.
fn frame_jacobians(g: &mut Graph, poses: &[NodeId], q_dot: &[NodeId], nu: usize) -> Vec<NodeId> {
    let rates = pose_rates(g, poses, q_dot);
    let mut out = Vec::with_capacity(poses.len() / 12 * 6 * nu);
    for (pose, rate) in poses.chunks(12).zip(rates.chunks(12)) {
        let columns: Vec<Vec<NodeId>> =
            (0..nu).map(|k| g.derivatives(rate, Var { kind: VarKind::Speed, index: k })).collect();
        let mut rows: [Vec<NodeId>; 6] = Default::default();
        for col in &columns {
            let w = angular_velocity(g, &pose[3..], &col[3..]);
            for r in 0..3 {
                rows[r].push(col[r]);
                rows[3 + r].push(w[r]);
            }
        }
        out.extend(rows.into_iter().flatten());
    }
    out
}

/// Per frame, the classical acceleration at `u' = 0` (6: the origin's, then the angular
/// acceleration, inertial axes): the rate of `[v; w]` along the motion with the speeds held.
fn frame_rates(g: &mut Graph, poses: &[NodeId], q_dot: &[NodeId]) -> Vec<NodeId> {
    let rates = pose_rates(g, poses, q_dot);
    let mut velocities = Vec::with_capacity(poses.len() / 2);
    for (pose, rate) in poses.chunks(12).zip(rates.chunks(12)) {
        velocities.extend_from_slice(&rate[..3]);
        velocities.extend(angular_velocity(g, &pose[3..], &rate[3..]));
    }
    pose_rates(g, &velocities, q_dot)
}
