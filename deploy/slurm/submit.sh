#!/usr/bin/env bash
# Submit one frame as a Slurm job array of N shards and a merge job that runs after all of
# them succeeded:
#
#   deploy/slurm/submit.sh [--wait] SCENE N OUTPUT [snell render options...]
#
# e.g.  deploy/slurm/submit.sh --wait scenes/bench/dragon_area.xml 8 /shared/dragon.png --spp 1024
#
# The parts go to OUT_DIR (default: OUTPUT's folder/OUTPUT's name.parts/), which every node
# must see. SNELL names the binary (default: snell on PATH); extra sbatch options for both jobs
# go in SBATCH_ARGS (e.g. "--partition=render --time=02:00:00"). It prints the two job ids;
# with --wait it waits for the merge job and exits with its status.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

wait_merge=()
if [[ ${1:-} == --wait ]]; then
    wait_merge=(--wait)
    shift
fi
if [[ $# -lt 3 ]]; then
    echo "usage: $0 [--wait] SCENE N OUTPUT [snell render options...]" >&2
    exit 2
fi
scene=$(realpath "$1")
shards=$2
output=$(realpath -m "$3")
shift 3
if ! [[ $shards =~ ^[1-9][0-9]*$ ]]; then
    echo "submit.sh: N must be a positive integer, not '$shards'" >&2
    exit 2
fi
out_dir=$(realpath -m "${OUT_DIR:-${output%.*}.parts}")
mkdir -p "$out_dir"
snell=${SNELL:-$(command -v snell || true)}
if [[ -z $snell ]]; then
    echo "submit.sh: no snell on PATH; set SNELL=/path/to/snell" >&2
    exit 2
fi
snell=$(realpath "$snell")

# The job's settings travel in the environment of both jobs (plus the submitting shell's).
export SCENE=$scene SHARDS=$shards OUT_DIR=$out_dir OUTPUT=$output SNELL=$snell
export SNELL_ARGS="$*"
# SBATCH_ARGS is split into words on purpose.
# shellcheck disable=SC2086
array_id=$(sbatch --parsable ${SBATCH_ARGS:-} --array="0-$((shards - 1))" --export=ALL \
    --chdir="$out_dir" "$here/shard.sbatch")
array_id=${array_id%%;*}
echo "shard array job: $array_id (tasks 0-$((shards - 1)), parts in $out_dir)"
# shellcheck disable=SC2086
merge_id=$(sbatch --parsable ${SBATCH_ARGS:-} --dependency="afterok:$array_id" \
    --kill-on-invalid-dep=yes --export=ALL --chdir="$out_dir" "$here/merge.sbatch")
merge_id=${merge_id%%;*}
echo "merge job: $merge_id (afterok:$array_id) -> $output"
if [[ ${#wait_merge[@]} -gt 0 ]]; then
    # sbatch --wait on an already submitted job is not possible; poll its state instead.
    while :; do
        state=$(scontrol show job "$merge_id" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
        case $state in
            COMPLETED) echo "merge job $merge_id: COMPLETED"; exit 0 ;;
            FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | DEADLINE)
                echo "merge job $merge_id: $state (see $out_dir/snell-*.out)" >&2
                exit 1 ;;
            "") echo "merge job $merge_id: no longer known to slurmctld" >&2; exit 1 ;;
        esac
        sleep 1
    done
fi
