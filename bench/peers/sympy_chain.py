"""SymPy peer for `pendulum_cart_<n>`: KanesMethod derivation time, then the u' code that
cse() plus a C compiler produce (mass matrix and forcing, solved by an unrolled-at-compile-
time LDL^T of size n+1 in C), timed by a C harness at the same state kane's u_dot bench uses.

usage: python sympy_chain.py <n> <workdir>   -> prints one JSON line
"""
import json, os, subprocess, sys, time

import sympy as sm
import sympy.physics.mechanics as me


def chain(n):
    q = me.dynamicsymbols(f"q0:{n + 1}")
    u = me.dynamicsymbols(f"u0:{n + 1}")
    m = sm.symbols(f"m0:{n + 1}")
    l = sm.symbols(f"l1:{n + 1}")
    g, F = sm.symbols("g F")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    cart = O.locatenew("cart", q[0] * N.x)
    cart.set_vel(N, u[0] * N.x)
    bodies = [me.Particle("Pc", cart, m[0])]
    loads = [(cart, F * N.x - m[0] * g * N.y)]
    prev = cart
    for i in range(1, n + 1):
        Li = N.orientnew(f"L{i}", "Axis", [q[i], N.z])
        Li.set_ang_vel(N, u[i] * N.z)
        Pi = prev.locatenew(f"P{i}", l[i - 1] * Li.x)
        Pi.v2pt_theory(prev, N, Li)
        bodies.append(me.Particle(f"P{i}", Pi, m[i]))
        loads.append((Pi, -m[i] * g * N.y))
        prev = Pi
    kd = [q[i].diff() - u[i] for i in range(n + 1)]
    t0 = time.perf_counter()
    km = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    km.kanes_equations(bodies, loads)
    M, f = km.mass_matrix, km.forcing
    derive = time.perf_counter() - t0
    return q, u, m, l, g, F, M, f, derive


def c_source(n, q, u, m, l, g, F, M, f):
    nn = n + 1
    qs, us = sm.symbols(f"qq0:{nn}"), sm.symbols(f"uu0:{nn}")
    sub = {**dict(zip(q, qs)), **dict(zip(u, us))}
    ps = list(m) + list(l) + [g]
    entries = [M[i, j].subs(sub) for i in range(nn) for j in range(i + 1)] + [f[i].subs(sub) for i in range(nn)]
    t0 = time.perf_counter()
    reps, red = sm.cse(entries)
    cse_t = time.perf_counter() - t0
    out = [f"#include <math.h>\nvoid u_dot(const double *q, const double *u, const double *p, double F, double *out) {{"]
    for i in range(nn):
        out.append(f"  const double qq{i} = q[{i}], uu{i} = u[{i}];")
    for k, s in enumerate(ps):
        out.append(f"  const double {s} = p[{k}];")
    for s, e in reps:
        out.append(f"  const double {s} = {sm.ccode(e)};")
    out.append(f"  double a[{nn}][{nn}], b[{nn}];")
    k = 0
    for i in range(nn):
        for j in range(i + 1):
            out.append(f"  a[{i}][{j}] = {sm.ccode(red[k])};")
            k += 1
    for i in range(nn):
        out.append(f"  b[{i}] = {sm.ccode(red[k])};")
        k += 1
    # LDL^T of the symmetric positive definite mass matrix (the same algorithm kane emits).
    out.append(f"""  double ld[{nn}];
  for (int j = 0; j < {nn}; j++) {{
    double d = a[j][j];
    for (int k = 0; k < j; k++) {{ ld[k] = a[j][k] * a[k][k]; d -= a[j][k] * ld[k]; }}
    a[j][j] = d;
    for (int i = j + 1; i < {nn}; i++) {{ double s = a[i][j]; for (int k = 0; k < j; k++) s -= a[i][k] * ld[k]; a[i][j] = s / d; }}
  }}
  for (int i = 0; i < {nn}; i++) {{ double s = b[i]; for (int k = 0; k < i; k++) s -= a[i][k] * b[k]; b[i] = s; }}
  for (int i = 0; i < {nn}; i++) b[i] /= a[i][i];
  for (int i = {nn} - 1; i >= 0; i--) {{ double s = b[i]; for (int k = i + 1; k < {nn}; k++) s -= a[k][i] * b[k]; b[i] = s; }}
  for (int i = 0; i < {nn}; i++) out[i] = b[i];
}}""")
    return "\n".join(out), cse_t, sum(sm.count_ops(e) for _, e in reps) + sum(sm.count_ops(e) for e in red)


HARNESS = r"""
#include <stdio.h>
#include <time.h>
void u_dot(const double *q, const double *u, const double *p, double F, double *out);
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
int main(void) {
  enum { NN = %d, NP = %d };
  double q[NN], u[NN], p[NP], out[NN];
  /* kane's u_dot bench state: q_i = 0.3 + 0.17 i, u_i = 0.5 - 0.11 i, p_k = 1 + 0.1 k (m0.., l1.., g) */
  for (int i = 0; i < NN; i++) { q[i] = 0.3 + 0.17 * i; u[i] = 0.5 - 0.11 * i; }
  for (int k = 0; k < NP; k++) p[k] = 1.0 + 0.1 * k;
  long n = 1; double best = 1e30;
  for (;;) { double t = now(); for (long i = 0; i < n; i++) { u_dot(q, u, p, 0.0, out); __asm__ volatile("" ::: "memory"); } if (now() - t > 0.05) break; n *= 2; }
  for (int r = 0; r < 5; r++) { double t = now(); for (long i = 0; i < n; i++) { u_dot(q, u, p, 0.0, out); __asm__ volatile("" ::: "memory"); } double ns = (now() - t) * 1e9 / n; if (ns < best) best = ns; }
  printf("%%.3f", best);
  for (int i = 0; i < NN; i++) printf(" %%.17g", out[i]);
  printf("\n");
  return 0;
}
"""


def main():
    n, work = int(sys.argv[1]), sys.argv[2]
    os.makedirs(work, exist_ok=True)
    q, u, m, l, g, F, M, f, derive = chain(n)
    src, cse_t, ops = c_source(n, q, u, m, l, g, F, M, f)
    c, h, exe = (os.path.join(work, f"chain{n}{s}") for s in (".c", "_main.c", ""))
    open(c, "w").write(src)
    open(h, "w").write(HARNESS % (n + 1, 2 * n + 2))
    t0 = time.perf_counter()
    subprocess.run(["gcc", "-O3", "-o", exe, c, h, "-lm"], check=True)
    cc = time.perf_counter() - t0
    ns, *acc = subprocess.run([exe], check=True, capture_output=True, text=True).stdout.split()
    print(json.dumps({"peer": "sympy", "n": n, "sympy_version": sm.__version__, "derive_seconds": derive, "cse_seconds": cse_t,
                      "gcc_seconds": cc, "cse_ops": int(ops), "ns_per_call": float(ns), "u_dot": [float(a) for a in acc]}))


if __name__ == "__main__":
    main()
