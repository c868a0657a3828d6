#!/usr/bin/env python3
"""Pinocchio's dynamics and analytic derivatives of kane's ball-joint models, as fixtures for
tests/derivatives.rs (`ball_joints_match_pinocchio_s_derivatives`).

The models are tests/reference/mjcf/balls.xml (a fixed-base chain and a branch: ball joints
through a joint `pos`, in rotated bodies, a hinge and a ball in one body, a skew slide) and
ragdoll.xml (a free torso, shoulders and hips on balls), read by Pinocchio's own MJCF parser
(a JointModelSpherical per ball; a body of two joints split in two first,
`one_joint_per_body`) with the file's <option gravity> set by hand (Pinocchio's parser does
not read it). Every state's dtau_dq is checked against Pinocchio's own central differences
before anything is written. Pinocchio is
independent of kane's importer and algorithms; tests/mjcf.rs checks the same models against
MuJoCo's dynamics (no derivatives there).

Conventions are kane's and Pinocchio's alike: a ball's (and a free flyer's) quaternion is
x y z w, its speeds the child's angular velocity in the child's axes (a free flyer's linear
speed in the base's axes), and the q derivatives are in the tangent space, along
integrate(q, dv) = q (+) exp(dv). For each model, 25 states (q: angles in [-pi, pi], slides in
[-0.1, 0.1], a free base's position in [-1, 1], unit quaternions uniform; v, a ~ N(0, 1),
tau ~ N(0, 5)), each matrix nv x nv row-major (25 states: 2 MB for the two models; every
state is generic, so more would repeat the same check):
  mass_matrix, bias, inverse_dynamics, u_dot   crba, nonLinearEffects, rnea, aba
  dtau_dq, dtau_dv, dtau_da   computeRNEADerivatives(q, v, a)
  ddq_dq, ddq_dv, ddq_dtau    computeABADerivatives(q, v, tau)
Numbers are written to 15 significant digits: 1e-15 relative, far below the tests' bounds.

Regenerate (committed, so the tests need no Pinocchio):
  /tmp/pin/bin/python tests/reference/spherical_pinocchio.py
"""
import json
import os
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
MODELS = ["balls", "ragdoll"]
STATES = 25
BASE = ["base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw"]


def flat(m):
    return [float(f"{x:.15g}") for x in np.asarray(m).flatten()]


def symmetric(upper):
    return np.triu(upper) + np.triu(upper, 1).T


def kane_coordinates(root):
    """kane's coordinate names, in MuJoCo's (the file's depth-first) joint order."""
    names = []
    for joint in root.find("worldbody").iter():
        if joint.tag == "freejoint" or (joint.tag == "joint" and joint.get("type") == "free"):
            names += BASE
        elif joint.tag == "joint":
            name = joint.get("name")
            names += [f"{name}_{s}" for s in ["qx", "qy", "qz", "qw"]] if joint.get("type") == "ball" else [name]
    return names


def draw(model, rng):
    q = pin.neutral(model)
    for j in model.joints[1:]:
        for part in (j.extract().joints if j.shortname() == "JointModelComposite" else [j]):
            kind = part.shortname()
            at = part.idx_q
            if kind in ("JointModelSpherical", "JointModelFreeFlyer"):
                quat = rng.normal(0, 1, 4)
                start = at + (3 if kind == "JointModelFreeFlyer" else 0)
                if kind == "JointModelFreeFlyer":
                    q[at:at + 3] = rng.uniform(-1, 1, 3)
                q[start:start + 4] = quat / np.linalg.norm(quat)
            elif "Prismatic" in kind:
                q[at] = rng.uniform(-0.1, 0.1)
            else:
                q[at] = rng.uniform(-np.pi, np.pi)
    return q


def one_joint_per_body(root):
    """The model with each body of several joints split into a chain of bodies of one joint
    each, at the body's frame (massless but the last, which keeps the inertial and the
    children): the same motion, as MuJoCo composes a body's joints in order. Pinocchio makes a
    JointModelComposite of a body's joints, and its computeRNEADerivatives is wrong for a ball
    inside one (pinocchio 4.1: the ball's dtau_dq columns miss by O(1) against central
    differences along its own integrate; the composite's other quantities agree with MuJoCo's
    and kane's)."""
    for body in list(root.iter("body")):
        joints = [e for e in body if e.tag == "joint"]
        for joint in joints[1:]:
            body.remove(joint)
        inner = body
        for joint in joints[1:]:
            child = ET.Element("body", {"name": f"{body.get('name')}_{joint.get('name')}"})
            child.append(joint)
            for e in [e for e in inner if e.tag not in ("joint",)]:
                inner.remove(e)
                child.append(e)
            inner.append(child)
            inner = child
    return root


def tangent_check(model, data, q, v, a, dtau_dq):
    """Pinocchio's dtau_dq against its own central differences along integrate: O(h^2) with
    h = 1e-6, plus rounding 1e-16 |tau| / h, under 1e-6 relative to the matrix."""
    h = 1e-6
    numeric = np.zeros((model.nv, model.nv))
    for k in range(model.nv):
        e = np.zeros(model.nv)
        e[k] = h
        up = pin.rnea(model, data, pin.integrate(model, q, e), v, a)
        down = pin.rnea(model, data, pin.integrate(model, q, -e), v, a)
        numeric[:, k] = (up - down) / (2 * h)
    error = np.linalg.norm(numeric - dtau_dq) / np.linalg.norm(dtau_dq)
    assert error < 1e-6, f"computeRNEADerivatives' dtau_dq is off its central differences by {error:.1e}"


def load(path):
    """Pinocchio's model of the MJCF file at `path` (a body of several joints split first, the
    file's gravity set) and kane's coordinate names."""
    root = ET.parse(path).getroot()
    with tempfile.NamedTemporaryFile("w", suffix=".xml") as split:
        split.write(ET.tostring(one_joint_per_body(ET.parse(path).getroot()), encoding="unicode"))
        split.flush()
        model = pin.buildModelFromMJCF(split.name)
    option = root.find("option")
    gravity = [float(x) for x in (option.get("gravity") if option is not None else "0 0 -9.81").split()]
    model.gravity = pin.Motion(np.array(gravity), np.zeros(3))
    return model, kane_coordinates(root)


def record(name):
    model, coordinates = load(os.path.join(HERE, "mjcf", name + ".xml"))
    data = model.createData()
    rng = np.random.default_rng(20261221)
    states = []
    for _ in range(STATES):
        q = draw(model, rng)
        v, a, tau = rng.normal(0, 1, model.nv), rng.normal(0, 1, model.nv), rng.normal(0, 5, model.nv)
        mass = symmetric(pin.crba(model, data, q).copy())
        bias = pin.nonLinearEffects(model, data, q, v).copy()
        rnea = pin.rnea(model, data, q, v, a).copy()
        u_dot = pin.aba(model, data, q, v, tau).copy()
        dtau_dq, dtau_dv, dtau_da = (x.copy() for x in pin.computeRNEADerivatives(model, data, q, v, a))
        tangent_check(model, data, q, v, a, dtau_dq)
        ddq_dq, ddq_dv, ddq_dtau = (x.copy() for x in pin.computeABADerivatives(model, data, q, v, tau))
        states.append({
            "q": q.tolist(), "v": v.tolist(), "a": a.tolist(), "tau": tau.tolist(),
            "mass_matrix": flat(mass), "bias": flat(bias), "inverse_dynamics": flat(rnea), "u_dot": flat(u_dot),
            "dtau_dq": flat(dtau_dq), "dtau_dv": flat(dtau_dv), "dtau_da": flat(symmetric(dtau_da)),
            "ddq_dq": flat(ddq_dq), "ddq_dv": flat(ddq_dv), "ddq_dtau": flat(symmetric(ddq_dtau)),
        })
    assert len(coordinates) == model.nq, (coordinates, model.nq)
    out = {"robot": name, "pinocchio": pin.__version__, "coordinates": coordinates, "states": states}
    target = os.path.join(HERE, "spherical", name + ".json")
    with open(target, "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")
    print(target, model.nq, model.nv)


if __name__ == "__main__":
    os.makedirs(os.path.join(HERE, "spherical"), exist_ok=True)
    for name in MODELS:
        record(name)
