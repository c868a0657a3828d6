#!/usr/bin/env python3
"""Pinocchio's derivatives of its constrained dynamics, as fixtures for tests/derivatives.rs.

For each contact set (robots held by the ground: point contacts (CONTACT_3D) and rigid ones
(CONTACT_6D), in LOCAL_WORLD_ALIGNED, as contacts_pinocchio.py declares them) and N random
consistent states (every contact frame at rest, random efforts) it records, row-major:
  ddq_dq, ddq_dv, ddq_dtau        pin.computeConstraintDynamicsDerivatives after
  dlambda_dq, dlambda_dv,         pin.constraintDynamics (ProximalSettings(1e-14, 1e-12, 20), no
  dlambda_dtau                    Baumgarte terms): the KKT solution's derivatives, `dq` in the
                                  tangent space (pin.integrate), off the manifold too;
  jac                             the contacts' rows of getFrameJacobian (LOCAL_WORLD_ALIGNED);
  vq                              d(J v)/dq at fixed v: the rows of getFrameVelocityDerivatives'
                                  v_partial_dq (LOCAL_WORLD_ALIGNED), after
                                  computeForwardKinematicsDerivatives;
  kkt_condition                   the 2-norm condition of [[M, -J^T], [J, 0]].
A motion on the set that moves `q` along a tangent direction `dq` with `J dq = 0` must change
the speeds by `dv` with `J dv + vq dq = 0` to keep the contacts at rest; along it the
accelerations change by `ddq_dq dq + ddq_dv dv` (and the forces likewise), which is what kane's
`manifold_derivatives` gives along its own directions (tests/derivatives.rs forms them from `jac`,
`vq` and kane's partition). Before writing, the script checks each state's derivatives along a
random such direction against central differences of pin.constraintDynamics (steps 1e-4 and
5e-5, Richardson's extrapolation: truncation 1e-16, rounding eps/h 1e-12 times the state's
conditioning; agreement to 1e-7 relative; a wrong convention shows as 1e-1).
Numbers are written in full (the position columns are sums that cancel: rounding the inputs shows).

Regenerate the committed fixtures (tests/reference/manifold/):
  /tmp/pin/bin/python tests/reference/manifold_pinocchio.py
Any other robot (not committed; tests/derivatives.rs's ignored `unseen_manifold_derivatives_match_pinocchio`
reads <dir>/manifest.tsv):
  /tmp/pin/bin/python tests/reference/manifold_pinocchio.py --urdf <file> --name <name> \\
      [--floating] --contacts left_sole_link:6d,right_sole_link:6d --out <dir> [--states N]
"""
import json
import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import contacts_pinocchio  # noqa: E402
from contacts_pinocchio import relative  # noqa: E402
from robots_pinocchio import BASE, configuration, joint_values  # noqa: E402

# The sets (contacts_pinocchio.py's with the ground, URDF robots) and the states of each.
STATES = {"solo12_four_feet": 30, "solo12_diagonal": 30, "panda_hand_held": 50, "ur5_tool_pinned": 50}
SETS = [s for s in contacts_pinocchio.SETS if s[0] in STATES]
STEP = 1e-4
AGREE = 1e-7


def rows(x, contacts):
    """Each contact's rows of a 6-row-per-contact quantity: 3 linear, or all 6."""
    return np.vstack([b[:3] if k == 3 else b for b, (_, _, k) in zip(x, contacts)])


def null_space(jac):
    """An orthonormal basis of J's null space (its columns)."""
    _, s, vt = np.linalg.svd(jac)
    rank = int((s > 1e-12 * s[0]).sum())
    return vt[rank:].T


def record(name, path, floating, contacts, out_dir, count):
    if any(o is not None for _, o, _ in contacts) or any(k == 5 for _, _, k in contacts):
        raise SystemExit(f"{name}: contacts with the ground only (3d or 6d)")
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(path)
    coordinates = BASE + list(model.names[2:]) if floating else list(model.names[1:])
    data = model.createData()
    frames = [model.getFrameId(f, pin.FrameType.BODY) for f, _, _ in contacts]
    cmodels = pin.StdVec_RigidConstraintModel([
        pin.RigidConstraintModel(pin.ContactType.CONTACT_6D if k == 6 else pin.ContactType.CONTACT_3D, model,
                                 model.frames[f].parentJoint, model.frames[f].placement,
                                 pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        for f, (_, _, k) in zip(frames, contacts)])
    cdatas = pin.StdVec_RigidConstraintData([c.createData() for c in cmodels])
    pin.initConstraintDynamics(model, data, cmodels, cdatas)
    settings = pin.ProximalSettings(1e-14, 1e-12, 20)
    rng = np.random.default_rng(20261222)

    def dynamics(q, v, tau):
        ddq = pin.constraintDynamics(model, data, q, v, tau, cmodels, cdatas, settings).copy()
        return ddq, data.lambda_c.copy()

    def jacobian(q):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        return rows([pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED) for f in frames], contacts)

    states, worst = [], 0.0
    for _ in range(count):
        q = configuration(model, np.array(joint_values(model, rng, floating)))
        jac = jacobian(q)
        v = rng.normal(0, 1, model.nv)
        v = v - np.linalg.pinv(jac) @ (jac @ v)
        tau = rng.normal(0, 5, model.nv)
        dynamics(q, v, tau)
        pin.computeConstraintDynamicsDerivatives(model, data, cmodels, cdatas, settings)
        d = {k: getattr(data, k).copy() for k in
             ("ddq_dq", "ddq_dv", "ddq_dtau", "dlambda_dq", "dlambda_dv", "dlambda_dtau")}
        pin.computeForwardKinematicsDerivatives(model, data, q, v, np.zeros(model.nv))
        vq = rows([pin.getFrameVelocityDerivatives(model, data, f, pin.LOCAL_WORLD_ALIGNED)[0] for f in frames],
                  contacts)
        # A random motion along the set: dq in J's null space, dv keeping the contacts at rest.
        basis = null_space(jac)
        dq = basis @ rng.normal(0, 1, basis.shape[1])
        dv = -np.linalg.pinv(jac) @ (vq @ dq) + basis @ rng.normal(0, 1, basis.shape[1])
        def central(h):
            plus = dynamics(pin.integrate(model, q, h * dq), v + h * dv, tau)
            minus = dynamics(pin.integrate(model, q, -h * dq), v - h * dv, tau)
            return [(x - y) / (2 * h) for x, y in zip(plus, minus)]
        # Richardson's extrapolation of two central differences: truncation O(h^4).
        wide, narrow = central(STEP), central(STEP / 2)
        for k, (x, y) in enumerate(zip(wide, narrow)):
            analytic = d[("ddq_dq", "dlambda_dq")[k]] @ dq + d[("ddq_dv", "dlambda_dv")[k]] @ dv
            worst = max(worst, relative(analytic, (4 * y - x) / 3))
        m = pin.crba(model, data, q).copy()
        m = np.triu(m) + np.triu(m, 1).T
        kkt = np.block([[m, -jac.T], [jac, np.zeros((len(jac), len(jac)))]])
        state = {"q": q[:model.nq].tolist(), "v": v.tolist(), "tau": tau.tolist(), "jac": jac, "vq": vq, **d}
        state = {k: np.ravel(x).tolist() for k, x in state.items()}
        states.append({**state, "kkt_condition": float(np.linalg.cond(kkt))})
    if not worst <= AGREE:
        raise SystemExit(f"{name}: the derivatives and central differences along the set differ by {worst:.1e}")
    out = {"set": name, "pinocchio": pin.__version__, "floating": floating, "coordinates": coordinates,
           "contacts": [{"frame": f, "rows": k} for f, _, k in contacts],
           "derivatives_vs_central_differences": worst, "states": states}
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name + ".json"), "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")
    print(name, model.nv, "speeds,", sum(k for _, _, k in contacts), "rows; derivatives vs central differences",
          f"{worst:.1e}")


if __name__ == "__main__":
    contacts_pinocchio.main(record, SETS, os.path.join(HERE, "manifold"), STATES, __doc__)
