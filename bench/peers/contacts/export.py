#!/usr/bin/env python3
"""A contact set of a URDF robot as plain numbers, for pinocchio_contacts.cpp to rebuild with
the header-only API (a Model built by the wheel's shared library must not cross into code
compiled with -march=native: Eigen's alignment differs), with the states of a fixture
tests/reference/contacts_pinocchio.py wrote (the states kane's side times too).

usage: export.py <urdf> <fixture.json> [--floating]  -> stdout
  nq nv joints contacts states
  per joint: as bench/peers/export_robot.py (parent, type, axis, placement, inertia)
  per contact: <parent joint> <rows: 3 or 6> <frame placement in the joint: R (9, row-major), p (3)>
  per state, one line each: q (Pinocchio's, nq), v, tau, the fixture's ddq (nv), lambda (rows)
"""
import json
import os
import sys

import numpy as np
import pinocchio as pin

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tests", "reference"))
from robots_pinocchio import configuration  # noqa: E402


def numbers(xs):
    return " ".join(repr(float(x)) for x in xs)


floating = "--floating" in sys.argv[3:]
model = pin.buildModelFromUrdf(sys.argv[1], pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(sys.argv[1])
fixture = json.load(open(sys.argv[2]))
contacts = fixture["contacts"]
states = fixture["states"]
print(model.nq, model.nv, model.njoints - 1, len(contacts), len(states))
for i in range(1, model.njoints):
    j = model.joints[i]
    kind = j.shortname().replace("JointModel", "")
    axis = [0.0, 0.0, 0.0]
    if kind in ("RevoluteUnaligned", "PrismaticUnaligned"):
        axis = list(j.extract().axis)
    elif kind not in ("RX", "RY", "RZ", "PX", "PY", "PZ", "FreeFlyer"):
        sys.exit(f"joint {model.names[i]}: {kind} is not exported")
    M = model.jointPlacements[i]
    I = model.inertias[i]
    t = I.inertia
    row = [model.parents[i], kind] + axis + list(M.rotation.flatten()) + list(M.translation)
    row += [I.mass] + list(I.lever) + [t[0, 0], t[0, 1], t[1, 1], t[0, 2], t[1, 2], t[2, 2]]
    print(" ".join(str(x) if isinstance(x, (int, str)) else repr(float(x)) for x in row))
for c in contacts:
    frame = model.frames[model.getFrameId(c["frame"], pin.FrameType.BODY)]
    placement = frame.placement
    print(frame.parentJoint, c["rows"], numbers(list(placement.rotation.flatten()) + list(placement.translation)))
for s in states:
    print(numbers(configuration(model, np.array(s["q"]))))
    for key in ("v", "tau", "ddq", "lambda"):
        print(numbers(s[key]))
