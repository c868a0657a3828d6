#!/usr/bin/env bash
# kane's derivative functions (what a controller calls: u' and inverse dynamics differentiated,
# M^{-1}) against Pinocchio's analytic derivatives and against Pinocchio's generated code
# (CppADCodeGen), side by side in one run:
#
#   bench/peers/derivatives.sh
#
# Robots: panda, ur5, solo12 (robots/urdf/, fixed base), solo12_floating (solo12 on a free
# base) and talos_reduced_floating (example-robot-data's talos_reduced on a free base, nv 38).
#
# Environment:
#   ERD=<dir>               example-robot-data's robots directory
#                           (default /tmp/erd/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots).
#   ROBOTS=<a,b,..>         a subset of the robots above (default all five).
#   STATES=32               random states per robot, timed in turn (all sides the same states).
#   ROUNDS=3                runs of each harness, alternating; the best of each is printed.
#   CODEGEN=1               also Pinocchio's generated code; CODEGEN=0 leaves it out. The first
#                           run compiles its harness (6-12 min, 7 GB) and generates 4 libraries
#                           per robot (CppAD's tape, CppADCodeGen's C, gcc -O3 -march=native):
#                           ~20 min for the five robots on this 2-core machine, 14 of them
#                           talos_reduced's (gcc; BENCHMARKS.md "Derivatives" has the times per
#                           function); they are cached under target/peers/derivatives/codegen/
#                           (keyed by the model's numbers), so a rerun only loads them.
#   KANE_DERIVE=<binary>    a kane-derive to run; default `cargo run --release -p kane-examples
#                           --bin kane-derive` in the work tree (the modules are the work tree's:
#                           its kane-sym, kane-codegen as they are).
#   REDERIVE=1              derive every module again; by default a module is kept when kane's
#                           sources (or the KANE_DERIVE binary), the URDF and the flags are
#                           unchanged since it was derived (talos_reduced's takes ~8 minutes),
#                           with the derive time its run recorded.
#   PEERS_VENV=<dir>        the venv with Pinocchio (default bench/peers/.venv).
#
# States: tests/reference/derivatives_pinocchio.py --urdf .. --states $STATES (random q, v, a,
# tau, and Pinocchio's derivatives as reference; its seed is the committed fixtures', so for the
# committed robots these are the first states of tests/reference/derivatives/<robot>.json),
# written to target/peers/derivatives/fixtures/. kane: `kane-derive --urdf <file> [--floating]
# [--mimic independent] --outputs u_dot,u_dot_derivatives,inverse_dynamics_derivatives,
# mass_matrix_inverse` writes the module (derive + emit seconds and peak memory from its
# --report). The module is split into one module per timed function (derivatives/split.py: the
# module without the other three, each function byte for byte), each a `#![no_std]` crate of its
# own in a throwaway crate assembled under target/peers/derivatives/crate/ from
# bench/peers/derivatives/ (build.rs re-exports the functions, main.rs times them), built
# --release with -C target-cpu=native: each function's crate is built alone first (`cargo build
# -p module-<robot>-<function>`, libm already built), and that build is its compile time, with
# its peak memory sampled each second (recorded with the function's hash, so an unchanged
# function is not compiled again and keeps its time). A function whose build fails, or is
# stopped because the machine runs out of memory (MEMORY_FLOOR_GB=3: the available memory under
# which it is stopped), is shown as `-` and the others are timed. main.rs times
# `u_dot_derivatives` (du_dq, du_du, du_dw), `inverse_dynamics_derivatives` (at the fixture's
# a: dtau_dq, dtau_du, dtau_da), `mass_matrix_inverse` (all of M^{-1}) and `u_dot` for scale.
# Pinocchio 4.1: derivatives/pinocchio_derivatives.cpp (-O3 -march=native, the model rebuilt
# header-only from derivatives/export.py's numbers) times computeABADerivatives,
# computeRNEADerivatives, computeMinverse (its upper triangle) and aba;
# derivatives/pinocchio_codegen.cpp times the raw calls of the libraries CodeGenABADerivatives,
# CodeGenRNEADerivatives, CodeGenMinv (the upper triangle) and CodeGenABA (u' only) generate.
# Every call is timed over all the states in turn, batches doubled past 50 ms, best of 5
# rounds, ns per call; each harness run ROUNDS times, Pinocchio's, its generated code's and
# kane's in turn, the best run kept. Prints one line per robot and function (speedup =
# Pinocchio ns / kane ns, for both peers), each side's worst relative difference (norm-wise per
# matrix) to Pinocchio's ddq_dq and dtau_dq on the timed states, then what each side's code took
# to make: kane's derive + emit (the four functions in one run) and each function's release
# compile, CppADCodeGen's tape, C and gcc per function. Nothing is written outside target/ (and
# the venv).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${PEERS_VENV:-$here/.venv}"
work="$root/target/peers/derivatives"
crate="$work/crate"
erd="${ERD:-/tmp/erd/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots}"
states="${STATES:-32}"
rounds="${ROUNDS:-3}"
codegen="${CODEGEN:-1}"
# name | URDF | base | kane-derive's other flags (panda's fingers and talos' gripper joints
# mimic others: independent coordinates, as Pinocchio's buildModelFromUrdf reads them)
all=(
  "panda|$root/robots/urdf/panda.urdf||--mimic independent"
  "ur5|$root/robots/urdf/ur5.urdf||"
  "solo12|$root/robots/urdf/solo12.urdf||"
  "solo12_floating|$root/robots/urdf/solo12.urdf|--floating|"
  "talos_reduced_floating|$erd/talos_data/robots/talos_reduced.urdf|--floating|--mimic independent"
)
robots=()
for r in "${all[@]}"; do
  case ",${ROBOTS:-${r%%|*}}," in *",${r%%|*},"*) robots+=("$r") ;; esac
done
[ ${#robots[@]} -gt 0 ] || { echo "ROBOTS=$ROBOTS names none of: ${all[*]%%|*}" >&2; exit 1; }
mkdir -p "$work/fixtures" "$work/modules" "$work/codegen" "$crate/src" "$crate/modules"
copy() { cmp -s "$1" "$2" || cp "$1" "$2"; }
now() { date +%s.%N; }

[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install -q "pin==4.1.0" "cmeel-eigen"
[ "$codegen" = 1 ] && "$venv/bin/pip" install -q "cmeel-cppad==20250000.2" "cmeel-cppadcodegen==2.4.3"
prefix="$("$venv/bin/python" -c 'import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), "cmeel.prefix"))')"
cxx=(g++ -O3 -march=native -DNDEBUG -std=c++17 -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -I"$prefix/include" -I"$prefix/include/eigen3")
# compile <source> <binary> <minutes> <libraries...>: when the binary is older than its sources.
compile() {
  local src="$here/derivatives/$1" bin="$work/$2"
  if [ ! -x "$bin" ] || [ "$src" -nt "$bin" ] || [ "$here/derivatives/common.hpp" -nt "$bin" ]; then
    echo "compiling $1 ($3 minutes)" >&2
    local t0; t0=$(now)
    "${cxx[@]}" "$src" -o "$bin.tmp" -L"$prefix/lib" "${@:4}" -Wl,-rpath,"$prefix/lib" 2>"$bin.log" \
      || { tail -n 40 "$bin.log" >&2; exit 1; }
    mv "$bin.tmp" "$bin"
    printf '  compiled in %.0f s\n' "$(echo "$(now) - $t0" | bc -l)" >&2
  fi
}
compile pinocchio_derivatives.cpp pinocchio_derivatives 3-5 -lpinocchio_default
[ "$codegen" = 1 ] && compile pinocchio_codegen.cpp pinocchio_codegen 5-7 -lpinocchio_default -lcppad_lib -ldl

# kane-derive: the work tree's, built once (release).
if [ -n "${KANE_DERIVE:-}" ]; then
  derive=("$KANE_DERIVE")
else
  (cd "$root" && cargo build -q --release -p kane-examples --bin kane-derive)
  derive=(cargo run -q --release -p kane-examples --bin kane-derive --)
fi
# What the modules are made by (kane's sources as they are in the work tree, or the given
# binary): a module is derived again only when this, the URDF or the flags changed (or
# REDERIVE=1): talos_reduced's takes 6-8 minutes.
maker="$(if [ -n "${KANE_DERIVE:-}" ]; then sha256sum "$KANE_DERIVE"; else
  git -C "$root" ls-files -s -- kane-sym kane-codegen kane-runtime examples Cargo.lock
  git -C "$root" diff HEAD -- kane-sym kane-codegen kane-runtime examples Cargo.lock
  git -C "$root" ls-files --others --exclude-standard -- kane-sym kane-codegen kane-runtime examples | (cd "$root" && xargs -r cat); fi | sha256sum)"
described="work tree of $(git -C "$root" rev-parse --short=12 HEAD)$(git -C "$root" diff --quiet HEAD -- kane-sym kane-codegen kane-runtime examples/src/bin/kane-derive.rs && [ -z "$(git -C "$root" status --porcelain -- kane-sym kane-codegen kane-runtime)" ] || echo ' + uncommitted changes')"

# Per robot: the states (Pinocchio's fixture), Pinocchio's model as numbers, kane's module.
spec=""
deps=""
declare -A made
for r in "${robots[@]}"; do
  IFS='|' read -r name urdf base flags <<<"$r"
  [ -f "$urdf" ] || { echo "missing $urdf (ERD=...)" >&2; exit 1; }
  fixture="$work/fixtures/$name.json"
  # shellcheck disable=SC2086
  "$venv/bin/python" "$root/tests/reference/derivatives_pinocchio.py" --urdf "$urdf" --name "$name" $base \
    --out "$work/fixtures" --states "$states" >&2
  # shellcheck disable=SC2086
  "$venv/bin/python" "$here/derivatives/export.py" "$urdf" "$fixture" "$work/$name.model" "$work/$name.states" $base
  file="$work/modules/$name.rs"
  key="$( (echo "$maker $base $flags"; cat "$urdf") | sha256sum | cut -c1-64)"
  if [ "${REDERIVE:-0}" != 1 ] && [ -f "$file" ] && [ -f "$work/modules/$name.report.json" ] \
    && [ "$(cat "$work/modules/$name.key" 2>/dev/null)" = "$key" ]; then
    echo "$name: kane, the URDF and the flags unchanged: the module of $(date -u -r "$file" +%FT%TZ) kept (REDERIVE=1 derives it again)" >&2
  else
    echo "deriving $name (kane-derive --urdf $(basename "$urdf") $base $flags)" >&2
    new="$work/modules/$name.new"
    rm -rf "$new" && mkdir -p "$new"
    # Symbolica's licence notice goes to stdout: kept off this script's table.
    # shellcheck disable=SC2086
    (cd "$root" && "${derive[@]}" --urdf "$urdf" $base $flags \
      --outputs u_dot,u_dot_derivatives,inverse_dynamics_derivatives,mass_matrix_inverse \
      --out "$new" --report "$work/modules/$name.report.json") 2>&1 | tee "$work/modules/$name.derive.log" >&2
    module=("$new"/*.rs)
    [ ${#module[@]} -eq 1 ] || { echo "kane-derive wrote ${#module[@]} modules in $new" >&2; exit 1; }
    # Replaced only when changed, so that an unchanged module is not compiled again.
    copy "${module[0]}" "$file"
    rm -rf "$new"
    echo "$key" >"$work/modules/$name.key"
  fi
  made[$name]="$(python3 -c 'import json, sys; r = json.load(open(sys.argv[1]))
print("%.1f %.2f" % (r["derive_seconds"] + r["emit_seconds"], (r["peak_memory_bytes"] or 0) / 1e9))' "$work/modules/$name.report.json")"
  grep -q "waiting for another kane process" "$work/modules/$name.derive.log" && made[$name]+=" waited" || made[$name]+=" -"
  echo "  derived and emitted in $(cut -d' ' -f1 <<<"${made[$name]}") s" >&2
  # One module per timed function (split.py), each a crate of its own: compiled and timed alone.
  for f in $("$venv/bin/python" "$here/derivatives/split.py" "$file" "$work/modules/$name"); do
    dir="$crate/modules/$name-$f"
    mkdir -p "$dir/src"
    printf '[package]\nname = "module-%s-%s"\nversion = "0.0.0"\nedition = "2024"\npublish = false\n\n[dependencies]\nlibm = "0.2"\n' \
      "$name" "$f" >"$dir/Cargo.toml.new"
    printf '#![no_std]\n#[allow(clippy::all, unused)]\n#[rustfmt::skip]\npub mod m { include!(%s); }\n' \
      "\"$work/modules/$name/$f.rs\"" >"$dir/src/lib.rs.new"
    for x in Cargo.toml src/lib.rs; do copy "$dir/$x.new" "$dir/$x"; rm "$dir/$x.new"; done
  done
done

# cargo_bench <deps> <args>: cargo build --release in the throwaway crate, its dependencies
# (the function crates) as given.
cargo_bench() {
  cat >"$crate/Cargo.toml.new" <<TOML
[package]
name = "derivatives-bench"
version = "0.0.0"
edition = "2024"
publish = false
build = "build.rs"

[[bin]]
name = "derivatives"
path = "src/main.rs"

[workspace]
members = [$(for d in "$crate"/modules/*/; do printf '"modules/%s", ' "$(basename "$d")"; done)]

[dependencies]
libm = "0.2"
serde_json = "1"
$1
TOML
  copy "$crate/Cargo.toml.new" "$crate/Cargo.toml"
  rm "$crate/Cargo.toml.new"
  (cd "$crate" && DERIVATIVE_MODULES="$spec" RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR="$crate/target" \
    cargo build -q --release "${@:2}")
}
[ -f "$crate/Cargo.lock" ] || cp "$root/Cargo.lock" "$crate/Cargo.lock"
copy "$here/derivatives/build.rs" "$crate/build.rs"
copy "$here/derivatives/main.rs" "$crate/src/main.rs"
copy "$here/timing.rs" "$crate/src/timing.rs"

# Each function's crate alone, timed (libm built before). rustc takes memory and time
# superlinear in a function's size (talos_reduced's u_dot_derivatives, 64k lines: killed at
# 17 GB): a build is stopped when the machine's available memory falls under MEMORY_FLOOR_GB
# (default 3) or after COMPILE_TIMEOUT_MIN (default 40) minutes, and recorded as not compiled.
# The result is recorded with the function's hash, so an unchanged function is not compiled (or
# tried) again; delete modules/<robot>-<function>.compile to retry.
echo "building the generated functions (kane $described), each alone" >&2
floor=$(( ${MEMORY_FLOOR_GB:-3} * 1024 * 1024 ))
timeout_s=$(( ${COMPILE_TIMEOUT_MIN:-40} * 60 ))
descendants() { echo "$1"; for c in $(ps -o pid= --ppid "$1"); do descendants "$c"; done; }
# guarded <log> <out> <command...>: the command (stdout to <out>, stderr to <log>), its peak
# memory sampled each second into $peak_kb (the sum over its processes), stopped (status 137)
# under the memory floor or past the time limit.
guarded() {
  "${@:3}" >"$2" 2>"$1" &
  local pid=$! rss start=$SECONDS why
  peak_kb=0
  while kill -0 "$pid" 2>/dev/null; do
    # shellcheck disable=SC2046
    rss=$(cat $(descendants "$pid" | sed 's|.*|/proc/&/status|') 2>/dev/null | awk '/^VmRSS/ {s += $2} END {print s + 0}')
    [ "$rss" -gt "$peak_kb" ] && peak_kb=$rss
    why=""
    [ "$(awk '/MemAvailable/ {print $2}' /proc/meminfo)" -lt "$floor" ] && why="less than ${MEMORY_FLOOR_GB:-3} GB of memory left"
    [ $((SECONDS - start)) -gt "$timeout_s" ] && why="still compiling after ${COMPILE_TIMEOUT_MIN:-40} minutes"
    if [ -n "$why" ]; then
      echo "stopped: $why" >>"$1"
      # shellcheck disable=SC2046
      kill -9 $(descendants "$pid" | tac) 2>/dev/null || true
    fi
    sleep 1
  done
  wait "$pid"
}
cargo_bench "" -p libm -p serde_json
deps=""
spec=""
declare -A compiled
for r in "${robots[@]}"; do
  IFS='|' read -r name _ _ _ <<<"$r"
  ok=""
  for f in u_dot u_dot_derivatives inverse_dynamics_derivatives mass_matrix_inverse; do
    src="$work/modules/$name/$f.rs" record="$work/modules/$name-$f.compile"
    sum="$(sha256sum "$src" | cut -c1-64)"
    was="" secs="" peak=""
    [ -f "$record" ] && read -r was secs peak <"$record"
    if [ "$was" = "$sum" ] && [ "$secs" = failed ]; then
      echo "  $name $f: did not compile before (peak $peak GB; delete $record to retry)" >&2
    else
      messages="$work/modules/$name-$f.json"
      for _ in 1 2; do
        t0=$(now)
        if guarded "$work/modules/$name-$f.log" "$messages" cargo_bench "" -p "module-$name-$f" --message-format=json; then
          status=0
        else
          status=$?
        fi
        s="$(echo "$(now) - $t0" | bc -l)"
        fresh="$(grep '"reason":"compiler-artifact"' "$messages" | grep -F "module-$name-$f@" | grep -c '"fresh":true' || true)"
        # Built before but not recorded (or recorded for other code): built again, to be timed.
        [ "$status" = 0 ] && [ "$fresh" != 0 ] && [ "$was" != "$sum" ] || break
        touch "$crate/modules/$name-$f/src/lib.rs"
      done
      if [ "$status" != 0 ]; then
        tail -n 3 "$work/modules/$name-$f.log" >&2
        secs=failed
        peak="$(echo "$peak_kb" | awk '{printf "%.2f", $1 / 1024 / 1024}')"
        # Recorded unless something else ended rustc (a signal this script did not send).
        if grep -q '^stopped: ' "$work/modules/$name-$f.log" || ! grep -q '(signal: ' "$work/modules/$name-$f.log"; then
          echo "$sum failed $peak" >"$record"
        fi
      elif [ "$fresh" = 0 ]; then
        # Compiled now (cargo did not find it fresh): this is its time. An unchanged function is
        # not compiled again, and keeps the recorded time.
        secs="$(printf '%.1f' "$s")"
        peak="$(echo "$peak_kb" | awk '{printf "%.2f", $1 / 1024 / 1024}')"
        echo "$sum $secs $peak" >"$record"
      fi
      echo "  $name $f: $([ "$secs" = failed ] && echo "not compiled" || echo "$secs s") (peak $peak GB)" >&2
    fi
    compiled[$name-$f]="$secs ${peak:-?} $(python3 -c 'import os, sys; print("%.1f" % (os.path.getsize(sys.argv[1]) / 1e6))' "$src")"
    if [ "$secs" != failed ]; then
      ok+="$f,"
      deps+="module-$name-$f = { path = \"modules/$name-$f\" }"$'\n'
    fi
  done
  [ -n "$ok" ] || { echo "$name: no function of kane's module compiled" >&2; exit 1; }
  spec+="$name=$work/modules/$name.rs:${ok%,} "
done
cargo_bench "$deps" --bin derivatives
bin="$crate/target/release/derivatives"

# The generated code's libraries: made by the first run of pinocchio_codegen for a model
# (keyed by its numbers and the C compiler's flags), loaded by every later one.
declare -A cache fresh
if [ "$codegen" = 1 ]; then
  for r in "${robots[@]}"; do
    IFS='|' read -r name _ _ _ <<<"$r"
    cache[$name]="$work/codegen/$name-$( (cat "$work/$name.model"; echo "gcc -O3 -march=native; $(gcc -dumpfullversion)") | sha256sum | cut -c1-12)"
    if [ "$(ls "${cache[$name]}"/*.times 2>/dev/null | wc -l)" -lt 4 ]; then
      echo "generating Pinocchio's code for $name (CppADCodeGen, gcc)" >&2
      t0=$(now)
      (cd "$work" && "$work/pinocchio_codegen" "$work/$name.model" "$work/$name.states" "${cache[$name]}") >"${cache[$name]}.first" \
        || { echo "pinocchio_codegen failed on $name" >&2; exit 1; }
      printf '  generated in %.0f s\n' "$(echo "$(now) - $t0" | bc -l)" >&2
      fresh[$name]=1
    fi
  done
fi

echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "kane: $described; $(rustc --version); gcc $(gcc -dumpfullversion), Pinocchio 4.1.0$([ "$codegen" = 1 ] && echo ", CppAD 20250000.2, CppADCodeGen 2.4.3"); $states states per robot, best of $rounds runs"
echo "load before: $(uptime)"
printf '%-23s %-82s %9s %13s %8s %11s %8s\n' robot "kane function / Pinocchio function / Pinocchio's generated code" kane_ns \
  pinocchio_ns speedup codegen_ns speedup
errors=""
builds=""
best() { python3 -c 'import sys; print("%.1f" % min(float(x) for x in sys.argv[1:]))' "$@"; }
ratio() { if [ "$1" = - ] || [ "$2" = - ]; then echo -; else printf '%.2f' "$(echo "$1 / $2" | bc -l)"; fi; }
# kane's function | Pinocchio's | the generated one (pinocchio_codegen's name) | the field of each output line
functions=("u_dot_derivatives|computeABADerivatives|CodeGenABADerivatives|partial_aba|4"
  "inverse_dynamics_derivatives|computeRNEADerivatives|CodeGenRNEADerivatives|partial_rnea|6"
  "mass_matrix_inverse|computeMinverse|CodeGenMinv|minv|8" "u_dot|aba|CodeGenABA (for scale)|aba|2")
for r in "${robots[@]}"; do
  IFS='|' read -r name _ _ _ <<<"$r"
  # The sides in turn, ROUNDS times; the best of each (the machine may be loaded).
  declare -A runs=()
  for _ in $(seq "$rounds"); do
    pin_out="$("$work/pinocchio_derivatives" "$work/$name.model" "$work/$name.states")"
    [ "$codegen" = 1 ] && cg_out="$(cd "$work" && "$work/pinocchio_codegen" "$work/$name.model" "$work/$name.states" "${cache[$name]}")"
    kane_out="$("$bin" "$name" "$work/fixtures/$name.json")"
    for x in 2 4 6 8; do
      runs[p$x]+=" $(sed -n 1p <<<"$pin_out" | cut -d' ' -f$x)"
      runs[k$x]+=" $(sed -n 1p <<<"$kane_out" | cut -d' ' -f$x)"
      [ "$codegen" = 1 ] && runs[g$x]+=" $(sed -n 1p <<<"$cg_out" | cut -d' ' -f$x)"
    done
  done
  for k in "${!runs[@]}"; do
    # shellcheck disable=SC2086
    runs[$k]="$(best ${runs[$k]})"
  done
  read -r d mem waited <<<"${made[$name]}"
  builds+="  $name: kane derive + emit $d s for the four (peak $mem GB$([ "$waited" = waited ] && echo ', after waiting for the Symbolica lock' || true))"
  [ "$codegen" = 1 ] && [ -z "${fresh[$name]:-}" ] && builds+="; CppADCodeGen's libraries made $(date -u -r "$(ls "${cache[$name]}"/*.times | head -1)" +%FT%TZ)"
  builds+=$'\n'
  for row in "${functions[@]}"; do
    IFS='|' read -r f pf gf cf x <<<"$row"
    k="${runs[k$x]}" p="${runs[p$x]}" g="${runs[g$x]:--}"
    [ "$k" = nan ] && k=-
    printf '%-23s %-82s %9s %13s %8s %11s %8s\n' "$name" "$f / $pf / $gf" "$k" "$p" "$(ratio "$p" "$k")" "$g" "$(ratio "$g" "$k")"
    read -r c peak mb <<<"${compiled[$name-$f]}"
    builds+="$(printf '    %-28s kane: rustc %s (peak %s GB, %s MB of Rust)' "$f" \
      "$([ "$c" = failed ] && echo "did not compile" || echo "$c s")" "$peak" "$mb")"
    if [ "$codegen" = 1 ]; then
      builds+="$(grep "^build $cf " <<<"$cg_out" | awk '{printf "; CppADCodeGen: tape %.1f s + C %.1f s + gcc %.1f s = %.1f s (%.1f MB of C)",
        $4, $6, $8, $4 + $6 + $8, $10}')"
    fi
    builds+=$'\n'
  done
  errors+="  $name: kane $(sed -n 2p <<<"$kane_out"); Pinocchio $(sed -n 2p <<<"$pin_out")"
  [ "$codegen" = 1 ] && errors+="; generated $(sed -n 2p <<<"$cg_out")"
  errors+=$'\n'"    ($(sed -n 3p <<<"$kane_out" | sed 's/^title //'))"$'\n'
done
echo "load after: $(uptime)"
echo
echo "worst relative difference over the states to Pinocchio's ddq_dq and dtau_dq (the fixture's, from its Python bindings):"
printf '%s' "$errors"
echo
echo "making the code: kane's module (one kane-derive for the four functions) split into one crate per function, each"
echo "compiled alone (release, target-cpu=native); CppADCodeGen: one library per function (gcc -O3 -march=native):"
printf '%s' "$builds"
