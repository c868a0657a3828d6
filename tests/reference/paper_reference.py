#!/usr/bin/env python3
"""Independent high-precision reference for the paper's three examples.

Reads kane-eval's input JSON ({"model": ..., "cases": [...]}) on stdin and writes kane-eval's
output JSON, computed in 50-digit decimal arithmetic (Python's standard library only, so it runs on any
machine with python3) from the paper's own closed forms (Eqs. 62-64, 83-85, 118-122 and the
L of Eq. 45), typed in from the paper, not from kane.
"""
import json
import os
import sys
from decimal import getcontext

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from decimal_math import cos, num, sin  # noqa: E402

getcontext().prec = 60  # 10 guard digits over the 50 the results are compared at


def mpf(x):
    return num(x)


def tan(x):
    return sin(x) / cos(x)


def ex1(c):
    q, u, p, w = c["q"], c["u"], c["params"], c["inputs"]
    r, phi = mpf(q["r"]), mpf(q["phi"])
    u1, u2, u3 = (mpf(u[k]) for k in ("u1", "u2", "u3"))
    m = mpf(p["m"])
    Fr, Ft, Fp = (mpf(w[k]) for k in ("F_r", "F_theta", "F_phi"))
    a = m**2 * (1 + phi**2)
    br = u2**2 + u3**2 - phi * (u2**2 / tan(phi))
    ud1 = (m / a) * (Fr + phi * Fp) + (m**2 / (a * r)) * br  # Eq. 62
    ud2 = Ft / m - (1 / r) * (u1 * u2 - u2 * u3 / tan(phi))  # Eq. 63
    ud3 = (m * phi / a) * (Fr + phi * Fp) + (m**2 * phi / (a * r)) * br - u1 * u3 / r  # Eq. 64
    # Eq. 45: F* = -m u' + [..]; L = -(F* + m u').
    L = [-m * (u2**2 + u3**2) / r, m * (u1 * u2 / r - u2 * u3 / (r * tan(phi))), m * (u1 * u3 / r + u2**2 / (r * tan(phi)))]
    F = [Fr, Ft, Fp]
    ud = [ud1, ud2, ud3]
    fc = [-F[i] + m * ud[i] + L[i] for i in range(3)]  # Eq. 96 with Q = m I
    qd = {"r": u1, "theta": u2 / (r * sin(phi)), "phi": -u3 / r}
    return qd, dict(zip(("u1", "u2", "u3"), ud)), dict(zip(("u1", "u2", "u3"), fc))


def ex2(c):
    q, u, p, w = c["q"], c["u"], c["params"], c["inputs"]
    z = mpf(q["z"])
    u1, u2, u3 = (mpf(u[k]) for k in ("u1", "u2", "u3"))
    m = mpf(p["m"])
    Fx, Fy, Fz, ad = (mpf(w[k]) for k in ("F_x", "F_y", "F_z", "alpha_dot"))
    a = m * (1 + z**2)
    ud1 = (-m * z / a) * (u1 * u2 + ad) + (1 / a) * (Fx + Fy * z)  # Eq. 83
    ud2 = Fz / m  # Eq. 84
    ud3 = (m / a) * (u1 * u2 + ad) + (z / a) * (Fx + Fy * z)  # Eq. 85
    F = [Fx, Fz, Fy]  # generalized active forces for u1 = x', u2 = z', u3 = y'
    ud = [ud1, ud2, ud3]
    fc = [-F[i] + m * ud[i] for i in range(3)]
    qd = {"x": u1, "y": u3, "z": u2}
    return qd, dict(zip(("u1", "u2", "u3"), ud)), dict(zip(("u1", "u2", "u3"), fc))


def ex3(c):
    q, u, p = c["q"], c["u"], c["params"]
    x, y = mpf(q["x"]), mpf(q["y"])
    u1, u2 = mpf(u["u1"]), mpf(u["u2"])
    m, K, a, b, x0 = (mpf(p[k]) for k in ("m", "K", "a", "b", "x0"))
    xb = x - x0
    eps = a * xb / (b * y)  # Eq. 99
    e1 = a * b * u1 * (-y * u1 + xb * u2) / (b * y) ** 2  # Eq. 115
    e2 = (1 - a / b) * K * x + (a / b) * K * x0  # Eq. 116
    d = eps**2 + 1  # Eq. 120
    ud1 = (1 / (m * d)) * (m * eps * e1 - e2)  # Eq. 118
    ud2 = (1 / (m * d)) * (m * e1 + eps * e2)  # Eq. 119
    f1 = (1 / d) * (m * eps * e1 - e2) + K * x  # Eq. 121
    f2 = (1 / d) * (m * e1 + eps * e2) + K * y  # Eq. 122
    return {"x": u1, "y": u2}, {"u1": ud1, "u2": ud2}, {"u1": f1, "u2": f2}


def main():
    doc = json.load(sys.stdin)
    fn = {"paper_ex1": ex1, "paper_ex2": ex2, "paper_ex3": ex3}[doc["model"]]
    out = []
    for c in doc["cases"]:
        qd, ud, fc = fn(c)
        # Print with 25 digits: far more than f64 needs, so rounding here is negligible.
        s = lambda d: {k: format(v, ".25e") for k, v in d.items()}
        out.append({"q_dot": s(qd), "u_dot": s(ud), "constraint_forces": s(fc)})
    json.dump({"cases": out}, sys.stdout)


if __name__ == "__main__":
    main()
