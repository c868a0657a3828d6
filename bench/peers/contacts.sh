#!/usr/bin/env bash
# kane's constrained dynamics (a robot held by contacts) against Pinocchio's constraintDynamics,
# side by side in one run:
#
#   bench/peers/contacts.sh
#
# Sets: solo12 (robots/urdf/solo12.urdf) floating, standing on four point contacts (FL_FOOT,
# FR_FOOT, HL_FOOT, HR_FOOT); talos_reduced (example-robot-data) floating, on two rigid 6-D soles
# (left_sole_link, right_sole_link). solo12's module also has `manifold_derivatives` (the
# derivatives of u' and of the contact forces along the set's constraints), timed against
# constraintDynamics followed by computeConstraintDynamicsDerivatives (Pinocchio's derivatives
# need its constraintDynamics on the same data first).
#
# Environment:
#   ERD=<dir>               example-robot-data's robots directory
#                           (default /tmp/erd/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots).
#   STATES=32               random states per set, timed in turn (both sides the same states).
#   ROUNDS=3                runs of each harness, alternating; the best of each is printed.
#   KANE_DERIVE=<binary>    a kane-derive to run; default `cargo run --release -p kane-examples
#                           --bin kane-derive` in the work tree (the contact sets are the work
#                           tree's: its kane-sym, kane-codegen and kane-runtime as they are).
#   PEERS_VENV=<dir>        the venv with Pinocchio (default bench/peers/.venv).
#
# States: tests/reference/contacts_pinocchio.py (random q; v projected onto the null space of
# the contacts' Jacobian; random tau; the dense KKT solution ddq, lambda as reference), written
# to target/peers/contacts/fixtures/. kane: `kane-derive --urdf <file> --floating --contacts
# <set>` writes the module; a throwaway crate assembled under target/peers/contacts/crate/ from
# bench/peers/contacts/ (build.rs includes the modules, main.rs times them) is built --release
# with -C target-cpu=native; it times `u_dot` and `contact_forces` (which calls u_dot: "u' and
# contact forces"). Pinocchio 4.1: contacts/pinocchio_contacts.cpp (-O3 -march=native, the model
# rebuilt header-only from contacts/export.py's numbers) times `constraintDynamics` (one
# RigidConstraintModel per contact, CONTACT_3D / CONTACT_6D at the frame's parent joint and
# placement, LOCAL_WORLD_ALIGNED, ProximalSettings(1e-12, 0, 1); returns ddq and lambda_c) and
# `aba` on the same model, without contacts, for scale. Every call is timed over all the states
# in turn, batches doubled past 50 ms, best of 5 rounds, ns per call; each harness run ROUNDS
# times, Pinocchio's and kane's in turn, the best run kept. Prints one line per set
# and comparison (speedup = Pinocchio ns / kane ns), then each side's worst relative error
# against the dense KKT solve. Nothing is written outside target/ (and the venv).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${PEERS_VENV:-$here/.venv}"
work="$root/target/peers/contacts"
crate="$work/crate"
erd="${ERD:-/tmp/erd/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots}"
states="${STATES:-32}"
rounds="${ROUNDS:-3}"
# name | URDF | contacts (frame[:6d],...) | kane-derive's other flags (talos' gripper joints mimic
# others: independent coordinates, as Pinocchio's buildModelFromUrdf reads them)
sets=(
  "solo12_four_feet|$root/robots/urdf/solo12.urdf|FL_FOOT,FR_FOOT,HL_FOOT,HR_FOOT|--contact-set four_feet --outputs u_dot,manifold_derivatives"
  "talos_reduced_two_soles|$erd/talos_data/robots/talos_reduced.urdf|left_sole_link:6d,right_sole_link:6d|--contact-set two_soles --mimic independent"
)
mkdir -p "$work/fixtures" "$work/modules" "$crate/src"
copy() { cmp -s "$1" "$2" || cp "$1" "$2"; }

[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install -q "pin==4.1.0" "cmeel-eigen"
prefix="$("$venv/bin/python" -c 'import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), "cmeel.prefix"))')"
pin="$work/pinocchio_contacts"
if [ ! -x "$pin" ] || [ "$here/contacts/pinocchio_contacts.cpp" -nt "$pin" ]; then
  echo "compiling the Pinocchio harness (3-5 minutes)" >&2
  g++ -O3 -march=native -DNDEBUG -std=c++17 -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
    -I"$prefix/include" -I"$prefix/include/eigen3" "$here/contacts/pinocchio_contacts.cpp" -o "$pin.tmp" \
    -L"$prefix/lib" -lpinocchio_default -Wl,-rpath,"$prefix/lib" 2>"$pin.log" \
    || { tail -n 40 "$pin.log" >&2; exit 1; }
  mv "$pin.tmp" "$pin"  # constraintDynamics is marked "unsupported" (a warning): kept in $pin.log
fi

# kane-derive: the work tree's, built once (release).
if [ -n "${KANE_DERIVE:-}" ]; then
  derive=("$KANE_DERIVE")
else
  (cd "$root" && cargo build -q --release -p kane-examples --bin kane-derive)
  derive=(cargo run -q --release -p kane-examples --bin kane-derive --)
fi
described="work tree of $(git -C "$root" rev-parse --short=12 HEAD)$(git -C "$root" diff --quiet HEAD -- kane-sym kane-codegen kane-runtime examples/src/bin/kane-derive.rs && [ -z "$(git -C "$root" status --porcelain -- kane-sym kane-codegen kane-runtime)" ] || echo ' + uncommitted changes')"

# Per set: the states (Pinocchio's fixture), Pinocchio's model as numbers, kane's module.
spec=""
for s in "${sets[@]}"; do
  IFS='|' read -r name urdf contacts flags <<<"$s"
  [ -f "$urdf" ] || { echo "missing $urdf (ERD=...)" >&2; exit 1; }
  fixture="$work/fixtures/$name.json"
  "$venv/bin/python" "$root/tests/reference/contacts_pinocchio.py" --urdf "$urdf" --name "$name" --floating \
    --contacts "$contacts" --out "$work/fixtures" --states "$states" >&2
  "$venv/bin/python" "$here/contacts/export.py" "$urdf" "$fixture" --floating >"$work/$name.model"
  echo "deriving $name (kane-derive --urdf $(basename "$urdf") --floating --contacts $contacts $flags)" >&2
  new="$work/modules/$name.new"
  rm -rf "$new" && mkdir -p "$new"
  t0=$(date +%s)
  # Symbolica's licence notice goes to stdout: kept off this script's table.
  # shellcheck disable=SC2086
  (cd "$root" && "${derive[@]}" --urdf "$urdf" --floating --contacts "$contacts" $flags --out "$new") >&2
  echo "  derived and emitted in $(( $(date +%s) - t0 )) s" >&2
  module=("$new"/*.rs)
  [ ${#module[@]} -eq 1 ] || { echo "kane-derive wrote ${#module[@]} modules in $new" >&2; exit 1; }
  # Replaced only when changed, so that an unchanged module is not compiled again.
  file="$work/modules/$name.rs"
  copy "${module[0]}" "$file"
  rm -rf "$new"
  spec+="$name=$file "
done

cat >"$crate/Cargo.toml.new" <<TOML
[package]
name = "contacts-bench"
version = "0.0.0"
edition = "2024"
publish = false
build = "build.rs"

[[bin]]
name = "contacts"
path = "src/main.rs"

[workspace]

[dependencies]
kane-runtime = { path = "$root/kane-runtime", default-features = false }
libm = "0.2"
serde_json = "1"
TOML
copy "$crate/Cargo.toml.new" "$crate/Cargo.toml"
rm "$crate/Cargo.toml.new"
[ -f "$crate/Cargo.lock" ] || cp "$root/Cargo.lock" "$crate/Cargo.lock"
copy "$here/contacts/build.rs" "$crate/build.rs"
copy "$here/contacts/main.rs" "$crate/src/main.rs"
copy "$here/timing.rs" "$crate/src/timing.rs"

echo "building the generated modules (kane $described)" >&2
t0=$(date +%s)
(cd "$crate" && CONTACT_MODULES="$spec" RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR="$crate/target" \
  cargo build -q --release --bin contacts)
echo "built in $(( $(date +%s) - t0 )) s" >&2
bin="$crate/target/release/contacts"

echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "kane: $described; $(rustc --version); gcc $(gcc -dumpfullversion), Pinocchio 4.1.0; $states states per set, best of $rounds runs"
echo "load before: $(uptime)"
printf '%-24s %-56s %9s %13s %8s\n' set "kane function / Pinocchio function" kane_ns pinocchio_ns speedup
errors=""
best() { python3 -c 'import sys; print("%.1f" % min(float(x) for x in sys.argv[1:]))' "$@"; }
for s in "${sets[@]}"; do
  IFS='|' read -r name _ _ _ <<<"$s"
  # Both sides in turn, ROUNDS times; the best of each (the machine may be loaded).
  pa=(); pc=(); pd=(); ku=(); kc=(); kd=()
  for _ in $(seq "$rounds"); do
    pin_out="$("$pin" <"$work/$name.model")"
    kane_out="$("$bin" "$name" "$work/fixtures/$name.json")"
    read -r _ a _ c _ d <<<"$(sed -n 1p <<<"$pin_out")"; pa+=("$a"); pc+=("$c"); pd+=("$d")
    read -r _ u _ f _ g <<<"$(sed -n 1p <<<"$kane_out")"; ku+=("$u"); kc+=("$f"); kd+=("$g")
  done
  pa="$(best "${pa[@]}")"; pc="$(best "${pc[@]}")"; pd="$(best "${pd[@]}")"
  ku="$(best "${ku[@]}")"; kc="$(best "${kc[@]}")"; kd="$(best "${kd[@]}")"
  rows=("u' and contact forces: contact_forces/constraintDynamics|$kc|$pc" \
    "u' alone: u_dot/constraintDynamics|$ku|$pc" "u' alone: u_dot/aba (no contacts)|$ku|$pa")
  # The derivatives where the module has them (a NaN time otherwise).
  [ "$kd" = nan ] || rows+=("derivatives: manifold_derivatives/constraintDynamics+computeConstraintDynamicsDerivatives|$kd|$pd")
  for row in "${rows[@]}"; do
    IFS='|' read -r f k p <<<"$row"
    printf '%-24s %-56s %9s %13s %8.2f\n' "$name" "$f" "$k" "$p" "$(echo "$p / $k" | bc -l)"
  done
  errors+="  $name: kane $(sed -n 2p <<<"$kane_out"); Pinocchio $(sed -n 2p <<<"$pin_out")"$'\n'
  errors+="    ($(sed -n 3p <<<"$kane_out" | sed 's/^title //'))"$'\n'
done
echo "load after: $(uptime)"
echo
echo "worst relative error over the states against the dense KKT solve (ddq: u' in Pinocchio's order):"
printf '%s' "$errors"
