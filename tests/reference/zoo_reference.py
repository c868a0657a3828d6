#!/usr/bin/env python3
"""Independent high-precision references for the zoo's multibody models.

Reads kane-eval's input JSON ({"model": ..., "cases": [...]}) on stdin and writes kane-eval's
output JSON. Each model is solved by a different formulation than kane's, with kinematics
written out by hand, in 60-digit decimal arithmetic (standard library only):

- pendulum_cart_<n>: d'Alembert's principle numerically (hand-written positions, velocities
  and velocity-dependent accelerations of the point masses), mass matrix solved directly;
- four_bar, chaplygin_sleigh: Lagrange multipliers on the unconstrained coordinates; the
  generalized constraint force is Phi_q^T lambda;
- rolling_disc: Newton-Euler for the disc with the contact force as an unknown; the
  generalized constraint force is the contact force on the disc's contact point's partial
  velocities.
"""
import json
import os
import sys
from decimal import Decimal as D, getcontext

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from decimal_math import cos, num, sin, solve  # noqa: E402

getcontext().prec = 60


def add(u, v):
    return [u[i] + v[i] for i in range(3)]


def sub(u, v):
    return [u[i] - v[i] for i in range(3)]


def scale(s, u):
    return [s * x for x in u]


def dot(u, v):
    return sum(u[i] * v[i] for i in range(3))


def cross(u, v):
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def pendulum_cart(c, n):
    q = [num(c["q"][f"q{i}"]) for i in range(n + 1)]
    u = [num(c["u"][f"u{i}"]) for i in range(n + 1)]
    m = [num(c["params"][f"m{i}"]) for i in range(n + 1)]
    l = [None] + [num(c["params"][f"l{i}"]) for i in range(1, n + 1)]
    g, F = num(c["params"]["g"]), num(c["inputs"]["F"])
    N = n + 1
    sq, cq = [None] + [sin(x) for x in q[1:]], [None] + [cos(x) for x in q[1:]]
    zero = (D(0), D(0))
    # Partial velocities of mass i (2D): d v_i / d u_r.
    vr = [[(D(1), D(0)) if r == 0 else (-l[r] * sq[r], l[r] * cq[r]) if r <= i else zero for r in range(N)] for i in range(N)]
    # Acceleration of mass i with u' = 0: the centripetal terms.
    a0 = [(-sum(l[k] * cq[k] * u[k] ** 2 for k in range(1, i + 1)), -sum(l[k] * sq[k] * u[k] ** 2 for k in range(1, i + 1))) for i in range(N)]
    M = [[sum(m[i] * (vr[i][r][0] * vr[i][s][0] + vr[i][r][1] * vr[i][s][1]) for i in range(N)) for s in range(N)] for r in range(N)]
    # Active forces: F on the cart along x, gravity -m_i g along y.
    Fg = [sum((F if i == 0 else D(0)) * vr[i][r][0] - m[i] * g * vr[i][r][1] for i in range(N)) for r in range(N)]
    L = [sum(m[i] * (a0[i][0] * vr[i][r][0] + a0[i][1] * vr[i][r][1]) for i in range(N)) for r in range(N)]
    ud = solve(M, [Fg[r] - L[r] for r in range(N)])
    qd = {f"q{i}": u[i] for i in range(N)}
    return qd, {f"u{i}": ud[i] for i in range(N)}, {f"u{i}": D(0) for i in range(N)}


def multipliers(M, f, Phi_q, gamma):
    """Solve M q'' = f + Phi_q^T lam, Phi_q q'' = -gamma; return q'' and Phi_q^T lam."""
    n, k = len(f), len(gamma)
    A = [[D(0)] * (n + k) for _ in range(n + k)]
    b = [D(0)] * (n + k)
    for i in range(n):
        for j in range(n):
            A[i][j] = M[i][j]
        for j in range(k):
            A[i][n + j] = -Phi_q[j][i]
        b[i] = f[i]
    for i in range(k):
        for j in range(n):
            A[n + i][j] = Phi_q[i][j]
        b[n + i] = -gamma[i]
    x = solve(A, b)
    qdd, lam = x[:n], x[n:]
    fc = [sum(Phi_q[j][i] * lam[j] for j in range(k)) for i in range(n)]
    return qdd, fc


def four_bar(c):
    q1, q2, q3 = (num(c["q"][k]) for k in ("q1", "q2", "q3"))
    u1, u2, u3 = (num(c["u"][k]) for k in ("u1", "u2", "u3"))
    p = {k: num(v) for k, v in c["params"].items()}
    la, lb, lc, m1, m2, g = p["la"], p["lb"], p["lc"], p["m1"], p["m2"], p["g"]
    s1, c1, s2, c2, s3, c3 = sin(q1), cos(q1), sin(q2), cos(q2), sin(q3), cos(q3)
    # P1 = la (c1, s1); P2 = P1 + lb (c2, s2). Partial velocities w.r.t. (u1, u2, u3):
    v1 = [(-la * s1, la * c1), (D(0), D(0)), (D(0), D(0))]
    v2 = [(-la * s1, la * c1), (-lb * s2, lb * c2), (D(0), D(0))]
    a1 = (-la * c1 * u1**2, -la * s1 * u1**2)
    a2 = (a1[0] - lb * c2 * u2**2, a1[1] - lb * s2 * u2**2)
    d2 = lambda a, b: a[0] * b[0] + a[1] * b[1]
    M = [[m1 * d2(v1[r], v1[s]) + m2 * d2(v2[r], v2[s]) for s in range(3)] for r in range(3)]
    f = [-m1 * g * v1[r][1] - m2 * g * v2[r][1] - m1 * d2(a1, v1[r]) - m2 * d2(a2, v2[r]) for r in range(3)]
    Phi_q = [[-la * s1, -lb * s2, lc * s3], [la * c1, lb * c2, -lc * c3]]
    gamma = [-la * c1 * u1**2 - lb * c2 * u2**2 + lc * c3 * u3**2, -la * s1 * u1**2 - lb * s2 * u2**2 + lc * s3 * u3**2]
    qdd, fc = multipliers(M, f, Phi_q, gamma)
    names = ("u1", "u2", "u3")
    return {"q1": u1, "q2": u2, "q3": u3}, dict(zip(names, qdd)), dict(zip(names, fc))


def chaplygin_sleigh(c):
    x, y, th = (num(c["q"][k]) for k in ("x", "y", "theta"))
    u1, u2, u3 = (num(c["u"][k]) for k in ("u1", "u2", "u3"))
    m, I, a = (num(c["params"][k]) for k in ("m", "I", "a"))
    s, co = sin(th), cos(th)
    # Speeds u1 = x', u2 = y', u3 = theta'; G = P + a (cos, sin).
    M = [[m, D(0), -m * a * s], [D(0), m, m * a * co], [-m * a * s, m * a * co, I + m * a * a]]
    f = [m * a * co * u3**2, m * a * s * u3**2, D(0)]
    Phi_q = [[-s, co, D(0)]]
    gamma = [-co * u3 * u1 - s * u3 * u2]
    qdd, fc = multipliers(M, f, Phi_q, gamma)
    names = ("u1", "u2", "u3")
    return {"x": u1, "y": u2, "theta": u3}, dict(zip(names, qdd)), dict(zip(names, fc))


def rolling_disc(c):
    q = [num(c["q"][f"q{i}"]) for i in range(1, 6)]
    u = [num(c["u"][f"u{i}"]) for i in range(1, 6)]
    m, r, g = (num(c["params"][k]) for k in ("m", "r", "g"))
    s1, c1, s2, c2 = sin(q[0]), cos(q[0]), sin(q[1]), cos(q[1])
    # Unit vectors in N: Y.x, L.y, L.z (yaw q1 about N.z, then lean q2 about Y.x).
    nz = [D(0), D(0), D(1)]
    yx = [c1, s1, D(0)]
    yy = [-s1, c1, D(0)]
    ly = add(scale(c2, yy), scale(s2, nz))
    lz = add(scale(-s2, yy), scale(c2, nz))
    lx = yx
    wY = scale(u[0], nz)
    wL = add(wY, scale(u[1], yx))
    wR = add(wL, scale(u[2], ly))
    rz = scale(r, lz)
    It, Ia = m * r * r / 4, m * r * r / 2
    def inertia(w):
        return add(add(scale(It * dot(w, lx), lx), scale(Ia * dot(w, ly), ly)), scale(It * dot(w, lz), lz))
    # Angular acceleration of R, split as sum_k (coefficient of u_k') + rest:
    # d/dt(u1 N.z + u2 Y.x + u3 L.y) = u1' N.z + u2' Y.x + u3' L.y + u2 wY x Y.x + u3 wL x L.y.
    alpha_dirs = [nz, yx, ly]
    alpha_rest = add(scale(u[1], cross(wY, yx)), scale(u[2], cross(wL, ly)))
    # Rolling: v_D = wR x rz, so a_D = alpha x rz + wR x (wL x rz) (L.z is fixed in L).
    aD_dirs = [cross(d, rz) for d in alpha_dirs]
    aD_rest = add(cross(alpha_rest, rz), cross(wR, cross(wL, rz)))
    # Unknowns x = (u1', u2', u3', Fx, Fy, Fz) with F the contact force on the disc.
    # Translation: m a_D = F - m g N.z.  Rotation about D (inertia constant in L):
    # I.(alpha - wL x wR) + wL x (I.wR) = (-rz) x F.
    A = [[D(0)] * 6 for _ in range(6)]
    b = [D(0)] * 6
    for i in range(3):
        for k in range(3):
            A[i][k] = m * aD_dirs[k][i]
        A[i][3 + i] = D(-1)
        b[i] = -m * aD_rest[i] - m * g * nz[i]
    rot_rest = add(inertia(sub(alpha_rest, cross(wL, wR))), cross(wL, inertia(wR)))
    for i in range(3):
        for k in range(3):
            A[3 + i][k] = inertia(alpha_dirs[k])[i]
        for j in range(3):
            e = [D(0)] * 3
            e[j] = D(1)
            A[3 + i][3 + j] = -cross(scale(-1, rz), e)[i]
        b[3 + i] = -rot_rest[i]
    x = solve(A, b)
    udi, Fc = x[:3], x[3:]
    alpha = add(alpha_rest, add(add(scale(udi[0], alpha_dirs[0]), scale(udi[1], alpha_dirs[1])), scale(udi[2], alpha_dirs[2])))
    aD = add(aD_rest, add(add(scale(udi[0], aD_dirs[0]), scale(udi[1], aD_dirs[1])), scale(udi[2], aD_dirs[2])))
    # Contact point C = D - rz: a_C = a_D - d2/dt2(rz), d/dt rz = wL x rz.
    aL = add(scale(udi[0], nz), add(scale(udi[1], yx), scale(u[1], cross(wY, yx))))
    ddrz = add(cross(aL, rz), cross(wL, cross(wL, rz)))
    aC = sub(aD, ddrz)
    ud = udi + [aC[0], aC[1]]
    # Generalized constraint force: the contact force on the disc's contact point, whose
    # velocity u4 N.x + u5 N.y + (wL - wR) x rz has partial velocities 0, 0, -r L.x, N.x, N.y.
    fc = [D(0), D(0), dot(Fc, scale(-r, lx)), Fc[0], Fc[1]]
    names = [f"u{i}" for i in range(1, 6)]
    return {f"q{i}": u[i - 1] for i in range(1, 6)}, dict(zip(names, ud)), dict(zip(names, fc))


def main():
    doc = json.load(sys.stdin)
    model = doc["model"]
    if model.startswith("pendulum_cart_"):
        n = int(model.rsplit("_", 1)[1])
        fn = lambda c: pendulum_cart(c, n)
    else:
        fn = {"four_bar": four_bar, "chaplygin_sleigh": chaplygin_sleigh, "rolling_disc": rolling_disc}[model]
    out = []
    for c in doc["cases"]:
        qd, ud, fc = fn(c)
        s = lambda d: {k: format(v, ".25e") for k, v in d.items()}
        out.append({"q_dot": s(qd), "u_dot": s(ud), "constraint_forces": s(fc)})
    json.dump({"cases": out}, sys.stdout)


if __name__ == "__main__":
    main()
