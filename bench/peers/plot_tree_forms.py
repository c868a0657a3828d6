#!/usr/bin/env python3
"""docs/tree_forms.svg and the fitted exponents of BENCHMARKS.md, "Trees: which form", from the
table of one run of bench/peers/chain_tree.sh (2026-12-20 21:06 UTC, kane at 52a5403), copied
below. Standard library only:  python3 bench/peers/plot_tree_forms.py"""
import math
import os

N = [1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20, 25, 30, 35, 40]
NS = {
    "Pinocchio ABA": ("#000", N, [675.3, 1069.4, 1445.8, 1858.5, 2325.8, 2654.9, 3480.3, 4273.6, 5112.1, 6188.0,
                                  8369.5, 10274.6, 12719.9, 14249.3, 16229.1]),
    "kane recursive (LTDL)": ("#d62728", N, [17.7, 39.9, 82.8, 120.4, 171.5, 224.4, 365.2, 590.6, 843.9, 1423.7,
                                             3039.4, 4780.4, 7112.9, 10949.1, 17896.5]),
    "kane articulated-body": ("#1f77b4", N, [19.2, 59.1, 100.6, 156.9, 207.0, 249.8, 342.2, 443.2, 552.1, 702.1,
                                             925.8, 1176.9, 1509.9, 1651.1, 1864.3]),
    "kane dense": ("#2ca02c", N[:8], [13.5, 47.6, 79.0, 146.1, 270.0, 393.6, 826.2, 1501.3]),
}
OPS = {"recursive": {1: 41, 2: 128, 3: 252, 5: 614, 8: 1538, 10: 2525, 20: 12889, 40: 81406},
       "articulated": {1: 39, 2: 140, 3: 274, 5: 545, 8: 959, 10: 1240, 20: 2705, 40: 5935}}


def exponent(xs, ys, lo):
    """The least-squares slope of log y against log x over x >= lo."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x >= lo]
    mx, my = sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sum((p[0] - mx) ** 2 for p in pts)


for name, (_, xs, ys) in NS.items():
    print(f"{name}: ns ~ n^{exponent(xs, ys, 4 if name == 'kane dense' else 8):.2f}")
for name, table in OPS.items():
    print(f"{name}: u' operations ~ n^{exponent(list(table), list(table.values()), 8):.2f}")

W, H, L, B = 640, 420, 60, 40
lo, hi = math.log(10), math.log(30000)
X = lambda v: L + math.log(v) / math.log(40) * (W - L - 20)
Y = lambda v: H - B - (math.log(v) - lo) / (hi - lo) * (H - B - 20)
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
       '<rect width="100%" height="100%" fill="white"/>']
for t in [10, 100, 1000, 10000]:
    svg.append(f'<line x1="{L}" x2="{W - 20}" y1="{Y(t):.1f}" y2="{Y(t):.1f}" stroke="#ddd"/>'
               f'<text x="{L - 8}" y="{Y(t) + 4:.1f}" text-anchor="end">{t}</text>')
for t in [1, 2, 5, 10, 20, 40]:
    svg.append(f'<line y1="20" y2="{H - B}" x1="{X(t):.1f}" x2="{X(t):.1f}" stroke="#eee"/>'
               f'<text x="{X(t):.1f}" y="{H - B + 16}" text-anchor="middle">{t}</text>')
svg.append(f'<text x="{(W + L) / 2}" y="{H - 6}" text-anchor="middle">links n (pendulum on a cart)</text>')
svg.append(f'<text x="14" y="{(H - B) / 2}" transform="rotate(-90 14 {(H - B) / 2})" '
           f'text-anchor="middle">ns per u\' call (log)</text>')
for i, (name, (colour, xs, ys)) in enumerate(NS.items()):
    points = " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y in zip(xs, ys))
    svg.append(f'<polyline fill="none" stroke="{colour}" stroke-width="2" points="{points}"/>')
    svg.append(f'<line x1="{L + 10}" x2="{L + 30}" y1="{30 + 16 * i}" y2="{30 + 16 * i}" stroke="{colour}" '
               f'stroke-width="2"/><text x="{L + 36}" y="{34 + 16 * i}">{name}</text>')
svg.append("</svg>")
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
with open(os.path.join(root, "docs", "tree_forms.svg"), "w") as f:
    f.write("\n".join(svg) + "\n")
