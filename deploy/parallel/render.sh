#!/usr/bin/env bash
# One frame as N shards run by GNU parallel, on this machine or over ssh hosts, then merged:
#
#   deploy/parallel/render.sh [options] SCENE N OUTPUT [snell render options...]
#
# Options (before SCENE):
#   -j JOBS        shards at once on each host (default: this machine's cores / --threads)
#   -t THREADS     snell render --threads of each shard (default 1)
#   -S SSHLOGIN    run the shards on this host (GNU parallel's --sshlogin: "host", "user@host",
#                  "4/host" for 4 at once there, ":" for this machine); repeatable
#   --ship DIR     copy DIR (which holds the scene, its meshes and textures) and the snell
#                  binary to every ssh host, run there in a temporary folder, bring the parts
#                  back and clean up; without it, every host must see SCENE, the parts folder
#                  and snell at the same paths (a shared file system)
#   --parts DIR    where the parts go (default: OUTPUT without its extension, plus .parts)
#   --keep-parts   leave the parts after the merge (default: removed once merged)
#
# e.g. (one machine)   deploy/parallel/render.sh scenes/bench/dragon_area.xml 8 dragon.png --spp 256
#      (two hosts)     deploy/parallel/render.sh -S 8/render1 -S 8/render2 --ship scenes \
#                          scenes/bench/dragon_area.xml 64 dragon.png --spp 4096
#
# SNELL names the binary (default: target/release/snell of this repository if built, else
# snell on PATH). A failed shard stops the others (--halt now,fail=1) and nothing is merged.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)

usage() {
    sed -n '2,23p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
}

threads=1
jobs=
ship=
parts=
keep_parts=0
sshlogins=()
while [[ $# -gt 0 ]]; do
    case $1 in
        -j) jobs=$2; shift 2 ;;
        -t) threads=$2; shift 2 ;;
        -S) sshlogins+=(--sshlogin "$2"); shift 2 ;;
        --ship) ship=$(realpath "$2"); shift 2 ;;
        --parts) parts=$2; shift 2 ;;
        --keep-parts) keep_parts=1; shift ;;
        -h | --help) usage ;;
        -*) echo "render.sh: unknown option $1 (options come before SCENE)" >&2; usage ;;
        *) break ;;
    esac
done
[[ $# -ge 3 ]] || usage
scene=$(realpath "$1")
shards=$2
output=$(realpath -m "$3")
shift 3
if ! [[ $shards =~ ^[1-9][0-9]*$ ]]; then
    echo "render.sh: N must be a positive integer, not '$shards'" >&2
    exit 2
fi
command -v parallel >/dev/null || { echo "render.sh: needs GNU parallel (apt-get install parallel)" >&2; exit 2; }
snell=${SNELL:-}
if [[ -z $snell ]]; then
    if [[ -x $repo/target/release/snell ]]; then snell=$repo/target/release/snell; else snell=$(command -v snell || true); fi
fi
[[ -n $snell && -x $snell ]] || { echo "render.sh: no snell binary; build it or set SNELL" >&2; exit 2; }
snell=$(realpath "$snell")
[[ -n $jobs ]] || jobs=$(($(nproc) / threads > 0 ? $(nproc) / threads : 1))
parts=$(realpath -m "${parts:-${output%.*}.parts}")
mkdir -p "$parts"

part_names=()
for ((k = 0; k < shards; k++)); do part_names+=("$parts/part_$k.exr"); done
rm -f "${part_names[@]}"

# The render options are passed through as words, each quoted for the remote shell by parallel.
render_opts=("$@")
if [[ -n $ship ]]; then
    [[ ${#sshlogins[@]} -gt 0 ]] || { echo "render.sh: --ship needs -S hosts" >&2; exit 2; }
    case $scene in
        "$ship"/*) ;;
        *) echo "render.sh: the scene $scene is not inside --ship $ship" >&2; exit 2 ;;
    esac
    # DIR and snell as parallel basefiles, each one rsync (recursive) per host: "PARENT/./NAME"
    # lands at NAME in this run's folder on the host (one for all its jobs, since basefiles go
    # there once); the parts come back with --return "PARTS/./part_K.exr"; the folder is
    # removed at the end, on every host.
    remote_dir=.snell-render-$(hostname -s)-$$
    trap 'parallel --nonall "${sshlogins[@]}" rm -rf "$remote_dir" || true' EXIT
    transfer=(--workdir "$remote_dir" --cleanup
        --basefile "$(dirname "$snell")/./$(basename "$snell")"
        --basefile "$(dirname "$ship")/./$(basename "$ship")"
        --return "$parts/./part_{}.exr")
    remote_scene=$(basename "$ship")/${scene#"$ship"/}
    parallel -q --halt now,fail=1 -j "$jobs" "${sshlogins[@]}" "${transfer[@]}" \
        ./"$(basename "$snell")" render "$remote_scene" --shard "{}/$shards" -o "part_{}.exr" \
        --threads "$threads" --quiet "${render_opts[@]}" ::: "${!part_names[@]}"
else
    parallel -q --halt now,fail=1 -j "$jobs" "${sshlogins[@]}" \
        "$snell" render "$scene" --shard "{}/$shards" -o "$parts/part_{}.exr" \
        --threads "$threads" --quiet "${render_opts[@]}" ::: "${!part_names[@]}"
fi

"$snell" merge "${part_names[@]}" -o "$output"
if [[ $keep_parts -eq 0 ]]; then
    rm -f "${part_names[@]}"
    rmdir "$parts" 2>/dev/null || true
fi
echo "render.sh: $shards shards of $scene merged into $output"
