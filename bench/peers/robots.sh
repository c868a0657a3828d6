#!/usr/bin/env bash
# kane's generated robots against Pinocchio's ABA, RNEA and CRBA, side by side on this machine:
#
#   bench/peers/robots.sh [robot ...]        default: panda ur5 solo12 solo12_floating
#
# Pinocchio 4.1 (pip `pin`, header-only templates, -O3 -march=native) and kane's committed
# modules (robots/src, release, -C target-cpu=native) at the same state, the first of
# tests/reference/robots/<robot>.json. Prints one line per robot and function, and the
# largest difference of the two u' (a check that both timed the same robot).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${PEERS_VENV:-$here/.venv}"
work="$root/target/peers"
robots=("$@")
[ ${#robots[@]} -gt 0 ] || robots=(panda ur5 solo12 solo12_floating)
mkdir -p "$work"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install -q "pin==4.1.0" "cmeel-eigen"
prefix="$("$venv/bin/python" -c 'import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), "cmeel.prefix"))')"
if [ ! -x "$work/pinocchio_robot" ] || [ "$here/pinocchio_robot.cpp" -nt "$work/pinocchio_robot" ]; then
  echo "compiling the Pinocchio harness (3-5 minutes)" >&2
  g++ -O3 -march=native -DNDEBUG -std=c++17 -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
    -I"$prefix/include" -I"$prefix/include/eigen3" "$here/pinocchio_robot.cpp" -o "$work/pinocchio_robot" \
    -L"$prefix/lib" -lpinocchio_default -Wl,-rpath,"$prefix/lib"
fi
(cd "$root" && RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR="$root/target/native" \
  cargo build -q --release -p kane-robots --example timing)
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%Y-%m-%dT%H:%M:%SZ)"
printf '%-8s %-18s %10s %10s %8s\n' robot function kane_ns pinocchio_ns speedup
for r in "${robots[@]}"; do
  fixture="$root/tests/reference/robots/$r.json"
  urdf="${r%_floating}"
  floating=""
  [ "$urdf" = "$r" ] || floating="--floating"
  "$venv/bin/python" "$here/export_robot.py" "$root/robots/urdf/$urdf.urdf" "$fixture" $floating >"$work/$r.model"
  pin_out="$("$work/pinocchio_robot" <"$work/$r.model")"
  kane_out="$("$root/target/native/release/examples/timing" "$r" "$fixture")"
  read -r _ pa _ pr _ pc <<<"$(sed -n 1p <<<"$pin_out")"
  read -r _ ka _ kr _ kc <<<"$(sed -n 1p <<<"$kane_out")"
  for row in "u_dot/aba $ka $pa" "inverse_dynamics/rnea $kr $pr" "mass_matrix/crba $kc $pc"; do
    read -r f k p <<<"$row"
    printf '%-8s %-18s %10s %10s %8.2f\n' "$r" "$f" "$k" "$p" "$(echo "$p / $k" | bc -l)"
  done
  python3 -c "import sys; a=[float(x) for x in sys.argv[1].split()]; b=[float(x) for x in sys.argv[2].split()]; print('  max |u_kane - u_pin| =', max(abs(x-y) for x,y in zip(a,b)))" \
    "$(sed -n 2p <<<"$kane_out")" "$(sed -n 2p <<<"$pin_out")"
done
