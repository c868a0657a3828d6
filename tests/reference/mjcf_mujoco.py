#!/usr/bin/env python3
"""MuJoCo's dynamics of the MJCF models in tests/reference/mjcf/, as fixtures for tests/mjcf.rs.

MuJoCo (its own compiler of the XML, its recursive algorithms: CRB for the mass matrix, RNE for
the bias and inverse dynamics, its forward dynamics) is independent of kane's importer and
derivation. Damping, armature, stiffness, frictionloss and gravity compensation are zeroed, and
constraints (limits, contacts), springs, dampers and actuation disabled: the rigid bodies'
equations, which kane derives. For each model and 100 states it records, in kane's convention
(below),
  M      the mass matrix (mj_fullM), lower triangle row by row, for the first 10 states
  bias   mj_rne(flg_acc=0): C(q, v) v + g(q)
  id     mj_rne(flg_acc=1) at the acceleration a: M a + bias
  u_dot  qacc of mj_forward with qfrc_applied = tau
The states are not stored: both sides draw them from the same xorshift generator
(tests/support.rs `Rng`), seeded per model, in this order per state: q (coordinates in
[-1.5, 1.5]; a free joint's position too, and its quaternion's x y z w in [-1, 1] divided by
their norm), v in [-2, 2], a in [-3, 3], tau in [-4, 4]; the fixture keeps their sum, which the
test checks it reproduces.

A ball joint's quaternion is drawn as a free joint's (after it, in joint order) and is x y z w
in kane, w x y z in MuJoCo; its speeds are the body's angular velocity relative to its parent in
the body's axes in both.

kane's free joint against MuJoCo's (derived, see kane-sym/src/mjcf/mod.rs): the same position;
the quaternion x y z w (kane) is w x y z (MuJoCo); kane's linear speed is the body origin's
velocity in the body's axes, MuJoCo's in the world's, v_mj = R v (R: body to world), the angular
speed is in the body's axes in both. So qvel = T u with T = diag(R, I); d/dt qvel = T u' + [R (w x v); 0];
efforts tau_mj = T^-T tau = diag(R, I) tau; and kane's M = T^T M_mj T, bias = T^T (c + M_mj T' u),
inverse dynamics T^T rne(T a + T' u), u' = T^-1 (qacc - T' u).

Regenerate (the fixtures are committed so the tests need no MuJoCo):
  python3 -m venv /tmp/mjvenv && /tmp/mjvenv/bin/pip install mujoco==4.2.0
  /tmp/mjvenv/bin/python tests/reference/mjcf_mujoco.py
"""
import json
import math
import os

import mujoco
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
MODELS = ["ur5", "panda", "solo12", "cheetah", "walker", "humanoid", "shapes", "frames", "balls", "ragdoll"]
STATES = 100
FULL_M = 10
MASK = (1 << 64) - 1


class Rng:
    """tests/support.rs's xorshift: the same numbers, bit for bit."""

    def __init__(self, seed):
        self.x = seed

    def unit(self):
        x = self.x
        x ^= (x << 13) & MASK
        x ^= x >> 7
        x ^= (x << 17) & MASK
        self.x = x
        return (x >> 11) / float(1 << 53)

    def range(self, a, b):
        return a + (b - a) * self.unit()


def seed(name):
    """A model's seed: its name's bytes, FNV-1a (tests/mjcf.rs has the same)."""
    h = 0xcbf29ce484222325
    for b in name.encode():
        h = ((h ^ b) * 0x100000001b3) & MASK
    return h


def state(rng, quaternions, nq, nv):
    q = [rng.range(-1.5, 1.5) for _ in range(nq)]
    for i in quaternions:
        quat = [rng.range(-1.0, 1.0) for _ in range(4)]
        norm = math.sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3])
        q[i:i + 4] = [c / norm for c in quat]
    v = [rng.range(-2.0, 2.0) for _ in range(nv)]
    a = [rng.range(-3.0, 3.0) for _ in range(nv)]
    tau = [rng.range(-4.0, 4.0) for _ in range(nv)]
    return q, v, a, tau


def rigid(model):
    """The rigid bodies' equations only."""
    model.dof_damping[:] = 0
    model.dof_armature[:] = 0
    model.jnt_stiffness[:] = 0
    model.dof_frictionloss[:] = 0
    model.body_gravcomp[:] = 0
    d = mujoco.mjtDisableBit
    model.opt.disableflags |= d.mjDSBL_CONSTRAINT | d.mjDSBL_SPRING | d.mjDSBL_DAMPER | d.mjDSBL_ACTUATION


def record(name):
    model = mujoco.MjModel.from_xml_path(os.path.join(HERE, "mjcf", name + ".xml"))
    rigid(model)
    data = mujoco.MjData(model)
    free = model.njnt > 0 and model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert all(t != mujoco.mjtJoint.mjJNT_FREE for t in model.jnt_type[1:])
    nq, nv = model.nq, model.nv
    # Where each unit quaternion's x y z w (kane's order) starts: a free joint's at 3, a ball's
    # at its qposadr.
    quaternions = [3] if free else []
    balls = [int(model.jnt_qposadr[j]) for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_BALL]
    quaternions += balls
    rng = Rng(seed(name))
    out = {"model": name, "seed": seed(name), "coordinates": [], "balls": [], "states": [], "input_sum": 0.0}
    for j in range(model.njnt):
        joint = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint{j}"
        out["coordinates"].append(joint)
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_BALL:
            out["balls"].append(joint)
    total = 0.0
    for k in range(STATES):
        q, v, a, tau = state(rng, quaternions, nq, nv)
        total += sum(q) + sum(v) + sum(a) + sum(tau)
        out["states"].append(evaluate(model, data, free, balls, *map(np.array, (q, v, a, tau)), k < FULL_M))
    out["input_sum"] = total
    return out


def evaluate(model, data, free, balls, q, v, a, tau, full):
    nv = model.nv
    T = np.eye(nv)
    qpos = q.copy()
    for i in balls:
        qpos[i:i + 4] = [q[i + 3], q[i], q[i + 1], q[i + 2]]  # x y z w -> w x y z
    Tdot_u = np.zeros(nv)
    if free:
        qpos[3:7] = [q[6], q[3], q[4], q[5]]  # x y z w -> w x y z
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, qpos[3:7])
        R = R.reshape(3, 3)
        T[:3, :3] = R
        Tdot_u[:3] = R @ np.cross(v[3:6], v[:3])
    data.qpos[:] = qpos
    data.qvel[:] = T @ v
    data.qfrc_applied[:] = np.linalg.solve(T.T, tau)
    data.ctrl[:] = 0
    mujoco.mj_forward(model, data)
    u_dot = np.linalg.solve(T, data.qacc - Tdot_u)
    M = np.zeros((nv, nv))
    mujoco.mj_fullM(model, data, M)
    c = np.zeros(nv)
    mujoco.mj_rne(model, data, 0, c)
    data.qacc[:] = T @ a + Tdot_u
    rne = np.zeros(nv)
    mujoco.mj_rne(model, data, 1, rne)
    s = {
        "bias": list(T.T @ (c + M @ Tdot_u)),
        "id": list(T.T @ rne),
        "u_dot": list(u_dot),
    }
    if full:
        Mk = T.T @ M @ T
        s["M"] = [Mk[i, j] for i in range(nv) for j in range(i + 1)]
    return s


if __name__ == "__main__":
    os.makedirs(os.path.join(HERE, "mjcf"), exist_ok=True)
    for name in MODELS:
        fixture = record(name)
        with open(os.path.join(HERE, "mjcf", name + ".json"), "w") as f:
            json.dump(fixture, f, separators=(",", ":"))
        print(name, len(fixture["coordinates"]), "joints")
