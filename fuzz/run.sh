#!/usr/bin/env bash
# Runs the fuzz target TARGET for SECONDS seconds (0: no limit) with libFuzzer, one process:
#
#   fuzz/run.sh TARGET SECONDS [more libFuzzer options]
#   fuzz/run.sh ply_mesh 0 -runs=10000000     # ten million inputs, as README.md's table counts
#
# Built without a sanitizer (`-s none`: Rust is memory-safe, so what is looked for is a panic,
# an abort, a hang or unbounded memory, which need none) and with debug assertions and
# overflow checks (`-a`), optimised.
# TARGET is one of toml_scene, mitsuba_xml, obj_mesh, ply_mesh, image_texture. The inputs
# libFuzzer finds go to fuzz/corpus/TARGET (not committed), starting from the seeds in
# fuzz/seeds/TARGET; a crash is written to fuzz/artifacts/TARGET/. Needs cargo-fuzz
# (`cargo install cargo-fuzz`) and a nightly compiler, or the stable one with RUSTC_BOOTSTRAP=1
# (which this script sets when there is no nightly toolchain).
set -euo pipefail
cd "$(dirname "$0")"
if [ $# -lt 2 ]; then
    echo "usage: fuzz/run.sh TARGET SECONDS [libFuzzer options]" >&2
    exit 2
fi
target=$1
seconds=$2
shift 2
mkdir -p "corpus/$target"
if rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
    toolchain=(+nightly)
else
    toolchain=()
    export RUSTC_BOOTSTRAP=1
fi
# -timeout: an input that takes longer than 10 s is a hang; -rss_limit_mb: one that takes
# more than 4 GiB is a failure to bound memory
exec cargo "${toolchain[@]}" fuzz run -s none -a "$target" "corpus/$target" "seeds/$target" -- \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -max_len=16384 -print_final_stats=1 "$@"
