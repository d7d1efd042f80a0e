#!/usr/bin/env bash
# Runs the fuzz target TARGET for SECONDS seconds (0: no limit) with libFuzzer, one process:
#
#   fuzz/run.sh TARGET SECONDS [more libFuzzer options]
#   fuzz/run.sh ply_mesh 0 -runs=10000000     # ten million inputs, as fuzz/README.md counts
#
# TARGET is one of toml_scene, mitsuba_xml, obj_mesh, ply_mesh, image_texture. The inputs
# libFuzzer finds go to fuzz/corpus/TARGET (not committed), starting from the seeds in
# fuzz/seeds/TARGET and the malformed files of tests/corpus/; a failing input is written to
# fuzz/artifacts/TARGET/. The build, the compiler and the options are in common.sh. Needs
# cargo-fuzz (`cargo install cargo-fuzz --locked`).
set -euo pipefail
cd "$(dirname "$0")"
if [ $# -lt 2 ]; then
    echo "usage: fuzz/run.sh TARGET SECONDS [libFuzzer options]" >&2
    exit 2
fi
target=$1
seconds=$2
shift 2
source ./common.sh
mkdir -p "corpus/$target"
# shellcheck disable=SC2046 # seed_dirs gives several folders
exec cargo "${toolchain[@]}" fuzz run "${build[@]}" "$target" "corpus/$target" $(seed_dirs "$target") -- \
    -max_total_time="$seconds" "${libfuzzer_options[@]}" "$@"
