#!/usr/bin/env bash
# One shard of a frame per array task: task K of an array 0..N-1 renders samples K/N of every
# pixel into $OUT_DIR/part_K.exr. Submitted by submit.sh, which passes SCENE, SHARDS, OUT_DIR,
# SNELL and SNELL_ARGS in the environment (sbatch --export); by hand:
#
#   SCENE=scene.xml SHARDS=8 OUT_DIR=/shared/job1 sbatch --array=0-7 --export=ALL shard.sbatch
#
# OUT_DIR must be on a file system every node sees (NFS, Lustre, ...).
#SBATCH --job-name=snell-shard
#SBATCH --cpus-per-task=1
#SBATCH --output=snell-shard-%A_%a.out
set -euo pipefail

: "${SCENE:?SCENE: the scene file}"
: "${OUT_DIR:?OUT_DIR: the folder of the parts, shared by all nodes}"
SHARDS=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?SHARDS: the number of shards}}
K=${SLURM_ARRAY_TASK_ID:?run as an array task: sbatch --array=0-$((SHARDS - 1))}
SNELL=${SNELL:-snell}

# SNELL_ARGS (e.g. "--spp 1024 --seed 3") is split into words on purpose.
# shellcheck disable=SC2086
exec "$SNELL" render "$SCENE" --shard "$K/$SHARDS" -o "$OUT_DIR/part_$K.exr" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet ${SNELL_ARGS:-}
