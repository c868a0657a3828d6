#!/usr/bin/env python3
"""Pinocchio's model of a URDF robot as plain numbers, for pinocchio_robot.cpp to rebuild
with the header-only API (a Model built by the wheel's shared library must not cross into
code compiled with -march=native: Eigen's alignment differs). Also the timing state: the
first state of tests/reference/robots/<robot>.json, which kane's timing uses too.

usage: export_robot.py <urdf> <fixture.json> [--floating]  -> stdout
  nq nv joints
  per joint: <parent> <type> <axis x y z> <R (9, row-major)> <p (3)> <mass> <lever (3)> <I (6: xx xy yy xz yz zz)>
  q, v, a, tau (one line each)
"""
import json
import sys

import pinocchio as pin

floating = "--floating" in sys.argv[3:]
model = pin.buildModelFromUrdf(sys.argv[1], pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(sys.argv[1])
state = json.load(open(sys.argv[2]))["states"][0]
print(model.nq, model.nv, model.njoints - 1)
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
for key in ("q", "v", "a", "tau"):
    print(" ".join(repr(float(x)) for x in state[key]))
