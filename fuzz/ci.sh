#!/usr/bin/env bash
# What CI runs of the fuzz targets (issue #19): each target for a short time from its seeds,
# failing on any crash, panic, hang (-timeout) or runaway memory (-rss_limit_mb):
#
#   fuzz/ci.sh [SECONDS per target, default 20]
#
# From nothing it needs some 6 to 7 minutes on 2 idle cores (install, build, 5 x 22 s of
# runs; the figures are in README.md, "In CI"), about 2 with cargo-fuzz and fuzz/target/ kept.
# Installs cargo-fuzz when it is missing, and builds with the default (stable) compiler and
# RUSTC_BOOTSTRAP=1, since cargo-fuzz passes unstable flags. The build is not run.sh's (see
# below) but has no sanitizer and has debug assertions too. The inputs found go to a scratch
# corpus that is thrown away; the seeds are not touched. A failing input is printed in
# base64, so that the CI log is enough to reproduce it (in fuzz/: `base64 -d > crash`, then
# `cargo fuzz run -s none -a TARGET crash`).
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-20}

# libfuzzer-sys compiles libFuzzer, which is C++
if ! command -v c++ >/dev/null 2>&1; then
    echo "fuzz/ci.sh: installing a C++ compiler (apt-get)"
    apt-get install -y -qq g++ >/dev/null 2>&1 ||
        { apt-get update -qq >/dev/null && apt-get install -y -qq g++ >/dev/null; }
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked
fi
# the compiler the rest of CI uses, allowed cargo-fuzz's unstable flags
export RUSTC_BOOTSTRAP=1
source ./common.sh
# the development profile at opt-level 1, without debug information: from nothing it builds
# in 5.6 minutes of processor time against 7.3 to 7.9 for the optimised build (1 or 16
# codegen units), and runs 28% slower (mitsuba_xml: 3,659 against 5,082 executions a second),
# which for a short run is the better trade; debug assertions and overflow checks are on in it
export CARGO_PROFILE_DEV_OPT_LEVEL=1 CARGO_PROFILE_DEV_DEBUG=0 CARGO_INCREMENTAL=0
build=(-s none --dev)

cargo fuzz build "${build[@]}"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failed=()
for target in $(cargo fuzz list); do
    mkdir -p "$scratch/corpus/$target" "$scratch/artifacts/$target"
    echo "fuzz/ci.sh: $target for $seconds s"
    # the options of run.sh; -artifact_prefix keeps a failing input out of the tree
    status=0
    # shellcheck disable=SC2046 # seed_dirs gives several folders
    cargo fuzz run "${build[@]}" "$target" \
        "$scratch/corpus/$target" $(seed_dirs "$target") -- \
        -max_total_time="$seconds" "${libfuzzer_options[@]}" \
        -artifact_prefix="$scratch/artifacts/$target/" \
        >"$scratch/$target.log" 2>&1 || status=$?
    grep -e '^stat::number_of_executed_units' -e '^stat::average_exec_per_sec' \
        "$scratch/$target.log" || true
    if [ "$status" -ne 0 ]; then
        failed+=("$target")
        tail -n 60 "$scratch/$target.log"
        for input in "$scratch/artifacts/$target"/*; do
            [ -f "$input" ] || continue
            echo "fuzz/ci.sh: $target failed on $(basename "$input"), base64:"
            base64 "$input"
        done
    fi
done
if [ ${#failed[@]} -gt 0 ]; then
    echo "fuzz/ci.sh: failing targets: ${failed[*]}" >&2
    exit 1
fi
echo "fuzz/ci.sh: every target ran $seconds s without a failure"
