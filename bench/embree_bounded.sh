#!/usr/bin/env bash
# Builds once (to /tmp, with Debian's libembree-dev, installed through apt if missing) and runs
# bench/embree_bounded.cpp: Embree 3 on rays that carry their own intervals, the files that
# `snell bench render --floor` writes.
#   bench/embree_bounded.sh MESH.ply RAYS.rays8 THREADS REPS QUALITY API...
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${EMBREE_BOUNDED_BIN:-/tmp/embree-bench/embree_bounded}
if [[ ! -e /usr/include/embree3/rtcore.h ]]; then
  (apt-get update -qq && apt-get install -y -qq libembree-dev g++) >/dev/null
fi
if [[ ! -x $bin || $here/embree_bounded.cpp -nt $bin ]]; then
  mkdir -p "$(dirname "$bin")"
  g++ -O3 -march=native -std=c++17 -o "$bin" "$here/embree_bounded.cpp" -lembree3 -lpthread
fi
exec "$bin" "$@"
