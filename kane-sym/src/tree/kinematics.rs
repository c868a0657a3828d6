//! Forward kinematics: every body's axes and origin in the world, down the tree from the
//! root, and every link's pose from its body's (the kinematic functions' poses, from which
//! `lower` forms the Jacobians and `J' u`).

use super::bodies::Bodies;
use super::local::{Local, matrix, vector};
use super::spatial::{M3, V3, add3, apply, matmul};
use crate::error::Result;
use kane_codegen::{Graph, NodeId};

/// Every body's axes and origin in the world (the root's are the world's).
pub(crate) fn world(g: &mut Graph, bodies: &Bodies, local: &Local) -> (Vec<M3>, Vec<V3>) {
    let (zero, one) = (g.int(0), g.int(1));
    let identity: M3 = std::array::from_fn(|i| std::array::from_fn(|k| if i == k { one } else { zero }));
    let (root_rotation, root_origin) = local.root.unwrap_or((identity, [zero; 3]));
    let (mut rotation, mut origin) = (vec![root_rotation], vec![root_origin]);
    for (k, j) in bodies.joints.iter().enumerate() {
        let (rp, op) = (rotation[j.parent], origin[j.parent]);
        let along = apply(g, &rp, &local.offset[k]);
        origin.push(add3(g, &op, &along));
        rotation.push(matmul(g, &rp, &local.axes[k]));
    }
    (rotation, origin)
}

/// Every link's pose: its origin, then its rotation to the world, row-major (12 nodes).
pub(crate) fn poses(g: &mut Graph, bodies: &Bodies, rotation: &[M3], origin: &[V3]) -> Result<Vec<NodeId>> {
    let mut poses = Vec::with_capacity(12 * bodies.links.len());
    for (_, body, r, p) in &bodies.links {
        let (rb, ob) = (rotation[*body], origin[*body]);
        let p = vector(g, p)?;
        let along = apply(g, &rb, &p);
        poses.extend(add3(g, &ob, &along));
        let r = matrix(g, r)?;
        poses.extend(matmul(g, &rb, &r).into_iter().flatten());
    }
    Ok(poses)
}
