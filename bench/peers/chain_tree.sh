#!/usr/bin/env bash
# The tree forms of the pendulum on a cart against Pinocchio's ABA, side by side in one run:
#
#   bench/peers/chain_tree.sh [n ...]      default n: 1 2 3 4 5 6 8 10 12 15 20 25 30 35 40
#
# Environment:
#   FORMS=recursive,articulated,dense   the tree forms, one column group each, in this order;
#                           each name maps to its kane_sym::tree::Form in form() of
#                           chain_tree/build.rs (recursive, articulated, dense, auto).
#   DENSE_MAX=10            the largest n the dense form is derived for.
#   KANE_REV=HEAD           the commit of kane measured: its kane-sym, kane-codegen and
#                           kane-runtime, extracted by `git archive` into target/peers/kane-<commit>/
#                           (so edits in progress in the work tree cannot break or skew a run);
#                           KANE_REV=worktree builds against the work tree as it is.
#   PEERS_VENV=<dir>        the venv with Pinocchio (default bench/peers/.venv).
#
# kane: `kane_sym::models::pendulum_cart_tree(n, p)` (Pinocchio's chain of pinocchio_chain.cpp:
# relative angles) derived through the public API (`Generator::tree_with`, in the build script
# of a throwaway crate assembled under target/peers/chain_tree/ from bench/peers/chain_tree/,
# kane-sym a path build-dependency at opt-level 3), built --release with -C target-cpu=native
# in its own CARGO_TARGET_DIR. Pinocchio 4.1 (pip `pin`, header-only templates, -O3
# -march=native): pinocchio_chain.cpp as it is. Both at pinocchio_chain.cpp's state (tau = 0)
# and the bench parameters p_k = 1 + 0.1 k; each u' timed as pinocchio_chain.cpp times ABA
# (iterations doubled past 50 ms, best of 5 batches). Prints a Markdown table, one row per n;
# the diff columns are compare.py's max |u'_kane - u'_ABA| / max(1, max |u'_ABA|), the larger
# of the absolute-angle and relative-angle comparisons; the run fails if one exceeds 1e-9.
# Then, where python3 has mpmath, chain_reference.py sets every u' (ABA's and each form's)
# against a 40-digit solution of the same chain: which side rounds, and by how much.
# Nothing is written outside target/ (and the venv).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${PEERS_VENV:-$here/.venv}"
work="$root/target/peers"
crate="$work/chain_tree"
ns=("$@")
[ ${#ns[@]} -gt 0 ] || ns=(1 2 3 4 5 6 8 10 12 15 20 25 30 35 40)
forms="${FORMS:-recursive,articulated,dense}"
rev="${KANE_REV:-HEAD}"
mkdir -p "$work" "$crate/src"

[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install -q "pin==4.1.0" "cmeel-eigen"
prefix="$("$venv/bin/python" -c 'import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), "cmeel.prefix"))')"
# run.sh builds target/peers/pinocchio_chain without -march=native; this one has its own name.
pin="$work/pinocchio_chain_native"
if [ ! -x "$pin" ] || [ "$here/pinocchio_chain.cpp" -nt "$pin" ]; then
  echo "compiling the Pinocchio harness (about 2 minutes)" >&2
  g++ -O3 -march=native -DNDEBUG -std=c++17 -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
    -I"$prefix/include" -I"$prefix/include/eigen3" "$here/pinocchio_chain.cpp" -o "$pin.tmp" \
    -L"$prefix/lib" -lpinocchio_default -Wl,-rpath,"$prefix/lib" 2>"$pin.log" \
    || { tail -n 40 "$pin.log" >&2; exit 1; }
  mv "$pin.tmp" "$pin"  # Eigen's AVX-512 stores warn (-Wstringop-overread): kept in $pin.log
fi

# The kane crates measured: a commit's, extracted once (outside the throwaway crate's directory,
# so that their workspace root is the snapshot's own Cargo.toml), or the work tree.
if [ "$rev" = worktree ]; then
  kane="$root"
  described="work tree of $(git -C "$root" rev-parse --short=12 HEAD)$(git -C "$root" diff --quiet HEAD -- kane-sym kane-codegen kane-runtime || echo ' + uncommitted changes')"
else
  commit="$(git -C "$root" rev-parse --verify "$rev^{commit}")"
  kane="$work/kane-${commit:0:12}"
  if [ ! -d "$kane" ]; then
    rm -rf "$kane.tmp" && mkdir -p "$kane.tmp"
    git -C "$root" archive "$commit" Cargo.toml Cargo.lock kane-sym kane-codegen kane-runtime workspace-hack \
      | tar -x -C "$kane.tmp"
    mv "$kane.tmp" "$kane"
  fi
  described="commit ${commit:0:12} ($(git -C "$root" log -1 --format=%cd --date=iso-strict "$commit"))"
fi

# The throwaway crate: its own [workspace] (it sits inside the repository's directory but is
# no member), the workspace's lock file as a start (the same dependency versions), sources
# copied only when changed (so an unchanged crate is not rebuilt).
copy() { cmp -s "$1" "$2" || cp "$1" "$2"; }
cat >"$crate/Cargo.toml.new" <<EOF
[package]
name = "chain-tree-bench"
version = "0.0.0"
edition = "2024"
publish = false
build = "build.rs"

[[bin]]
name = "chain_tree"
path = "src/main.rs"

[workspace]

[dependencies]
kane-runtime = { path = "$kane/kane-runtime", default-features = false }
libm = "0.2"

[build-dependencies]
kane-sym = { path = "$kane/kane-sym" }

# The derivation runs in the build script: kane-sym and Symbolica optimised, as a release
# kane-derive is.
[profile.release.build-override]
opt-level = 3
EOF
copy "$crate/Cargo.toml.new" "$crate/Cargo.toml"
rm "$crate/Cargo.toml.new"
[ -f "$crate/Cargo.lock" ] || cp "$root/Cargo.lock" "$crate/Cargo.lock"
copy "$here/chain_tree/build.rs" "$crate/build.rs"
copy "$here/chain_tree/main.rs" "$crate/src/main.rs"

echo "building the generated modules (n = ${ns[*]}; forms $forms; kane $described)" >&2
t0=$(date +%s)
# kane-runtime first, so that nothing of this build compiles beside the build script while it
# times the derivations.
export RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR="$crate/target"
(cd "$crate" && cargo build -q --release -p kane-runtime)
(cd "$crate" && CHAIN_NS="${ns[*]}" CHAIN_FORMS="$forms" CHAIN_DENSE_MAX="${DENSE_MAX:-10}" \
  cargo build -q --release --bin chain_tree)
echo "built in $(( $(date +%s) - t0 )) s" >&2

echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "kane: $described; $(rustc --version); gcc $(gcc -dumpfullversion), Pinocchio 4.1.0; forms: $forms"
echo "load before: $(uptime)"
echo
status=0
CHAIN_DUMP="$work/chain_tree.dump" "$crate/target/release/chain_tree" "$pin" "${ns[@]}" || status=$?
echo
echo "load after: $(uptime)"
# Every u' against a 40-digit solution of the same chain (system python3 with mpmath).
if python3 -c 'import mpmath' 2>/dev/null; then
  echo
  echo "error of each u' against a 40-digit reference (chain_reference.py; u' in $work/chain_tree.dump):"
  echo
  python3 "$here/chain_reference.py" "$work/chain_tree.dump" || status=$?
else
  echo "(python3 without mpmath: the 40-digit check, chain_reference.py, skipped)"
fi
exit $status
