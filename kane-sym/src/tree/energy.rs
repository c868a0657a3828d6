//! The energies of a tree: kinetic `T = Σ V_k · I_k V_k / 2` from each body's twist in its
//! own axes, potential `V = Σ g m_k z_k` from the centres' heights in the world.

use super::bodies::Bodies;
use super::local::{Local, vector};
use super::spatial::dot;
use crate::error::Result;
use kane_codegen::{Graph, NodeId};

/// `[T, V]`: `T = Σ V_k · I_k V_k / 2` (in each body's axes), `V = -Σ m_k g · c_k` (the
/// centres `c_k` in the world).
pub(crate) fn energies(g: &mut Graph, bodies: &Bodies, local: &Local, u: &[NodeId]) -> Result<[NodeId; 2]> {
    let zero = vec![g.int(0); u.len()];
    let root = super::rnea::root_motion(g, bodies, local, u, &zero)?;
    let (velocity, _) = super::kinematics::motion(g, bodies, local, u, &zero, root);
    let (rotation, origin) = super::kinematics::world(g, bodies, local);
    let half = g.num(kane_codegen::Rational::new(1, 2).expect("a rational"));
    let up = vector(g, &bodies.up)?;
    let (mut kinetic, mut potential) = (vec![], vec![]);
    for (b, inertia) in local.inertia.iter().enumerate() {
        let Some(i) = inertia else { continue };
        let h = i.times(g, &velocity[b]);
        let vh = velocity[b].pair(g, &h);
        kinetic.push(g.mul([half, vh]));
        // The first moment in the world, m o + R h, against -g (its nonzero components).
        let mut terms = vec![];
        for k in (0..3).filter(|&k| !bodies.up[k].is_zero()) {
            let rh = dot(g, &rotation[b][k], &i.moment);
            let mo = g.mul([i.mass, origin[b][k]]);
            let height = g.add([mo, rh]);
            terms.push(g.mul([up[k], height]));
        }
        potential.push(g.add(terms));
    }
    Ok([g.add(kinetic), g.add(potential)])
}
