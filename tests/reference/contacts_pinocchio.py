#!/usr/bin/env python3
"""Pinocchio's constrained dynamics of robots held by contacts, as fixtures for tests/contacts.rs.

For each contact set (a URDF robot, fixed or floating base, frames held as point contacts
(CONTACT_3D) or rigid ones (CONTACT_6D), in LOCAL_WORLD_ALIGNED) and N random consistent states
(coordinates as robots_pinocchio.py draws them; velocities projected onto the null space of the
contact Jacobian, so every contact frame is at rest; random efforts) it records
  ddq, lambda          the KKT solution of  M ddq - J^T lambda = tau - nle,  J ddq = -gamma,
                       solved densely (numpy, LU), with Pinocchio's M (crba), nle, J
                       (getFrameJacobian, LOCAL_WORLD_ALIGNED, the contact's rows) and gamma
                       (getFrameClassicalAcceleration at ddq = 0, linear then angular);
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

# (fixture name, URDF of robots/urdf, floating base, contacts)
SETS = [
    ("solo12_four_feet", "solo12", True, "FL_FOOT,FR_FOOT,HL_FOOT,HR_FOOT"),
    ("solo12_diagonal", "solo12", True, "FL_FOOT,HR_FOOT"),
    ("panda_hand_held", "panda", False, "panda_hand_tcp:6d"),
    ("ur5_tool_pinned", "ur5", False, "tool0"),
]
STATES = 100
AGREE = 1e-9


def parse(contacts):
    out = []
    for spec in contacts.split(","):
        frame, _, kind = spec.partition(":")
        if kind not in ("", "3d", "6d"):
            raise SystemExit(f"contact {spec}: the kind is 3d or 6d")
        out.append((frame, 6 if kind == "6d" else 3))
    return out


def relative(x, ref):
    n = np.linalg.norm(ref)
    return np.linalg.norm(x - ref) / n if n > 0 else np.linalg.norm(x - ref)


def record(name, path, floating, contacts, out_dir, count):
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(path)
    data = model.createData()
    frames = [model.getFrameId(f, pin.FrameType.BODY) for f, _ in contacts]
    kinds = [pin.ContactType.CONTACT_6D if k == 6 else pin.ContactType.CONTACT_3D for _, k in contacts]
    cmodels = pin.StdVec_RigidConstraintModel([
        pin.RigidConstraintModel(kind, model, model.frames[f].parentJoint, model.frames[f].placement,
                                 pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        for f, kind in zip(frames, kinds)])
    cdatas = pin.StdVec_RigidConstraintData([c.createData() for c in cmodels])
    pin.initConstraintDynamics(model, data, cmodels, cdatas)
    settings = pin.ProximalSettings(1e-14, 1e-12, 20)
    rng = np.random.default_rng(20261220)
    states, worst = [], 0.0
    for _ in range(count):
        theta = np.array(joint_values(model, rng, floating))
        q = configuration(model, theta)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        jac = np.vstack([pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)[:k]
                         for f, (_, k) in zip(frames, contacts)])
        v = rng.normal(0, 1, model.nv)
        v = v - np.linalg.pinv(jac) @ (jac @ v)
        tau = rng.normal(0, 5, model.nv)
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        pin.updateFramePlacements(model, data)
        gamma = np.concatenate([
            np.concatenate([a.linear, a.angular])[:k]
            for a, (_, k) in zip((pin.getFrameClassicalAcceleration(model, data, f, pin.LOCAL_WORLD_ALIGNED)
                                  for f in frames), contacts)])
        m = pin.crba(model, data, q).copy()
        m = np.triu(m) + np.triu(m, 1).T
        nle = pin.nonLinearEffects(model, data, q, v)
        nc = jac.shape[0]
        kkt = np.block([[m, -jac.T], [jac, np.zeros((nc, nc))]])
        sol = np.linalg.solve(kkt, np.concatenate([tau - nle, -gamma]))
        ddq, lam = sol[:model.nv], sol[model.nv:]
        pin_ddq = pin.constraintDynamics(model, data, q, v, tau, cmodels, cdatas, settings).copy()
        pin_lam = data.lambda_c.copy()
        worst = max(worst, relative(pin_ddq, ddq), relative(pin_lam, lam))
        states.append({"q": theta.tolist(), "v": v.tolist(), "tau": tau.tolist(), "ddq": ddq.tolist(),
                       "lambda": lam.tolist(), "pin_ddq": pin_ddq.tolist(), "pin_lambda": pin_lam.tolist(),
                       "kkt_condition": float(np.linalg.cond(kkt))})
    if not worst <= AGREE:
        raise SystemExit(f"{name}: constraintDynamics and the dense KKT solve differ by {worst:.1e}")
    coordinates = BASE + list(model.names[2:]) if floating else list(model.names[1:])
    out = {"set": name, "pinocchio": pin.__version__, "floating": floating, "coordinates": coordinates,
           "contacts": [{"frame": f, "rows": k} for f, k in contacts], "kkt_vs_constraint_dynamics": worst,
           "states": states}
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name + ".json"), "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")
    print(name, model.nv, "speeds,", sum(k for _, k in contacts), "constraints; KKT vs constraintDynamics",
          f"{worst:.1e}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--urdf")
    parser.add_argument("--name")
    parser.add_argument("--floating", action="store_true")
    parser.add_argument("--contacts")
    parser.add_argument("--out")
    parser.add_argument("--states", type=int, default=STATES)
    args = parser.parse_args()
    if args.urdf is None:
        for name, urdf, floating, contacts in SETS:
            record(name, os.path.join(ROOT, "robots", "urdf", urdf + ".urdf"), floating, parse(contacts),
                   os.path.join(HERE, "contacts"), STATES)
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
