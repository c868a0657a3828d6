#!/usr/bin/env python3
"""Pinocchio's derivatives of its constrained dynamics, as fixtures for tests/derivatives.rs.

For each contact set (robots held by the ground: point contacts (CONTACT_3D) and rigid ones
(CONTACT_6D); loops closed at a point or by a weld (CONTACT_3D, CONTACT_6D between two frames); in
LOCAL_WORLD_ALIGNED, as contacts_pinocchio.py declares them) and N random consistent states
(every contact frame at rest, loops closed, random efforts) it records, row-major:
  ddq_dq, ddq_dv, ddq_dtau        pin.computeConstraintDynamicsDerivatives after
  dlambda_dq, dlambda_dv,         pin.constraintDynamics (ProximalSettings(1e-14, 1e-12, 20), no
  dlambda_dtau                    Baumgarte terms): the KKT solution's derivatives, `dq` in the
                                  tangent space (pin.integrate), off the manifold too. Where
                                  a loop is closed at a point, Pinocchio 4.1's derivatives
                                  disagree with central differences of its own
                                  constraintDynamics (2.6 relative, measured; the point
                                  closure moves both frames, where the term
                                  `velocity_derivatives` adds does not vanish): there these
                                  are the KKT system differentiated (`kkt_columns`: RNEA
                                  derivatives, Richardson differences of the kinematics, one
                                  KKT solve per direction), and "derivatives" says so;
  jac                             the contacts' rows of getFrameJacobian (LOCAL_WORLD_ALIGNED; a
                                  closure's, the first frame's less the second's);
  vq                              d(J v)/dq at fixed v: the rows of getFrameVelocityDerivatives'
                                  v_partial_dq (LOCAL_WORLD_ALIGNED, after
                                  computeForwardKinematicsDerivatives) with the frame origin's
                                  own motion added (`velocity_derivatives`); a closure's, the
                                  difference;
  kkt_condition                   the 2-norm condition of [[M, -J^T], [J, 0]].
A motion on the set that moves `q` along a tangent direction `dq` with `J dq = 0` must change
the speeds by `dv` with `J dv + vq dq = 0` to keep the contacts at rest; along it the
accelerations change by `ddq_dq dq + ddq_dv dv` (and the forces likewise), which is what kane's
`manifold_derivatives` gives along its own directions (tests/derivatives.rs forms them from `jac`,
`vq` and kane's partition). Before writing, the script checks each state's derivatives along a
random such direction against central differences of pin.constraintDynamics (steps 1e-4 and
5e-5, Richardson's extrapolation: truncation 1e-16, rounding eps/h 2.2e-12 times the state's
KKT condition; agreement to max(1e-7, ROUNDING cond) relative; a wrong convention shows as 1e-1).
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
from contacts_pinocchio import laid_out, relative  # noqa: E402

# The sets (contacts_pinocchio.py's of URDF robots: held by the ground, or closed by a weld or at
# a point) and the states of each.
STATES = {"solo12_four_feet": 30, "solo12_diagonal": 30, "panda_hand_held": 50, "ur5_tool_pinned": 50,
          "two_arms_welded": 50, "two_arms_joined": 50, "delta": 20, "four_bar_knee": 50}
SETS = [s for s in contacts_pinocchio.SETS if s[0] in STATES]
STEP = 1e-4
AGREE = 1e-7
ROUNDING = 1e-11


def rows(x, contacts):
    """Each contact's rows of a 6-row-per-contact quantity: 3 linear (a point, or a planar
    revolute closure, whose angular rows no joint moves), or all 6."""
    return np.vstack([b[:3] if k in (3, 5) else b for b, (_, _, k) in zip(x, contacts)])


def null_space(jac):
    """An orthonormal basis of J's null space (its columns)."""
    _, s, vt = np.linalg.svd(jac)
    rank = int((s > 1e-12 * s[0]).sum())
    return vt[rank:].T


def constraint_model(model, kind, fa, fb):
    """Pinocchio's constraint holding frame `fa` on the ground, or on frame `fb`."""
    a = model.frames[fa]
    if fb is None:
        return pin.RigidConstraintModel(kind, model, a.parentJoint, a.placement, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    b = model.frames[fb]
    return pin.RigidConstraintModel(kind, model, a.parentJoint, a.placement, b.parentJoint, b.placement,
                                    pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)


def central_columns(model, q, v, tau, dynamics):
    """The derivatives of `dynamics(q, v, tau)` (a pair: ddq, lambda) by every tangent direction
    of `q`, every `v` and every `tau`, as Richardson's extrapolation of central differences at
    steps STEP and STEP / 2, in the keys of computeConstraintDynamicsDerivatives."""
    def column(move):
        def central(h):
            plus, minus = dynamics(*move(h)), dynamics(*move(-h))
            return [(x - y) / (2 * h) for x, y in zip(plus, minus)]
        wide, narrow = central(STEP), central(STEP / 2)
        return [(4 * y - x) / 3 for x, y in zip(wide, narrow)]
    unit = np.eye(model.nv)
    by = {
        "dq": [column(lambda h, e=e: (pin.integrate(model, q, h * e), v, tau)) for e in unit],
        "dv": [column(lambda h, e=e: (q, v + h * e, tau)) for e in unit],
        "dtau": [column(lambda h, e=e: (q, v, tau + h * e)) for e in unit],
    }
    out = {}
    for by_what, columns in by.items():
        out["ddq_" + by_what] = np.array([c[0] for c in columns]).T
        out["dlambda_" + by_what] = np.array([c[1] for c in columns]).T
    return out


def richardson(f):
    """The derivative of the smooth map `f(h)` at 0: Richardson's extrapolation of central
    differences at STEP and STEP / 2 (truncation O(h^4); rounding eps |f| / h, 1e-12 relative)."""
    def central(h):
        return (f(h) - f(-h)) / (2 * h)
    return (4 * central(STEP / 2) - central(STEP)) / 3


def kkt_columns(model, data, q, v, tau, ddq, lam, jacobian, acceleration):
    """The KKT solution's derivatives by every tangent direction of q, every v and every tau, in
    the keys of computeConstraintDynamicsDerivatives, by differentiating the KKT system itself:
    with RNEA(q, v, a) - J^T lambda = tau and c(q, v, a) = 0 (c the contacts' relative classical
    acceleration, J a + J' v), a direction (dq, dv, dtau) moves the solution by
        [[M, -J^T], [J, 0]] [da; dlambda] = [dtau - dRNEA + (dJ)^T lambda; -dc],
    dRNEA from Pinocchio's computeRNEADerivatives at the solution (analytic), dJ and dc (at fixed
    a) by `richardson` of the kinematic maps `jacobian(q)` and `acceleration(q, v, a)`. No solve
    is differenced, so the rounding is eps |c| / h and then the solve's eps cond(KKT), where
    central differences of constraintDynamics itself carry eps cond(KKT) / h (the delta's KKT
    condition is 3e5: 7e-7)."""
    # A data of its own: on the data constraintDynamics used, Pinocchio 4.1's
    # computeRNEADerivatives returns a wrong dtau_dv (0.25 relative on the two arms, measured
    # against central differences of rnea; right on a fresh data).
    fresh = model.createData()
    dtau_dq, dtau_dv, _ = (x.copy() for x in pin.computeRNEADerivatives(model, fresh, q, v, ddq))
    jac = jacobian(q)
    m = pin.crba(model, data, q).copy()
    m = np.triu(m) + np.triu(m, 1).T
    nc = len(jac)
    kkt = np.block([[m, -jac.T], [jac, np.zeros((nc, nc))]])
    unit, n = np.eye(model.nv), model.nv
    columns = {"dq": [], "dv": [], "dtau": []}
    for e in unit:
        dj = richardson(lambda h: jacobian(pin.integrate(model, q, h * e)))
        dc = richardson(lambda h: acceleration(pin.integrate(model, q, h * e), v, ddq))
        columns["dq"].append(np.linalg.solve(kkt, np.concatenate([-dtau_dq @ e + dj.T @ lam, -dc])))
        # c is quadratic in v: a central difference of unit step is exact, rounding eps |c|.
        dc = (acceleration(q, v + e, ddq) - acceleration(q, v - e, ddq)) / 2
        columns["dv"].append(np.linalg.solve(kkt, np.concatenate([-dtau_dv @ e, -dc])))
        columns["dtau"].append(np.linalg.solve(kkt, np.concatenate([e, np.zeros(nc)])))
    out = {}
    for by_what, cs in columns.items():
        out["ddq_" + by_what] = np.array([c[:n] for c in cs]).T
        out["dlambda_" + by_what] = np.array([c[n:] for c in cs]).T
    return out


def record(name, path, floating, contacts, out_dir, count):
    # Pinocchio 4.1's derivatives of a point-on-point (3-D) closure disagree with central
    # differences of its own constraintDynamics (2.6 relative, measured): there the fixture's
    # derivatives are the KKT system differentiated (`"derivatives": "differentiated KKT"`).
    # A revolute (5-D) closure Pinocchio has no constraint for: a planar one (its hinge the
    # plane's normal) is its point closure, whose out-of-plane row no joint moves.
    differenced = any(k in (3, 5) and o is not None for _, o, k in contacts)
    model, coordinates, draw = contacts_pinocchio.load(name, path, floating)
    data = model.createData()
    frame_id = lambda f: model.getFrameId(f, pin.FrameType.BODY)  # noqa: E731
    frames = [(frame_id(f), None if o is None else frame_id(o)) for f, o, _ in contacts]
    kind = lambda k: pin.ContactType.CONTACT_6D if k == 6 else pin.ContactType.CONTACT_3D  # noqa: E731
    cmodels = pin.StdVec_RigidConstraintModel(
        [constraint_model(model, kind(k), fa, fb) for (fa, fb), (_, _, k) in zip(frames, contacts)])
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
        return rows(contacts_pinocchio.relative_rows(model, data, frames, contacts), contacts)

    def acceleration(q, v, a):
        """The contacts' relative classical accelerations (LOCAL_WORLD_ALIGNED), their rows."""
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacements(model, data)
        def classical(f):
            x = pin.getFrameClassicalAcceleration(model, data, f, pin.LOCAL_WORLD_ALIGNED)
            return np.concatenate([x.linear, x.angular])
        return rows([classical(fa) - (0 if fb is None else classical(fb)) for fa, fb in frames], contacts).ravel()

    def velocity_derivatives(q, v, f):
        """d/dq of frame f's velocity (its origin's, then its angular velocity; world axes) at
        fixed v. Pinocchio's v_partial_dq in LOCAL_WORLD_ALIGNED holds the point where the
        linear velocity is taken fixed in space; the origin moves by J_lin dq, where the
        velocity field differs by ω × J_lin dq (checked against central differences: 2.8
        relative without the term, 1.4e-10 with it; it vanishes at a frame at rest along a
        motion that keeps it there, the ground contacts' case)."""
        pin.computeForwardKinematicsDerivatives(model, data, q, v, np.zeros(model.nv))
        d = pin.getFrameVelocityDerivatives(model, data, f, pin.LOCAL_WORLD_ALIGNED)[0].copy()
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        j = pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)
        d[:3] += pin.skew(j[3:] @ v) @ j[:3]
        return d

    states, worst, excess = [], 0.0, 0.0
    while len(states) < count:
        q = contacts_pinocchio.close_loops(model, data, draw(rng), frames, contacts)
        if q is None:
            continue
        # The rows some joint moves (all but a planar closure's out-of-plane one): kane's kept
        # rows, in its order.
        every = jacobian(q)
        moving = np.abs(every).max(axis=1) > 1e-12 * np.abs(every).max()
        if any(k == 5 for _, _, k in contacts):
            pin.computeJointJacobians(model, data, q)
            pin.updateFramePlacements(model, data)
            contacts_pinocchio.rows_of(contacts_pinocchio.relative_rows(model, data, frames, contacts), contacts,
                                       data, frames)  # refuses a revolute closure that is not planar
        jac = every[moving]
        v = rng.normal(0, 1, model.nv)
        v = v - np.linalg.pinv(jac) @ (jac @ v)
        tau = rng.normal(0, 5, model.nv)
        ddq, lam = dynamics(q, v, tau)
        pin.computeConstraintDynamicsDerivatives(model, data, cmodels, cdatas, settings)
        d = {k: getattr(data, k).copy() for k in
             ("ddq_dq", "ddq_dv", "ddq_dtau", "dlambda_dq", "dlambda_dv", "dlambda_dtau")}
        if differenced:
            kept_jacobian = lambda q: jacobian(q)[moving]  # noqa: E731
            kept_acceleration = lambda q, v, a: acceleration(q, v, a)[moving]  # noqa: E731
            d = kkt_columns(model, data, q, v, tau, ddq, lam[moving], kept_jacobian, kept_acceleration)
            for key in ("dlambda_dq", "dlambda_dv", "dlambda_dtau"):
                every_row = np.zeros((len(moving), model.nv))
                every_row[moving] = d[key]
                d[key] = every_row
        if os.environ.get("MANIFOLD_DIFFERENCES"):
            d = central_columns(model, q, v, tau, dynamics)
        for key in ("dlambda_dq", "dlambda_dv", "dlambda_dtau"):
            d[key] = laid_out(d[key], contacts)
        # The first frame's less the second's, as the Jacobian's rows.
        moved = [velocity_derivatives(q, v, fa) - (0 if fb is None else velocity_derivatives(q, v, fb))
                 for fa, fb in frames]
        vq = rows(moved, contacts)[moving]
        # A random motion along the set: dq in J's null space, dv keeping the contacts at rest.
        basis = null_space(jac)
        dq = basis @ rng.normal(0, 1, basis.shape[1])
        dv = -np.linalg.pinv(jac) @ (vq @ dq) + basis @ rng.normal(0, 1, basis.shape[1])
        def central(h):
            plus = dynamics(pin.integrate(model, q, h * dq), v + h * dv, tau)
            minus = dynamics(pin.integrate(model, q, -h * dq), v - h * dv, tau)
            return [(plus[0] - minus[0]) / (2 * h), laid_out(plus[1] - minus[1], contacts) / (2 * h)]
        m = pin.crba(model, data, q).copy()
        m = np.triu(m) + np.triu(m, 1).T
        condition = float(np.linalg.cond(np.block([[m, -jac.T], [jac, np.zeros((len(jac), len(jac)))]])))
        # Richardson's extrapolation of two central differences: truncation O(h^4), rounding
        # eps cond / h (2.2e-12 cond at h = 1e-4; ROUNDING allows 4.5 times that).
        wide, narrow = central(STEP), central(STEP / 2)
        for k, (x, y) in enumerate(zip(wide, narrow)):
            analytic = d[("ddq_dq", "dlambda_dq")[k]] @ dq + d[("ddq_dv", "dlambda_dv")[k]] @ dv
            error = relative(analytic, (4 * y - x) / 3)
            worst, excess = max(worst, error), max(excess, error / max(AGREE, ROUNDING * condition))
        state = {"q": q[:model.nq].tolist(), "v": v.tolist(), "tau": tau.tolist(), "jac": jac, "vq": vq, **d}
        state = {k: np.ravel(x).tolist() for k, x in state.items()}
        states.append({**state, "kkt_condition": condition})
    if not excess <= 1:
        raise SystemExit(f"{name}: the derivatives and central differences along the set differ by {worst:.1e}"
                         f" ({excess:.1f} times the bound)")
    derivatives = "differentiated KKT" if differenced else "computeConstraintDynamicsDerivatives"
    out = {"set": name, "pinocchio": pin.__version__, "floating": floating, "coordinates": coordinates,
           "derivatives": derivatives,
           "contacts": [{"frame": f, "other": o, "rows": k} for f, o, k in contacts],
           "derivatives_vs_central_differences": worst, "states": states}
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name + ".json"), "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")
    print(name, model.nv, "speeds,", sum(k for _, _, k in contacts), "rows; derivatives vs central differences",
          f"{worst:.1e}")


if __name__ == "__main__":
    contacts_pinocchio.main(record, SETS, os.path.join(HERE, "manifold"), STATES, __doc__)
