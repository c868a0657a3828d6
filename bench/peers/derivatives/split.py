#!/usr/bin/env python3
"""One module kane-derive wrote, as one module per timed function, for bench/peers/derivatives.sh
to compile (and time) each function alone: <out dir>/<function>.rs is the module without the
other timed functions (each removed with its doc comment and attributes; everything else, the
constants, EvalError, q_dot and the helpers, is kept as it is, and the function itself byte for
byte). The generated functions do not call each other. A file is rewritten only when it changes,
so that cargo does not compile an unchanged function again.

usage: split.py <module.rs> <out dir>  -> the functions written, one a line
"""
import os
import sys

FUNCTIONS = ["u_dot", "u_dot_derivatives", "inverse_dynamics_derivatives", "mass_matrix_inverse"]


def span(lines, name):
    """The lines of `pub fn name(`: its doc comment and attributes, through its closing brace."""
    start = next(k for k, line in enumerate(lines) if line.startswith(f"pub fn {name}("))
    while lines[start - 1].startswith(("///", "#[")):
        start -= 1
    end = next(k for k in range(start, len(lines)) if lines[k] == "}")
    return start, end + 1


source, out = sys.argv[1:3]
lines = open(source).read().split("\n")
spans = {name: span(lines, name) for name in FUNCTIONS}
os.makedirs(out, exist_ok=True)
for name in FUNCTIONS:
    dropped = set()
    for other, (start, end) in spans.items():
        if other != name:
            dropped.update(range(start, end))
    text = "\n".join(line for k, line in enumerate(lines) if k not in dropped)
    path = os.path.join(out, name + ".rs")
    if not os.path.exists(path) or open(path).read() != text:
        with open(path, "w") as f:
            f.write(text)
    print(name)
