#!/usr/bin/env python3
"""A URDF robot as plain numbers, for pinocchio_derivatives.cpp and pinocchio_codegen.cpp to
rebuild with the header-only API (a Model built by the wheel's shared library must not cross
into code compiled with -march=native: Eigen's alignment differs), and the states of a fixture
tests/reference/derivatives_pinocchio.py wrote (the states kane's side times too).

usage: export.py <urdf> <fixture.json> <model out> <states out> [--floating]
  model:  nq nv joints
          per joint: as bench/peers/export_robot.py (parent, type, axis, placement, inertia)
  states: the number of states, then per state, one line each: q (Pinocchio's, nq: a
          continuous joint's cos, sin), v, a, tau (nv each), then the fixture's ddq_dq and
          dtau_dq (nv x nv, row-major: Pinocchio's own, from its Python bindings)
The model is a file of its own so that the generated code's cache (pinocchio_codegen.cpp)
is keyed by the model alone, not by the states.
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


urdf, fixture_path, model_out, states_out = sys.argv[1:5]
floating = "--floating" in sys.argv[5:]
model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(urdf)
fixture = json.load(open(fixture_path))
with open(model_out, "w") as out:
    print(model.nq, model.nv, model.njoints - 1, file=out)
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
        print(" ".join(str(x) if isinstance(x, (int, str)) else repr(float(x)) for x in row), file=out)
with open(states_out, "w") as out:
    print(len(fixture["states"]), file=out)
    for s in fixture["states"]:
        print(numbers(configuration(model, np.array(s["q"]))), file=out)
        for key in ("v", "a", "tau", "ddq_dq", "dtau_dq"):
            print(numbers(s[key]), file=out)
