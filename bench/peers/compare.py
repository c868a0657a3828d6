"""Side-by-side table of kane (target/bench-summary/u_dot.json) and its peers
(target/bench-summary/peers.json), with the largest relative difference of the three
formulations' accelerations at the shared state. Ratios are against kane's generated `u_dot`
(fixed-size arrays, what a controller links and what the peers' C/C++ functions are): the
smaller of its direct call, where the u' bench measured one, and its call through the `Model`
trait, which does the same work plus slice checks. Prints Markdown."""
import json, pathlib, sys

root = pathlib.Path(__file__).resolve().parents[2] / "target" / "bench-summary"
summary = json.loads((root / "u_dot.json").read_text())
kane, direct = summary["models"], summary.get("direct_ns_per_call", {})
peers = json.loads((root / "peers.json").read_text())
by = {}
for r in peers["runs"]:
    by.setdefault(r["n"], {})[r["peer"]] = r


def rel(a, b):
    scale = max(1.0, max(abs(x) for x in a))
    return max(abs(x - y) for x, y in zip(a, b)) / scale


print(f"Peers measured {peers['date']} on {peers['cpu']} (gcc {peers['gcc']}, SymPy {peers['sympy']}, Pinocchio {peers['pinocchio']}).\n")
print("| n | kane u' via Model [ns] | kane u_dot direct [ns] | SymPy cse + gcc -O3 [ns] | Pinocchio ABA [ns] | SymPy / kane | ABA / kane | SymPy derive [s] | max rel. diff of u' |")
print("|---|---|---|---|---|---|---|---|---|")
for n in sorted(by):
    k = kane.get(f"pendulum_cart_{n}")
    s, p = by[n].get("sympy"), by[n].get("pinocchio_aba")
    if not (k and s and p):
        continue
    d = max(rel(k["u_dot"], s["u_dot"]), rel(k["u_dot"], p["u_dot"]))
    dk = direct.get(f"pendulum_cart_{n}")
    # The generated function itself is what a C peer compares with. The call through the
    # `Model` trait does that function's work plus slice checks, so it bounds the direct call
    # from above too; on this shared machine either figure can come from a slow moment (a
    # direct figure above its own trait figure is one), so the smaller of the two is the
    # estimate of the function's time.
    best = min(dk, k["ns_per_call"]) if dk else k["ns_per_call"]
    print(f"| {n} | {k['ns_per_call']:.1f} | {f'{dk:.1f}' if dk else '—'} | {s['ns_per_call']:.1f} | {p['ns_per_call']:.1f} | {s['ns_per_call'] / best:.2f} | "
          f"{p['ns_per_call'] / best:.2f} | {s['derive_seconds']:.2f} | {d:.1e} |")
    if d > 1e-9:
        print(f"WARNING: n = {n}: the formulations disagree by {d:.1e}", file=sys.stderr)
