#!/usr/bin/env bash
# Release compile time of each committed generated module, alone (BENCHMARKS.md,
# "Module compile times (release)").
#
# For each module in zoo/src/ and robots/src/, a throwaway crate under
# target/module-compile/<name>/ (never in the source tree) holds the module as `pub mod m` in a
# `#![no_std]` lib (included by `#[path]`), with the dependencies the module needs: libm, and
# kane-runtime (default-features = false) for the `kane_runtime::Model` impl. The dependencies
# are built once (one shared target dir); then `touch src/lib.rs && cargo build --release` is
# timed, best of $RUNS, so only the module's own compile counts. Plain release profile
# (opt-level 3, no target-cpu). Last rows: the kane-runtime crate alone and the whole kane-zoo
# crate (its 16 models together), no_std, each rebuilt after `cargo clean -p`.
#
# Usage: nice bash bench/module_compile.sh [MODULE..]   (RUNS=2, CARGO_BUILD_JOBS=1 by default)
# With module names, only those modules are timed (and not the whole crates).
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
WORK="$ROOT/target/module-compile"
RUNS=${RUNS:-2}
export CARGO_BUILD_JOBS=${CARGO_BUILD_JOBS:-1}
export CARGO_TARGET_DIR="$WORK/target"
mkdir -p "$WORK"

now() { date +%s.%N; }

# make_crate NAME: the throwaway crate's directory, with an empty lib.
make_crate() {
    local dir="$WORK/$1"
    mkdir -p "$dir/src"
    cat >"$dir/Cargo.toml" <<EOF
[package]
name = "module-compile-${1//_/-}"
version = "0.0.0"
edition = "2024"
publish = false

[workspace]

[dependencies]
libm = "0.2"
kane-runtime = { path = "$ROOT/kane-runtime", default-features = false }
kane-zoo = { path = "$ROOT/zoo", optional = true }

[features]
zoo = ["dep:kane-zoo"]
EOF
    # The workspace's lock file: the same libm, and no index lookup.
    cp "$ROOT/Cargo.lock" "$dir/Cargo.lock"
    printf '#![no_std]\n' >"$dir/src/lib.rs"
    echo "$dir"
}

# build DIR [FLAGS..]: cargo build --release, quiet unless it fails.
build() {
    local log dir=$1
    shift
    if ! log=$(cd "$dir" && cargo build --release --quiet "$@" 2>&1); then
        echo "$log" >&2
        return 1
    fi
}

# timed DIR: best of $RUNS of `touch src/lib.rs && cargo build --release`, seconds.
timed() {
    local best="" t0 t1 s
    for _ in $(seq "$RUNS"); do
        touch "$1/src/lib.rs"
        t0=$(now)
        build "$1"
        t1=$(now)
        s=$(echo "$t1 - $t0" | bc -l)
        if [[ -z $best ]] || (($(echo "$s < $best" | bc -l))); then best=$s; fi
    done
    printf '%.1f' "$best"
}

# Dependencies once.
deps=$(make_crate deps)
build "$deps"

modules=()
for f in "$ROOT"/zoo/src/models/*.rs "$ROOT"/robots/src/*.rs; do
    case "$(basename "$f")" in mod.rs | lib.rs) continue ;; esac
    if (($# > 0)) && [[ ! " $* " == *" $(basename "$f" .rs) "* ]]; then continue; fi
    modules+=("$f")
done

printf '| module | crate | lines | KiB | release compile (s) |\n'
printf '|---|---|---:|---:|---:|\n'
for f in "${modules[@]}"; do
    name=$(basename "$f" .rs)
    case "$f" in */zoo/*) crate=kane-zoo ;; */robots/*) crate=kane-robots ;; esac
    dir=$(make_crate "$name")
    printf '#![no_std]\n#[rustfmt::skip]\n#[path = "%s"]\npub mod m;\n' "$f" >"$dir/src/lib.rs"
    lines=$(wc -l <"$f")
    bytes=$(wc -c <"$f")
    kib=$(echo "$bytes / 1024" | bc -l)
    secs=$(timed "$dir")
    printf '| `%s` | %s | %d | %.0f | %s |\n' "$name" "$crate" "$lines" "$kib" "$secs"
done

# A whole crate, no_std, as a dependent compiles it: kane-runtime alone (what a controller
# links), then kane-zoo (all its models).
whole() {
    local package=$1 src=$2 best="" t0 t1 s
    shift 2
    for _ in $(seq "$RUNS"); do
        (cd "$deps" && cargo clean --release --quiet -p "$package")
        t0=$(now)
        build "$deps" "$@"
        t1=$(now)
        s=$(echo "$t1 - $t0" | bc -l)
        if [[ -z $best ]] || (($(echo "$s < $best" | bc -l))); then best=$s; fi
    done
    lines=$(find "$src" -name '*.rs' -exec cat {} + | wc -l)
    bytes=$(find "$src" -name '*.rs' -exec cat {} + | wc -c)
    printf '| *whole crate, no_std* | %s | %d | %.0f | %.1f |\n' "$package" "$lines" "$(echo "$bytes / 1024" | bc -l)" "$best"
}
if (($# > 0)); then exit 0; fi
whole kane-runtime "$ROOT/kane-runtime/src"
whole kane-zoo "$ROOT/zoo/src" --features zoo
