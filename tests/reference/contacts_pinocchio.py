#!/usr/bin/env python3
"""Pinocchio's constrained dynamics of robots held by contacts, as fixtures for tests/contacts.rs.

For each contact set (a URDF robot or an MJCF model with ball joints, fixed or floating base, frames held as point contacts
(CONTACT_3D) or rigid ones (CONTACT_6D), in LOCAL_WORLD_ALIGNED) and N random consistent states
(coordinates as robots_pinocchio.py draws them; velocities projected onto the null space of the
contact Jacobian, so every contact frame is at rest; random efforts) it records
  ddq, lambda          the KKT solution of  M ddq - J^T lambda = tau - nle,  J ddq = -gamma,
                       solved densely (numpy, LU), with Pinocchio's M (crba), nle, J
                       (getFrameJacobian, LOCAL_WORLD_ALIGNED, the contact's rows) and gamma
                       (getFrameClassicalAcceleration at ddq = 0, linear then angular);
  v_minus, v_plus,     a plastic impact onto the set from random velocities v_minus: the dense
  impulse              solve of M (v+ - v-) = J^T impulse, J v+ = 0 (cross-checked against
                       pin.impulseDynamics with r_coeff = 0);
  actuation            for sets driven by some joints (ACTUATED): their efforts for random
                       accelerations of theirs, and the ddq that results;
  pin_ddq, pin_lambda  pin.constraintDynamics with RigidConstraintModel and
                       ProximalSettings(1e-14, 1e-12, 20) (no Baumgarte terms), as a cross-check:
                       the script refuses to write fixtures where the two differ by more than
                       1e-9 relative.
lambda is the force (then moment about the frame's origin) the environment exerts on the robot,
in world axes, contact by contact. The joint order is Pinocchio's (kane's tree order).

Regenerate the committed fixtures (tests/reference/contacts/):
  /tmp/pin/bin/python tests/reference/contacts_pinocchio.py
Any other robot (not committed; tests/contacts.rs's ignored `unseen_contact_sets_match_pinocchio`
reads <dir>/manifest.tsv):
  /tmp/pin/bin/python tests/reference/contacts_pinocchio.py --urdf <file> --name <name> \
      [--floating] --contacts left_sole_link:6d,right_sole_link:6d --out <dir> [--states N]
"""
import argparse
import json
import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from robots_pinocchio import BASE, configuration, joint_values  # noqa: E402
import spherical_pinocchio  # noqa: E402

# (fixture name, the robot's file (a URDF file without its extension, or an MJCF .xml), floating
# base, contacts)
SETS = [
    ("solo12_four_feet", "robots/urdf/solo12", True, "FL_FOOT,FR_FOOT,HL_FOOT,HR_FOOT"),
    ("solo12_diagonal", "robots/urdf/solo12", True, "FL_FOOT,HR_FOOT"),
    ("panda_hand_held", "robots/urdf/panda", False, "panda_hand_tcp:6d"),
    ("ur5_tool_pinned", "robots/urdf/ur5", False, "tool0"),
    ("four_bar_knee", "tests/reference/closed_chains/four_bar_knee", False, "coupler_end=rocker_end:5d"),
    ("two_arms_joined", "tests/reference/closed_chains/two_arms", False, "a_tip=b_tip"),
    ("two_arms_welded", "tests/reference/closed_chains/two_arms", False, "a_tip=b_tip:6d"),
    # MJCF models with ball joints (tests/reference/mjcf/, read as spherical_pinocchio.py reads
    # them): the fixed-base chain with its hand pinned, the free ragdoll on a knee and a shin.
    ("balls_hand_pinned", "tests/reference/mjcf/balls.xml", False, "hand"),
    ("ragdoll_kneeling", "tests/reference/mjcf/ragdoll.xml", True, "left_shin,right_shin:6d"),
    # A delta robot: five of its six rods' lower ends closed on the platform's seats (the sixth
    # carries the platform on a ball).
    ("delta", "tests/reference/mjcf/delta.xml", False, "endb1=seatb1,enda2=seata2,endb2=seatb2,enda3=seata3,endb3=seatb3"),
]
# Sets driven by some of their joints (kane's `Tree::actuate`): each state also records the
# actuated joints' efforts for random accelerations of theirs (the KKT solution is affine in
# those efforts; the other joints carry only `tau`).
ACTUATED = {
    "delta": "motor1,motor2,motor3",
    "four_bar_knee": "crank",
    "two_arms_joined": "a1,a2,a3,a4,a5,a6",
    "two_arms_welded": "a1,a2,a3,a4,a5,a6",
}
# Sets whose loops close only near the model's assembled pose (q = neutral): drawn as
# integrate(neutral, dv) with dv ~ N(0, 0.2), then closed.
NEAR_NEUTRAL = {"delta"}
STATES = 100
AGREE = 1e-9


def parse(contacts):
    """(frame, other frame or None, rows): `frame[=other][:3d|5d|6d]`."""
    out = []
    for spec in contacts.split(","):
        frames, _, kind = spec.partition(":")
        if kind not in ("", "3d", "5d", "6d"):
            raise SystemExit(f"contact {spec}: the kind is 3d, 5d or 6d")
        frame, _, other = frames.partition("=")
        out.append((frame, other or None, {"": 3, "3d": 3, "5d": 5, "6d": 6}[kind]))
    return out


def relative_rows(model, data, frames, contacts):
    """The contacts' relative Jacobian (LOCAL_WORLD_ALIGNED, 6 rows each: linear, angular) at
    the kinematics in `data`: the first frame's less the second's (the ground's is zero)."""
    blocks = []
    for (fa, fb), (_, _, _) in zip(frames, contacts):
        j = pin.getFrameJacobian(model, data, fa, pin.LOCAL_WORLD_ALIGNED)
        if fb is not None:
            j = j - pin.getFrameJacobian(model, data, fb, pin.LOCAL_WORLD_ALIGNED)
        blocks.append(j)
    return blocks


def rows_of(blocks, contacts, data, frames):
    """Each contact's constraint rows: 3 linear, 6 all; a revolute (5) closure's 3 linear rows
    (the fixtures' revolute closures are planar: the relative angular velocity along the first
    frame's x and y axes vanishes, checked)."""
    rows = []
    for j, (_, _, k), (fa, _) in zip(blocks, contacts, frames):
        if k == 5 and np.abs(data.oMf[fa].rotation[:, :2].T @ j[3:]).max() > 1e-12:
            raise SystemExit("a revolute closure here must be planar (its hinge the frame's z axis)")
        rows.append(j[:3] if k in (3, 5) else j)
    return np.vstack(rows)


def laid_out(x, contacts):
    """Pinocchio's contact rows of `x` (3 per point or planar revolute contact, 6 per rigid one;
    a column or a matrix of columns) as kane lays its forces out: a revolute closure's two
    moments about the frame's x and y follow its force (zero: planar)."""
    blocks, at = [], 0
    for _, _, k in contacts:
        width = 6 if k == 6 else 3
        blocks.append(x[at:at + width])
        if k == 5:
            blocks.append(np.zeros((2,) + x.shape[1:]))
        at += width
    return np.concatenate(blocks)


def close_loops(model, data, q, frames, contacts):
    """q moved (Newton, least squares) until every closure's frames coincide (origins; frames
    too for a rigid closure), or None."""
    closures = [(fa, fb, k) for (fa, fb), (_, _, k) in zip(frames, contacts) if fb is not None]
    if not closures:
        return q
    for _ in range(60):
        pin.framesForwardKinematics(model, data, q)
        pin.computeJointJacobians(model, data, q)
        residual, jac = [], []
        for fa, fb, k in closures:
            a, b = data.oMf[fa], data.oMf[fb]
            j = pin.getFrameJacobian(model, data, fa, pin.LOCAL_WORLD_ALIGNED) - \
                pin.getFrameJacobian(model, data, fb, pin.LOCAL_WORLD_ALIGNED)
            residual.append(a.translation - b.translation)
            jac.append(j[:3])
            if k == 6:
                residual.append(pin.log3(a.rotation @ b.rotation.T))
                jac.append(j[3:])
        residual, jac = np.concatenate(residual), np.vstack(jac)
        if np.linalg.norm(residual) < 1e-14:
            return q
        q = pin.integrate(model, q, -np.linalg.lstsq(jac, residual, rcond=None)[0])
    return None


def relative(x, ref):
    n = np.linalg.norm(ref)
    return np.linalg.norm(x - ref) / n if n > 0 else np.linalg.norm(x - ref)


def load(name, path, floating):
    """Pinocchio's model of the set's robot (a URDF file, or an MJCF .xml as
    spherical_pinocchio.py reads it), kane's coordinate names, and `draw(rng)`: a random
    configuration to close the loops from (near the assembled pose for NEAR_NEUTRAL sets)."""
    if path.endswith(".xml"):
        model, coordinates = spherical_pinocchio.load(path)
        assert (model.joints[1].shortname() == "JointModelFreeFlyer") == floating, f"{name}: floating"
        if name in NEAR_NEUTRAL:
            return model, coordinates, lambda rng: pin.integrate(model, pin.neutral(model), rng.normal(0, 0.2, model.nv))
        return model, coordinates, lambda rng: spherical_pinocchio.draw(model, rng)
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(path)
    coordinates = BASE + list(model.names[2:]) if floating else list(model.names[1:])
    return model, coordinates, lambda rng: configuration(model, np.array(joint_values(model, rng, floating)))


def record(name, path, floating, contacts, out_dir, count):
    model, coordinates, draw_from = load(name, path, floating)
    draw = lambda: draw_from(rng)  # noqa: E731
    data = model.createData()
    frame_id = lambda f: model.getFrameId(f, pin.FrameType.BODY)  # noqa: E731
    frames = [(frame_id(f), None if o is None else frame_id(o)) for f, o, _ in contacts]
    cmodels = []
    for (fa, fb), (_, _, k) in zip(frames, contacts):
        kind = pin.ContactType.CONTACT_6D if k == 6 else pin.ContactType.CONTACT_3D
        a = model.frames[fa]
        if fb is None:
            cmodels.append(pin.RigidConstraintModel(kind, model, a.parentJoint, a.placement,
                                                    pin.ReferenceFrame.LOCAL_WORLD_ALIGNED))
        else:
            b = model.frames[fb]
            cmodels.append(pin.RigidConstraintModel(kind, model, a.parentJoint, a.placement, b.parentJoint,
                                                    b.placement, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED))
    cmodels = pin.StdVec_RigidConstraintModel(cmodels)
    cdatas = pin.StdVec_RigidConstraintData([c.createData() for c in cmodels])
    pin.initConstraintDynamics(model, data, cmodels, cdatas)
    settings = pin.ProximalSettings(1e-14, 1e-12, 20)
    rng = np.random.default_rng(20261220)
    # The actuation's own stream, so the other fields do not depend on whether a set is driven.
    arng = np.random.default_rng(20261221)
    actuated = [model.joints[model.getJointId(j)].idx_v for j in ACTUATED.get(name, "").split(",") if j]
    states, worst, tries = [], 0.0, 0
    while len(states) < count:
        tries += 1
        if tries > 50 * count:
            raise SystemExit(f"{name}: could not close the loops")
        q = close_loops(model, data, draw(), frames, contacts)
        if q is None:
            continue
        theta = coordinates_of(model, q, floating)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        jac = rows_of(relative_rows(model, data, frames, contacts), contacts, data, frames)
        v = rng.normal(0, 1, model.nv)
        v = v - np.linalg.pinv(jac) @ (jac @ v)
        tau = rng.normal(0, 5, model.nv)
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        pin.updateFramePlacements(model, data)
        acc = []
        for (fa, fb), (_, _, k) in zip(frames, contacts):
            a = pin.getFrameClassicalAcceleration(model, data, fa, pin.LOCAL_WORLD_ALIGNED)
            x = np.concatenate([a.linear, a.angular])
            if fb is not None:
                b = pin.getFrameClassicalAcceleration(model, data, fb, pin.LOCAL_WORLD_ALIGNED)
                x = x - np.concatenate([b.linear, b.angular])
            acc.append(x[:3] if k in (3, 5) else x)
        gamma = np.concatenate(acc)
        m = pin.crba(model, data, q).copy()
        m = np.triu(m) + np.triu(m, 1).T
        nle = pin.nonLinearEffects(model, data, q, v)
        # Rows no joint moves (a planar chain's out-of-plane ones) are no constraints: their
        # force is zero (the minimum-norm solution).
        moving = np.abs(jac).max(axis=1) > 1e-12 * np.abs(jac).max()
        jm, nc = jac[moving], int(moving.sum())
        kkt = np.block([[m, -jm.T], [jm, np.zeros((nc, nc))]])
        sol = np.linalg.solve(kkt, np.concatenate([tau - nle, -gamma[moving]]))
        ddq, lam = sol[:model.nv], np.zeros(len(moving))
        lam[moving] = sol[model.nv:]
        pin_ddq = pin.constraintDynamics(model, data, q, v, tau, cmodels, cdatas, settings).copy()
        pin_lam = data.lambda_c.copy()
        worst = max(worst, relative(pin_ddq, ddq), relative(pin_lam, lam))
        # A plastic impact onto the set from velocities that break it: the dense solve of
        # M (v+ - v-) = J^T Λ, J v+ = 0, and Pinocchio's impulseDynamics (r_coeff 0).
        v_minus = rng.normal(0, 1, model.nv)
        sol = np.linalg.solve(kkt, np.concatenate([m @ v_minus, np.zeros(nc)]))
        v_plus, imp = sol[:model.nv], np.zeros(len(moving))
        imp[moving] = sol[model.nv:]
        # Cross-checked for contacts with the ground (Pinocchio's impulseDynamics does not settle
        # on a loop closure's impulse, nor where a row constrains nothing: the dense solve alone
        # is the reference there).
        if moving.all() and all(o is None for _, o, _ in contacts):
            pin_plus = pin.impulseDynamics(model, data, q, v_minus, cmodels, cdatas, 0.0,
                                           pin.ProximalSettings(1e-15, 1e-15, 200)).copy()
            worst = max(worst, relative(pin_plus, v_plus))
        # The revolute closures' moments about the frame's x and y: zero (planar).
        out = laid_out(lam, contacts).tolist()
        if actuated:
            actuation = actuate(model, data, q, v, tau, kkt, nc, ddq, actuated, arng, cmodels, cdatas, settings)
            worst = max(worst, actuation.pop("agreement"))
            extra = {"actuation": actuation}
        else:
            extra = {}
        states.append({**extra, "q": theta.tolist(), "v": v.tolist(), "tau": tau.tolist(), "ddq": ddq.tolist(),
                       "lambda": out, "pin_ddq": pin_ddq.tolist(), "pin_lambda": pin_lam.tolist(),
                       "v_minus": v_minus.tolist(), "v_plus": v_plus.tolist(), "impulse": laid_out(imp, contacts).tolist(),
                       "kkt_condition": float(np.linalg.cond(kkt))})
    if not worst <= AGREE:
        raise SystemExit(f"{name}: constraintDynamics and the dense KKT solve differ by {worst:.1e}")
    out = {"set": name, "pinocchio": pin.__version__, "floating": floating, "coordinates": coordinates,
           "contacts": [{"frame": f, "other": o, "rows": k} for f, o, k in contacts],
           "actuated": [j for j in ACTUATED.get(name, "").split(",") if j],
           "kkt_vs_constraint_dynamics": worst, "states": states}
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name + ".json"), "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")
    print(name, model.nv, "speeds,", sum(k for _, _, k in contacts), "constraint rows; KKT vs constraintDynamics",
          f"{worst:.1e}")


def actuate(model, data, q, v, tau, kkt, nc, ddq, actuated, arng, cmodels, cdatas, settings):
    """The actuated joints' efforts `tau_act` (beyond `tau`) for accelerations `a` of theirs: the
    KKT solution is `ddq + G tau_act` (`G`'s columns: the KKT solve with a unit effort at one
    actuated speed), so `tau_act = G_act^{-1} (a - ddq_act)`; cross-checked against
    constraintDynamics with `tau + S^T tau_act`."""
    nv = model.nv
    a = arng.normal(0, 1, len(actuated))
    unit = np.zeros((nv + nc, len(actuated)))
    for col, k in enumerate(actuated):
        unit[k, col] = 1.0
    g = np.linalg.solve(kkt, unit)[:nv]
    tau_act = np.linalg.solve(g[actuated], a - ddq[actuated])
    ddq_act = ddq + g @ tau_act
    total = tau.copy()
    total[actuated] += tau_act
    pin_ddq = pin.constraintDynamics(model, data, q, v, total, cmodels, cdatas, settings).copy()
    return {"a": a.tolist(), "tau": tau_act.tolist(), "ddq": ddq_act.tolist(),
            "agreement": max(relative(pin_ddq, ddq_act), relative(ddq_act[actuated], a))}


def coordinates_of(model, q, floating):
    """kane's coordinates from Pinocchio's q: the same (every joint here is revolute or
    prismatic with one coordinate, a ball's or a free base's quaternion x y z w in both)."""
    return np.array(q[:model.nq])


def main(record=record, sets=SETS, committed=os.path.join(HERE, "contacts"), states=STATES, description=__doc__):
    """The command line: every set of `sets` into `committed` (`states` each, a number or a
    dict by set), or the one robot --urdf names into --out, recorded in its manifest.tsv."""
    parser = argparse.ArgumentParser(description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--urdf")
    parser.add_argument("--name")
    parser.add_argument("--floating", action="store_true")
    parser.add_argument("--contacts")
    parser.add_argument("--out")
    parser.add_argument("--states", type=int, default=states if isinstance(states, int) else STATES)
    args = parser.parse_args()
    if args.urdf is None:
        for name, urdf, floating, contacts in sets:
            path = os.path.join(ROOT, urdf if urdf.endswith(".xml") else urdf + ".urdf")
            count = states if isinstance(states, int) else states[name]
            record(name, path, floating, parse(contacts), committed, count)
        return
    if not (args.name and args.out and args.contacts):
        parser.error("--urdf needs --name, --contacts and --out")
    record(args.name, args.urdf, args.floating, parse(args.contacts), args.out, args.states)
    path = os.path.join(args.out, "manifest.tsv")
    lines = []
    if os.path.exists(path):
        with open(path) as f:
            lines = [x for x in f.read().splitlines() if x and x.split("\t")[0] != args.name]
    lines.append("\t".join([args.name, "floating" if args.floating else "fixed", args.contacts,
                            os.path.abspath(args.urdf)]))
    with open(path, "w") as f:
        f.write("".join(x + "\n" for x in lines))


if __name__ == "__main__":
    main()
