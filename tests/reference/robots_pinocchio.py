#!/usr/bin/env python3
"""Pinocchio's dynamics of the URDF robots in robots/urdf, as fixtures for tests/robots.rs.

Pinocchio (Featherstone's spatial-vector algorithms: ABA, RNEA, CRBA) is independent of kane's
symbolic Kane's-method derivation. For each robot (fixed base) and 100 random states it records
  aba   u' = ABA(q, v, tau)        rnea  tau = RNEA(q, v, a)
  crba  M(q), symmetrised (Pinocchio fills the upper triangle), row-major
  nle   C(q, v) v + g(q)           g     computeGeneralizedGravity(q)
  poses      per link (BODY frame): oMf translation (3) and rotation (9, row-major)
  jacobians  per link: getFrameJacobian(LOCAL_WORLD_ALIGNED), 6 x nv row-major
  frame_acceleration_bias  per link: getFrameClassicalAcceleration at a = 0 (linear, angular)
The joint order is Pinocchio's (model.names[1:]); the test checks it is kane's.

Regenerate (the fixtures are committed so the tests need no Pinocchio):
  python3 -m venv /tmp/pin && /tmp/pin/bin/pip install pin==4.1.0
  /tmp/pin/bin/python tests/reference/robots_pinocchio.py

Any other URDF file (robots kane has never seen; these fixtures are not committed):
  /tmp/pin/bin/python tests/reference/robots_pinocchio.py --urdf <file> --name <name> [--floating] \
      --out <dir> [--states N]
writes <dir>/<name>.json in the same format (N states, 100 by default) and records the robot in
<dir>/manifest.tsv (name, fixed or floating, the URDF's absolute path: one robot a line), which
tests/robots.rs's ignored `unseen_robots_match_pinocchio` reads (tests/reference/unseen_robots.sh).
Mimic joints are independent joints, as Pinocchio's buildModelFromUrdf reads them by default (kane:
`Import::mimic(Mimic::Independent)`).
"""
import argparse
import json
import os

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
# (fixture name, URDF file, floating base)
ROBOTS = [("panda", "panda", False), ("ur5", "ur5", False), ("solo12", "solo12", False),
          ("solo12_floating", "solo12", True)]
BASE = ["base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw"]
STATES = 100


def joint_values(model, rng, floating):
    """Random coordinates: a free base's position in [-1, 1] m and a uniformly random unit
    quaternion (x, y, z, w), then per movable joint an angle in [-pi, pi] or a slide in
    [-0.1, 0.1] m."""
    theta = []
    if floating:
        quat = rng.normal(0, 1, 4)
        theta = list(rng.uniform(-1, 1, 3)) + list(quat / np.linalg.norm(quat))
    for j in model.joints[2 if floating else 1:]:
        prismatic = "P" in j.shortname().replace("JointModel", "")[:1]
        theta.append(rng.uniform(-0.1, 0.1) if prismatic else rng.uniform(-np.pi, np.pi))
    return np.array(theta)


def configuration(model, theta):
    """Pinocchio's q from one coordinate per joint (a continuous joint takes cos, sin)."""
    q = pin.neutral(model)
    if model.joints[1].shortname() == "JointModelFreeFlyer":
        q[:7] = theta[:7]
        return configuration_of_joints(model, q, theta[7:], 2)
    return configuration_of_joints(model, q, theta, 1)


def configuration_of_joints(model, q, theta, first):
    for j, x in zip(model.joints[first:], theta):
        if j.nq == 2:
            q[j.idx_q:j.idx_q + 2] = [np.cos(x), np.sin(x)]
        else:
            q[j.idx_q] = x
    return q


def record(name, path, floating, out_dir=os.path.join(HERE, "robots"), count=STATES):
    """Write <out_dir>/<name>.json: the robot in the URDF file at `path`, `count` states."""
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(path)
    # One coordinate per revolute or prismatic joint (a continuous one takes cos, sin) is what
    # joint_values draws; anything else (a planar or floating joint in the file) is not kane's.
    for j, joint_name in list(zip(model.joints, model.names))[2 if floating else 1:]:
        if j.nv != 1 or j.shortname().replace("JointModel", "")[:1] not in "RP":
            raise SystemExit(f"{path}: joint {joint_name} is a {j.shortname()}, not revolute or prismatic")
    data = model.createData()
    rng = np.random.default_rng(20261217)
    # Every URDF link (Pinocchio's BODY frames), root first, then depth-first as kane lists them.
    links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
    states = []
    for _ in range(count):
        theta = np.array(joint_values(model, rng, floating))
        q = configuration(model, theta)
        v, a, tau = rng.normal(0, 1, model.nv), rng.normal(0, 1, model.nv), rng.normal(0, 5, model.nv)
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        pin.updateFramePlacements(model, data)
        pin.computeJointJacobians(model, data, q)
        poses, jacobians, biases = [], [], []
        for link in links:
            f = model.getFrameId(link, pin.FrameType.BODY)  # a joint may have the link's name
            poses += data.oMf[f].translation.tolist() + data.oMf[f].rotation.flatten().tolist()
            jacobians += pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED).flatten().tolist()
            acc = pin.getFrameClassicalAcceleration(model, data, f, pin.LOCAL_WORLD_ALIGNED)
            biases += acc.linear.tolist() + acc.angular.tolist()
        m = pin.crba(model, data, q).copy()
        m = np.triu(m) + np.triu(m, 1).T
        states.append({
            "q": theta.tolist(), "v": v.tolist(), "a": a.tolist(), "tau": tau.tolist(),
            "aba": pin.aba(model, data, q, v, tau).tolist(),
            "rnea": pin.rnea(model, data, q, v, a).tolist(),
            "crba": m.flatten().tolist(),
            "nle": pin.nonLinearEffects(model, data, q, v).tolist(),
            "g": pin.computeGeneralizedGravity(model, data, q).tolist(),
            "poses": poses, "jacobians": jacobians, "frame_acceleration_bias": biases,
        })
    coordinates = BASE + list(model.names[2:]) if floating else list(model.names[1:])
    out = {"robot": name, "pinocchio": pin.__version__, "coordinates": coordinates, "frames": links,
           "states": states}
    path = os.path.join(out_dir, name + ".json")
    with open(path, "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")
    print(path, model.nq, model.nv)
    return True


def add_to_manifest(out_dir, name, urdf, floating):
    """Record the robot in <out_dir>/manifest.tsv (replacing an earlier line of that name)."""
    path = os.path.join(out_dir, "manifest.tsv")
    lines = []
    if os.path.exists(path):
        with open(path) as f:
            lines = [line for line in f.read().splitlines() if line and line.split("\t")[0] != name]
    lines.append("\t".join([name, "floating" if floating else "fixed", os.path.abspath(urdf)]))
    with open(path, "w") as f:
        f.write("".join(line + "\n" for line in lines))


def main(record=record, committed=os.path.join(HERE, "robots"), description=__doc__):
    """The command line of this script and of the scripts built on it: `record(name, urdf,
    floating, out_dir, count)` writes one fixture (returning whether it did), into `committed`
    for the committed robots, or, with --urdf, into --out with a line in its manifest."""
    parser = argparse.ArgumentParser(description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--urdf", help="a URDF file (without it: the committed fixtures of robots/urdf)")
    parser.add_argument("--name", help="the fixture's name (<name>.json)")
    parser.add_argument("--floating", action="store_true", help="free the root link (JointModelFreeFlyer)")
    parser.add_argument("--out", help="the directory to write <name>.json and manifest.tsv into")
    parser.add_argument("--states", type=int, default=STATES, help=f"random states (default {STATES})")
    args = parser.parse_args()
    if args.urdf is None:
        if args.name or args.floating or args.out or args.states != STATES:
            parser.error("--name, --floating, --out and --states go with --urdf")
        for name, urdf, floating in ROBOTS:
            record(name, os.path.join(ROOT, "robots", "urdf", urdf + ".urdf"), floating, committed, STATES)
        return
    if not (args.name and args.out):
        parser.error("--urdf needs --name and --out")
    if "\t" in args.name or "/" in args.name or "\t" in os.path.abspath(args.urdf):
        parser.error("the name and the URDF's path go in a tab-separated manifest")
    os.makedirs(args.out, exist_ok=True)
    if record(args.name, args.urdf, args.floating, args.out, args.states):
        add_to_manifest(args.out, args.name, args.urdf, args.floating)


if __name__ == "__main__":
    main()
