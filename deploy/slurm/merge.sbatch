#!/usr/bin/env bash
# The merge of a frame's parts, run once every shard task has succeeded (submit.sh submits it
# with --dependency=afterok:ARRAY_JOB_ID). snell merge refuses parts of another job, a missing
# or overlapping sample range and a truncated part, so a wrong set of parts fails this job
# instead of writing a wrong image.
#SBATCH --job-name=snell-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=snell-merge-%j.out
set -euo pipefail

: "${OUT_DIR:?OUT_DIR: the folder of the parts}"
: "${OUTPUT:?OUTPUT: the final image, .png or .exr}"
SHARDS=${SHARDS:?SHARDS: the number of shards}
SNELL=${SNELL:-snell}

parts=()
for ((k = 0; k < SHARDS; k++)); do
    parts+=("$OUT_DIR/part_$k.exr")
done
# MERGE_ARGS (e.g. "--variance var.exr") is split into words on purpose.
# shellcheck disable=SC2086
exec "$SNELL" merge "${parts[@]}" -o "$OUTPUT" ${MERGE_ARGS:-}
