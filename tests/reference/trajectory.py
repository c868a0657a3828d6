#!/usr/bin/env python3
"""High-precision reference trajectories, independent of kane.

Integrates an independent formulation's equations of motion (paper_reference.py's Example 3
typed in from the paper; zoo_reference.py's hand-written d'Alembert, Lagrange-multiplier and
Newton-Euler formulations) in decimal arithmetic with Gragg-Bulirsch-Stoer extrapolation:
the modified midpoint rule at n_j = 2, 4, .., 2k substeps of each macro step H, whose error
has an expansion in even powers of H / n_j, extrapolated by Aitken-Neville to order 2k. All
coefficients are rational, so nothing is rounded to binary64 on the way.

Each macro step's size is controlled so that the difference of the two most extrapolated
values (the last two entries of the table's last row) stays below `tol` times the state's scale.

The result's own error is estimated, not assumed: the run is repeated at 1000 times the
tolerance and the largest difference of the two final states is reported as
`error_estimate`, an upper bound on the tighter run's error where errors scale with the
tolerance (they do unless the motion amplifies them; see the work-precision notes).

Reads kane-sim's input JSON plus the model's name on stdin:
    {"model": "paper_ex3", "t0": 0, "t_end": 10, "q": {..}, "u": {..}, "params": {..},
     "inputs": {..}, "tol": "1e-24", "order": 16, "digits": 34}
("tol", "order", "digits" are optional) and writes
    {"q": {..}, "u": {..}, "error_estimate": .., "steps": .., "tol": .., "order": .., "digits": ..}
with the final state printed to 31 significant digits. Standard library only.
"""
import json
import os
import sys
from decimal import Decimal as D, getcontext

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_reference  # noqa: E402
import zoo_reference  # noqa: E402
from decimal_math import num  # noqa: E402


def formulation(model):
    """The independent right-hand side of `model`: case dict -> (q', u') dicts."""
    if model == "paper_ex3":
        fn = paper_reference.ex3
    elif model.startswith("pendulum_cart_"):
        n = int(model.rsplit("_", 1)[1])
        fn = lambda c: zoo_reference.pendulum_cart(c, n)
    elif model in ("four_bar", "chaplygin_sleigh", "rolling_disc"):
        fn = getattr(zoo_reference, model)
    else:
        raise SystemExit(f"trajectory.py: no independent formulation of model {model!r}")
    return lambda c: fn(c)[:2]


def integrate(rhs, qn, un, case, t0, t_end, tol, k):
    """GBS extrapolation of order 2k with step-size control: each macro step's error
    estimate (the last two entries of the Aitken-Neville table's last row) is kept below
    `tol` times the state's scale. Returns the final (q, u) and the number of steps."""
    nq = len(qn)

    def f(y):
        c = dict(case, q=dict(zip(qn, y[:nq])), u=dict(zip(un, y[nq:])))
        qd, ud = rhs(c)
        return [qd[n] for n in qn] + [ud[n] for n in un]

    y = [num(case["q"][n]) for n in qn] + [num(case["u"][n]) for n in un]
    t, t_end = num(t0), num(t_end)
    H = (t_end - t) / 100
    sub = [2 * (j + 1) for j in range(k)]
    steps = 0
    while t < t_end:
        H = min(H, t_end - t)
        f0 = f(y)
        table = []
        for j, n in enumerate(sub):
            h = H / n
            z_prev, z = y, [a + h * b for a, b in zip(y, f0)]
            for _ in range(n - 1):
                z_prev, z = z, [a + 2 * h * b for a, b in zip(z_prev, f(z))]
            row = [z]
            for l in range(1, j + 1):
                ratio = D(n * n) / D(sub[j - l] * sub[j - l]) - 1
                row.append([a + (a - b) / ratio for a, b in zip(row[l - 1], table[j - 1][l - 1])])
            table.append(row)
        scale = 1 + max(abs(a) for a in y)
        err = max(abs(a - b) for a, b in zip(table[-1][-1], table[-1][-2])) / (tol * scale)
        # Order 2k - 1 of the estimate; safety 0.8, growth limited to 4x, shrinking to 0.2x.
        factor = D(4) if err == 0 else min(D(4), max(D("0.2"), D("0.8") * (1 / err) ** (D(1) / (2 * k - 1))))
        if err <= 1:
            t, y, steps = t + H, table[-1][-1], steps + 1
        H *= factor
    return y[:nq], y[nq:], steps


def main():
    doc = json.load(sys.stdin)
    getcontext().prec = int(doc.get("digits", 36))
    rhs = formulation(doc["model"])
    qn, un = list(doc["q"]), list(doc["u"])
    tol, order = num(doc.get("tol", "1e-26")), int(doc.get("order", 16))
    if order % 2 or order < 2:
        raise SystemExit("trajectory.py: order must be even and at least 2")
    case = {"q": doc["q"], "u": doc["u"], "params": doc.get("params", {}), "inputs": doc.get("inputs", {})}
    t0, t_end = doc.get("t0", 0), doc["t_end"]
    coarse = integrate(rhs, qn, un, case, t0, t_end, tol * 1000, order // 2)
    fine = integrate(rhs, qn, un, case, t0, t_end, tol, order // 2)
    diff = max(abs(a - b) for a, b in zip(coarse[0] + coarse[1], fine[0] + fine[1]))
    s = lambda names, vals: {n: format(v, ".30e") for n, v in zip(names, vals)}
    json.dump({"q": s(qn, fine[0]), "u": s(un, fine[1]), "error_estimate": float(diff), "steps": fine[2], "tol": float(tol), "order": order, "digits": getcontext().prec}, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
