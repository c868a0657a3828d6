"""Each u' of a `chain_tree` run (CHAIN_DUMP=<file>) against a 40-digit solution of the same
chain at the same state: which of kane's forms and Pinocchio's ABA round least, and whether any
differs by more than rounding (a different model would show as 1e-3 or more).

usage: python3 chain_reference.py <dump>   (needs mpmath; chain_tree.sh runs it when present)

The chain of pinocchio_chain.cpp in absolute angles th_k (the running sums of the relative
ones, summed exactly here from the f64 state both sides were given): a cart m0 at x = q0 and
point masses m_i at q0 + sum_{k<=i} l_k (cos th_k, sin th_k), gravity g along -y, no efforts.
With mu_k = sum_{i>=k} m_i, Lagrange's equations are M a = f with
  M_00 = mu_0,  M_0k = -mu_k l_k sin th_k,  M_jk = mu_max(j,k) l_j l_k cos(th_j - th_k),
  f_0 = sum_k mu_k l_k cos th_k w_k^2,
  f_j = -g mu_j l_j cos th_j - sum_k mu_max(j,k) l_j l_k sin(th_j - th_k) w_k^2,
solved by mpmath's LU (the condition number printed is the tree's: J^T M J, in the relative
angles). Errors are compare.py's measure in absolute angles: max |x - ref| over
max(1, max |ref|)."""
import sys
import mpmath as mp

mp.mp.dps = 40


def state(n):
    """pinocchio_chain.cpp's f64 state (relative), as Python floats: the same IEEE operations."""
    q, v = [0.0] * (n + 1), [0.0] * (n + 1)
    qa_prev = ua_prev = 0.0
    for i in range(n + 1):
        qa, ua = 0.3 + 0.17 * i, 0.5 - 0.11 * i
        q[i] = qa if i <= 1 else qa - qa_prev
        v[i] = ua if i <= 1 else ua - ua_prev
        qa_prev, ua_prev = qa, ua
    return q, v


def reference(n):
    par = [mp.mpf(1.0 + 0.1 * k) for k in range(2 * n + 2)]  # the f64 parameters, exactly
    m, l, g = par[: n + 1], [None] + par[n + 1 : 2 * n + 1], par[2 * n + 1]
    q, v = state(n)
    th, w = [None] * (n + 1), [None] * (n + 1)
    acc_q = acc_v = mp.mpf(0)
    for k in range(1, n + 1):
        acc_q += mp.mpf(q[k])
        acc_v += mp.mpf(v[k])
        th[k], w[k] = acc_q, acc_v
    mu = [mp.fsum(m[k:]) for k in range(n + 1)]
    M = mp.matrix(n + 1, n + 1)
    f = mp.matrix(n + 1, 1)
    M[0, 0] = mu[0]
    for k in range(1, n + 1):
        M[0, k] = M[k, 0] = -mu[k] * l[k] * mp.sin(th[k])
    for j in range(1, n + 1):
        for k in range(1, n + 1):
            M[j, k] = mu[max(j, k)] * l[j] * l[k] * mp.cos(th[j] - th[k])
    f[0] = mp.fsum(mu[k] * l[k] * mp.cos(th[k]) * w[k] ** 2 for k in range(1, n + 1))
    for j in range(1, n + 1):
        f[j] = -g * mu[j] * l[j] * mp.cos(th[j]) - mp.fsum(
            mu[max(j, k)] * l[j] * l[k] * mp.sin(th[j] - th[k]) * w[k] ** 2 for k in range(1, n + 1)
        )
    a = mp.lu_solve(M, f)
    # The mass matrix in the tree's own (relative) coordinates, J^T M J (J: relative rates to
    # absolute ones, the running sums), is the one the recursive form factorizes.
    J = mp.matrix(n + 1, n + 1)
    J[0, 0] = 1
    for i in range(1, n + 1):
        for k in range(1, i + 1):
            J[i, k] = 1
    Mr = J.T * M * J
    cond = mp.norm(Mr, 1) * mp.norm(mp.inverse(Mr), 1)
    return [a[i] for i in range(n + 1)], cond


def absolute(x):
    """Relative accelerations to absolute ones (running sums from the first link on), exactly."""
    out, acc = [], mp.mpf(0)
    for i, a in enumerate(x):
        if i == 0:
            out.append(mp.mpf(a))
        else:
            acc += mp.mpf(a)
            out.append(acc)
    return out


def err(x, ref):
    scale = max([mp.mpf(1)] + [abs(r) for r in ref])
    return float(max(abs(mp.mpf(a) - r) for a, r in zip(x, ref)) / scale)


rows = {}
for line in open(sys.argv[1]):
    label, n, *xs = line.split()
    rows.setdefault(int(n), {})[label] = [float(x) for x in xs]
forms = [f for f in dict.fromkeys(f for r in rows.values() for f in r) if f != "aba"]
print("| n | cond_1(M), relative angles | ABA | " + " | ".join(forms) + " |")
print("|---|---|---|" + "---|" * len(forms))
worst = 0.0
for n in sorted(rows):
    ref, cond = reference(n)
    cells = [err(rows[n]["aba"], ref)]  # ABA's are printed as absolute already
    cells += [err(absolute(rows[n][f]), ref) if f in rows[n] else None for f in forms]
    worst = max([worst] + [c for c in cells if c is not None])
    print(f"| {n} | {float(cond):.1e} | " + " | ".join("—" if c is None else f"{c:.1e}" for c in cells) + " |")
if worst > 1e-9:
    print(f"WARNING: an error of {worst:.1e} against the reference: a model differs", file=sys.stderr)
    sys.exit(1)
