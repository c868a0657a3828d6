#!/usr/bin/env bash
# Two humanoids from example-robot-data, fixed and floating base, kane against Pinocchio's ABA,
# RNEA and CRBA, side by side in one run:
#
#   bench/peers/humanoids.sh
#
# Robots: g1 (g1_description/urdf/g1_29dof_rev_1_0.urdf) and talos_reduced
# (talos_data/robots/talos_reduced.urdf), each as g1, g1_floating, talos_reduced,
# talos_reduced_floating.
#
# Environment:
#   ERD=<dir>               example-robot-data's robots directory
#                           (default /tmp/erd/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots).
#   FIXTURES=<dir>          the Pinocchio fixtures <name>.json (default /tmp/kane-unseen); a missing
#                           one is written by tests/reference/robots_pinocchio.py.
#   KANE_REV=52a5403        the commit of kane measured (its kane-sym, kane-codegen, kane-runtime by
#                           `git archive` into target/peers/kane-<commit>/, as chain_tree.sh does).
#                           The default is the commit chain_tree.sh's build of kane-sym is for, so
#                           that build is reused (kane-sym in release from scratch takes ~10 min);
#                           the tree forms' u_dot, inverse_dynamics and mass_matrix are the same
#                           there and at 674478c.
#   CARGO_TARGET_DIR        default target/peers/chain_tree/target (shared with chain_tree.sh, so
#                           its kane-sym build is reused).
#   PEERS_VENV=<dir>        the venv with Pinocchio (default bench/peers/.venv).
#
# kane: each robot read with `kane_sym::urdf::Import` (`.floating_base(..)`, mimic joints
# independent) and derived with `Generator::tree_with(tree, Form::Auto, options)` (mass matrix
# and inverse dynamics asked for) in the build script of a throwaway crate assembled under
# target/peers/humanoids/ from bench/peers/humanoids/, built --release with
# -C target-cpu=native. Pinocchio 4.1: pinocchio_robot.cpp on the model export_robot.py writes
# (as robots.sh). Both at the fixture's first state (q, v, a, tau), each function timed with
# iterations doubled past 50 ms, then the best of 5 rounds. Prints one line per robot and
# function, the largest |u'_kane - u'_ABA| per robot, and the form Auto chose for each module.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${PEERS_VENV:-$here/.venv}"
work="$root/target/peers"
crate="$work/humanoids"
erd="${ERD:-/tmp/erd/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots}"
fixtures="${FIXTURES:-/tmp/kane-unseen}"
rev="${KANE_REV:-52a5403}"
robots=(g1 g1_floating talos_reduced talos_reduced_floating)
urdf_of() {
  case "${1%_floating}" in
    g1) echo "$erd/g1_description/urdf/g1_29dof_rev_1_0.urdf" ;;
    talos_reduced) echo "$erd/talos_data/robots/talos_reduced.urdf" ;;
  esac
}
mkdir -p "$work" "$crate/src"

[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install -q "pin==4.1.0" "cmeel-eigen"
prefix="$("$venv/bin/python" -c 'import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), "cmeel.prefix"))')"
pin="$work/pinocchio_robot"
if [ ! -x "$pin" ] || [ "$here/pinocchio_robot.cpp" -nt "$pin" ]; then
  echo "compiling the Pinocchio harness (3-5 minutes)" >&2
  g++ -O3 -march=native -DNDEBUG -std=c++17 -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
    -I"$prefix/include" -I"$prefix/include/eigen3" "$here/pinocchio_robot.cpp" -o "$pin" \
    -L"$prefix/lib" -lpinocchio_default -Wl,-rpath,"$prefix/lib"
fi

# The fixtures (the timing state) and Pinocchio's models as numbers.
spec=""
for r in "${robots[@]}"; do
  urdf="$(urdf_of "$r")"
  [ -f "$urdf" ] || { echo "missing $urdf (ERD=...)" >&2; exit 1; }
  floating=""
  [ "${r%_floating}" = "$r" ] || floating="--floating"
  if [ ! -f "$fixtures/$r.json" ]; then
    echo "writing the fixture $fixtures/$r.json" >&2
    "$venv/bin/python" "$root/tests/reference/robots_pinocchio.py" --urdf "$urdf" --name "$r" $floating --out "$fixtures" >&2
  fi
  "$venv/bin/python" "$here/export_robot.py" "$urdf" "$fixtures/$r.json" $floating >"$work/$r.model"
  spec+="$r=$urdf${floating:+:floating} "
done

# The kane crates measured, a commit's snapshot (as chain_tree.sh).
commit="$(git -C "$root" rev-parse --verify "$rev^{commit}")"
kane="$work/kane-${commit:0:12}"
if [ ! -d "$kane" ]; then
  rm -rf "$kane.tmp" && mkdir -p "$kane.tmp"
  git -C "$root" archive "$commit" Cargo.toml Cargo.lock kane-sym kane-codegen kane-runtime workspace-hack \
    | tar -x -C "$kane.tmp"
  mv "$kane.tmp" "$kane"
fi
described="commit ${commit:0:12} ($(git -C "$root" log -1 --format=%cd --date=iso-strict "$commit"))"

copy() { cmp -s "$1" "$2" || cp "$1" "$2"; }
cat >"$crate/Cargo.toml.new" <<TOML
[package]
name = "humanoids-bench"
version = "0.0.0"
edition = "2024"
publish = false
build = "build.rs"

[[bin]]
name = "humanoids"
path = "src/main.rs"

[workspace]

[dependencies]
kane-runtime = { path = "$kane/kane-runtime", default-features = false }
libm = "0.2"
serde_json = "1"

[build-dependencies]
kane-sym = { path = "$kane/kane-sym" }

[profile.release.build-override]
opt-level = 3
TOML
copy "$crate/Cargo.toml.new" "$crate/Cargo.toml"
rm "$crate/Cargo.toml.new"
# The snapshot's lock file: the dependency versions the shared kane-sym build was made with.
[ -f "$crate/Cargo.lock" ] || cp "$kane/Cargo.lock" "$crate/Cargo.lock"
copy "$here/humanoids/build.rs" "$crate/build.rs"
copy "$here/humanoids/main.rs" "$crate/src/main.rs"

echo "building the generated modules (${robots[*]}; kane $described)" >&2
t0=$(date +%s)
export RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$work/chain_tree/target}"
(cd "$crate" && cargo build -q --release -p kane-runtime)
(cd "$crate" && HUMANOIDS="$spec" cargo build -q --release --bin humanoids)
echo "built in $(( $(date +%s) - t0 )) s" >&2
bin="$CARGO_TARGET_DIR/release/humanoids"

echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "kane: $described; $(rustc --version); gcc $(gcc -dumpfullversion), Pinocchio 4.1.0"
echo "load before: $(uptime)"
printf '%-24s %-24s %10s %12s %8s\n' robot function kane_ns pinocchio_ns speedup
forms=""
diffs=""
for r in "${robots[@]}"; do
  pin_out="$("$pin" <"$work/$r.model")"
  kane_out="$("$bin" "$r" "$fixtures/$r.json")"
  read -r _ pa _ pr _ pc <<<"$(sed -n 1p <<<"$pin_out")"
  read -r _ ka _ kr _ kc <<<"$(sed -n 1p <<<"$kane_out")"
  for row in "u_dot/aba $ka $pa" "inverse_dynamics/rnea $kr $pr" "mass_matrix/crba $kc $pc"; do
    read -r f k p <<<"$row"
    printf '%-24s %-24s %10s %12s %8.2f\n' "$r" "$f" "$k" "$p" "$(echo "$p / $k" | bc -l)"
  done
  diffs+="$(python3 -c "import sys; a=[float(x) for x in sys.argv[1].split()]; b=[float(x) for x in sys.argv[2].split()]; print('  %-24s max |u_kane - u_pin| = %.3e  (max |u_pin| = %.3e)' % (sys.argv[3], max(abs(x-y) for x,y in zip(a,b)), max(abs(y) for y in b)))" \
    "$(sed -n 2p <<<"$kane_out")" "$(sed -n 2p <<<"$pin_out")" "$r")"$'\n'
  forms+="  $r: $(sed -n 3p <<<"$kane_out")"$'\n'
done
echo "load after: $(uptime)"
echo
echo "u' against ABA's:"
printf '%s' "$diffs"
echo
echo "Form::Auto's choice per module:"
printf '%s' "$forms"
