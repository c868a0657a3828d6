#!/usr/bin/env python3
"""Pinocchio's analytic derivatives of the URDF robots in robots/urdf, as fixtures for
tests/derivatives.rs.

Pinocchio's derivative recursions (Carpentier and Mansard, RSS 2018) are independent of
kane's forward mode on its own graph. For each robot and 100 random states (drawn as
tests/reference/robots_pinocchio.py draws them) it records, each matrix nv x nv row-major:
  dtau_dq, dtau_dv, dtau_da   computeRNEADerivatives(q, v, a)
  ddq_dq, ddq_dv, ddq_dtau    computeABADerivatives(q, v, tau)
(ddq_dtau is M^{-1}; the script checks it against computeMinverse, and ddq_dq against
-M^{-1} dtau_dq at a = aba(q, v, tau), before writing anything.) A free flyer's q
derivatives are in the tangent space, along integrate(q, dv): dv in the base's axes.
Numbers are written to 15 significant digits: 1e-15 relative, far below the tests' 1e-10.

Regenerate (the fixtures are committed so the tests need no Pinocchio):
  /tmp/pin/bin/python tests/reference/derivatives_pinocchio.py

Any other URDF file (robots kane has never seen; not committed):
  /tmp/pin/bin/python tests/reference/derivatives_pinocchio.py --urdf <file> --name <name> \
      [--floating] --out <dir> [--states N]
writes <dir>/<name>.json and a line in <dir>/manifest.tsv, which tests/derivatives.rs's ignored
`unseen_robots_derivatives_match_pinocchio` reads (KANE_DERIVATIVE_FIXTURES=<dir>).
"""
import json
import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from robots_pinocchio import BASE, configuration, joint_values, main  # noqa: E402



def symmetric(upper):
    """A symmetric matrix from the upper triangle Pinocchio fills."""
    return np.triu(upper) + np.triu(upper, 1).T


def flat(m):
    return [float(f"{x:.15g}") for x in np.asarray(m).flatten()]


def record(name, path, floating, out_dir, count):
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(path)
    data = model.createData()
    rng = np.random.default_rng(20261221)
    states = []
    for _ in range(count):
        theta = np.array(joint_values(model, rng, floating))
        q = configuration(model, theta)
        v, a, tau = rng.normal(0, 1, model.nv), rng.normal(0, 1, model.nv), rng.normal(0, 5, model.nv)
        dtau_dq, dtau_dv, dtau_da = (x.copy() for x in pin.computeRNEADerivatives(model, data, q, v, a))
        dtau_da = symmetric(dtau_da)
        ddq_dq, ddq_dv, ddq_dtau = (x.copy() for x in pin.computeABADerivatives(model, data, q, v, tau))
        ddq_dtau = symmetric(ddq_dtau)
        minv = symmetric(pin.computeMinverse(model, data, q).copy())
        u_dot = pin.aba(model, data, q, v, tau)
        at_aba = pin.computeRNEADerivatives(model, data, q, v, u_dot)[0].copy()
        # Two solves with M, each backward stable: within 2 cond(M) eps of each other
        # (16 for the products and sums around them).
        cond = np.linalg.cond(symmetric(pin.crba(model, data, q).copy()))
        if not cond < 1e14:
            print(f"{path}: not recorded: its mass matrix is singular (condition number {cond:.1e})")
            return False
        bound = 16 * np.finfo(float).eps * cond
        assert np.linalg.norm(ddq_dtau - minv) <= bound * np.linalg.norm(minv), "ddq_dtau is computeMinverse"
        assert np.linalg.norm(ddq_dq + minv @ at_aba) <= bound * np.linalg.norm(ddq_dq), \
            "ddq_dq is -M^{-1} dtau_dq at a = aba"
        states.append({
            "q": theta.tolist(), "v": v.tolist(), "a": a.tolist(), "tau": tau.tolist(),
            "dtau_dq": flat(dtau_dq), "dtau_dv": flat(dtau_dv), "dtau_da": flat(dtau_da),
            "ddq_dq": flat(ddq_dq), "ddq_dv": flat(ddq_dv), "ddq_dtau": flat(ddq_dtau),
        })
    coordinates = BASE + list(model.names[2:]) if floating else list(model.names[1:])
    out = {"robot": name, "pinocchio": pin.__version__, "coordinates": coordinates, "states": states}
    target = os.path.join(out_dir, name + ".json")
    with open(target, "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")
    print(target, model.nq, model.nv)
    return True


if __name__ == "__main__":
    main(record, os.path.join(HERE, "derivatives"), __doc__)
