#!/usr/bin/env bash
# Peers of kane, measured on this machine beside kane's own benchmarks (optional; needs
# network access to PyPI, python3 with venv, gcc and g++).
#
#   bench/peers/run.sh [n ...]        default n: 1 2 3 4 5 6 8 10 12 15 20
#
# - SymPy (sympy.physics.mechanics.KanesMethod) derives `pendulum_cart_<n>`; cse() + gcc -O3
#   compile its mass matrix and forcing with an LDL^T solve (the algorithm kane emits for an
#   unconstrained T = Q); a C harness times one u' call at kane's u_dot bench state.
# - Pinocchio's ABA (pip package `pin`, its C++ headers, header-only templates at -O3) on the
#   same chain and state, timed by a C++ harness.
# Both print their accelerations too, so compare.py checks all three formulations agree.
# Writes target/bench-summary/peers.json; then `python3 bench/peers/compare.py` prints the
# side-by-side table against target/bench-summary/u_dot.json (run `cargo bench -p
# kane-examples --features bench --bench u_dot` first, in the same session).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$here/.venv"
work="$root/target/peers"
out="$root/target/bench-summary/peers.json"
ns=("$@")
[ ${#ns[@]} -gt 0 ] || ns=(1 2 3 4 5 6 8 10 12 15 20)
mkdir -p "$work" "$(dirname "$out")"

if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install -q "sympy==1.14.0" "pin==4.1.0" "cmeel-eigen"
prefix="$("$venv/bin/python" -c 'import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), "cmeel.prefix"))')"

# Pinocchio's own compile definitions (lib/cmake/pinocchio), without the explicit template
# instantiation: the algorithms inline into the harness, as in a tuned user build.
if [ ! -x "$work/pinocchio_chain" ] || [ "$here/pinocchio_chain.cpp" -nt "$work/pinocchio_chain" ]; then
  echo "compiling the Pinocchio harness (about 90 s)" >&2
  g++ -O3 -DNDEBUG -std=c++17 -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
    -I"$prefix/include" -I"$prefix/include/eigen3" "$here/pinocchio_chain.cpp" -o "$work/pinocchio_chain" \
    -L"$prefix/lib" -lpinocchio_default -Wl,-rpath,"$prefix/lib"
fi

{
  echo "{\"date\": \"$(date -u +%Y-%m-%dT%H:%M:%SZ)\", \"cpu\": \"$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)\","
  echo " \"gcc\": \"$(gcc -dumpfullversion)\", \"sympy\": \"1.14.0\", \"pinocchio\": \"4.1.0\", \"runs\": ["
  first=1
  for n in "${ns[@]}"; do
    echo "pendulum_cart_$n" >&2
    s="$("$venv/bin/python" "$here/sympy_chain.py" "$n" "$work")"
    read -r pns pacc <<<"$("$work/pinocchio_chain" "$n" | sed 's/ /|/' | tr '|' ' ')"
    p="{\"peer\": \"pinocchio_aba\", \"n\": $n, \"ns_per_call\": $pns, \"u_dot\": [$(echo "$pacc" | tr ' ' ',')]}"
    [ $first -eq 1 ] || echo ","
    first=0
    echo "  $s,"
    echo "  $p"
  done
  echo "]}"
} >"$out.tmp"
mv "$out.tmp" "$out"
echo "wrote $out" >&2
