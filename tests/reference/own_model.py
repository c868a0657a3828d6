#!/usr/bin/env python3
"""Independent reference for examples/own-model (the overhead crane): Lagrange's equations
with multipliers on the coordinates xi = (s, x, y, z, phi), written by hand, in 50-digit
decimal arithmetic (standard library only).

Kinetic energy T = 1/2 (M + m_w) s'^2 + 1/2 m ((s' + x')^2 + y'^2 + z'^2) + 1/2 J phi'^2 (the
wheel turns about its axle N.y only), so the mass matrix is constant. Generalized forces: the
trolley's F - k1 s - c1 s' on s, the load's weight -m g on z. Constraints
Phi = (x^2 + y^2 + z^2 - L^2, s + r phi), Phi_xi xi'' = gamma = (-2 (x'^2 + y'^2 + z'^2), 0).
Solved as [[M, -Phi_xi^T], [Phi_xi, 0]] [xi''; lambda] = [Q; gamma].

Input lines: q (5), u (5), parameters M m m_w J r L g k1 c1, the force F.
Output lines: xi'' = (s'', x'', y'', z'', phi''), which are kane's u' in its order
(v, vx, vy, vz, omega).
"""
import os
import sys
from decimal import Decimal as D, getcontext

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from decimal_math import solve  # noqa: E402

getcontext().prec = 50

for line in sys.stdin:
    if not line.strip():
        continue
    v = [D(x) for x in line.split()]
    (s, x, y, z, phi), (ds, dx, dy, dz, dphi) = v[0:5], v[5:10]
    M, m, m_w, J, r, L, g, k1, c1 = v[10:19]
    F = v[19]
    mass = [
        [M + m_w + m, m, 0, 0, 0],
        [m, m, 0, 0, 0],
        [0, 0, m, 0, 0],
        [0, 0, 0, m, 0],
        [0, 0, 0, 0, J],
    ]
    q_force = [F - k1 * s - c1 * ds, D(0), D(0), -m * g, D(0)]
    jac = [[D(0), 2 * x, 2 * y, 2 * z, D(0)], [D(1), D(0), D(0), D(0), r]]
    gamma = [-2 * (dx * dx + dy * dy + dz * dz), D(0)]
    a = [[D(c) for c in row] + [-jac[0][i], -jac[1][i]] for i, row in enumerate(mass)]
    a += [jac[0] + [D(0), D(0)], jac[1] + [D(0), D(0)]]
    sol = solve(a, q_force + gamma)
    print(" ".join(repr(float(x)) for x in sol[:5]))
