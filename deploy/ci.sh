#!/usr/bin/env bash
# What CI runs of deploy/ (after `cargo test --release`, so the release binary exists): a small
# frame (the Cornell box of ../shared at 64x64, 10 spp) rendered as shards by GNU parallel, by
# an Open Job Description job run with `openjd run`, and by the Kubernetes manifests' pod
# commands (deploy/kubernetes/run_locally.py), each merged and compared byte for byte (cmp)
# with the one-machine render of the same scene, seed and spp; and a merge with a part missing,
# which must fail. The manifests are checked against Kubernetes' schema where
# kubernetes-validate is installed. GNU parallel is installed with apt-get if missing
# (required); openjd-cli and PyYAML with pip (a step that needs one is skipped with a message
# if pip cannot install it). Slurm is not run here: deploy/RUN-LOG.md has its run.
#
#   bash deploy/ci.sh            # SNELL=path/to/snell to use another binary
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
snell=$(realpath "${SNELL:-target/release/snell}")
scene=$(realpath ../shared/scenes/mitsuba/cbox.xml)
# 10 spp in 4 shards: ranges of 2, 3, 2 and 3 samples, so uneven splits are covered too.
opts=(--width 64 --height 64 --spp 10 --seed 5)
shards=4
work=$(mktemp -d -t snell-deploy-ci.XXXXXX)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
start=$SECONDS

check() { # NAME FILE REFERENCE: byte-identical?
    if cmp "$2" "$3"; then
        echo "deploy: ok: $1 ($(basename "$2") byte-identical to the one-machine render)"
        passed=$((passed + 1))
    else
        echo "deploy: FAILED: $1 ($2 differs from $3)"
        failed=$((failed + 1))
    fi
}
fail() {
    echo "deploy: FAILED: $1"
    failed=$((failed + 1))
}

[[ -x $snell ]] || { echo "deploy/ci.sh: no $snell (cargo build --release first)" >&2; exit 1; }
if ! command -v parallel >/dev/null; then
    echo "deploy: installing GNU parallel (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -qq parallel >/dev/null 2>&1 ||
        { apt-get update -qq >/dev/null && apt-get install -y -qq parallel >/dev/null; }
fi
# GNU parallel asks once that its citation notice be acknowledged; --will-cite does that here.
mkdir -p "$HOME/.parallel" && touch "$HOME/.parallel/will-cite"
# Where pip puts the commands of the packages it installs (pyenv's shims may lag behind).
PATH=$PATH:$(python3 -c 'import sysconfig; print(sysconfig.get_path("scripts"))')
# The Python tools, all missing ones in one pip run; each step below checks for its own.
# kubernetes-validate is used where it is installed but not installed here: its 17,000 schema
# files take two minutes to install (deploy/README.md says how to run it).
missing=()
command -v openjd >/dev/null || missing+=(openjd-cli)
python3 -c "import yaml" 2>/dev/null || missing+=(pyyaml)
if [[ ${#missing[@]} -gt 0 ]]; then
    echo "deploy: installing ${missing[*]} (pip)"
    python3 -m pip install -q --disable-pip-version-check "${missing[@]}" >"$work/pip.log" 2>&1 || {
        echo "deploy: pip could not install ${missing[*]}:"
        tail -n 3 "$work/pip.log"
    }
    hash -r
fi

# The one-machine render, on all cores: the reference every merge must equal.
"$snell" render "$scene" "${opts[@]}" -o "$work/one.exr" --quiet
"$snell" render "$scene" "${opts[@]}" -o "$work/one.png" --quiet

# 1. GNU parallel on this machine; EXR and PNG outputs.
SNELL=$snell deploy/parallel/render.sh -j 2 "$scene" "$shards" "$work/parallel.exr" "${opts[@]}"
check "GNU parallel, $shards shards, EXR" "$work/parallel.exr" "$work/one.exr"
SNELL=$snell deploy/parallel/render.sh -j 2 "$scene" "$shards" "$work/parallel.png" "${opts[@]}"
check "GNU parallel, $shards shards, PNG" "$work/parallel.png" "$work/one.png"
# A farm that lost a part must get an error, not an image: merge all parts but the last.
SNELL=$snell deploy/parallel/render.sh -j 2 --keep-parts --parts "$work/kept" "$scene" "$shards" \
    "$work/kept.exr" "${opts[@]}" >/dev/null
all_but_last=()
for ((k = 0; k < shards - 1; k++)); do all_but_last+=("$work/kept/part_$k.exr"); done
if "$snell" merge "${all_but_last[@]}" -o "$work/incomplete.exr" 2>"$work/incomplete.log"; then
    fail "snell merge of $((shards - 1)) of $shards parts succeeded"
elif [[ -e $work/incomplete.exr ]]; then
    fail "snell merge of $((shards - 1)) of $shards parts failed but wrote $work/incomplete.exr"
else
    echo "deploy: ok: a merge of $((shards - 1)) of $shards parts is refused: $(head -n 1 "$work/incomplete.log")"
    passed=$((passed + 1))
fi

# 2. Open Job Description, all steps in one local session.
if command -v openjd >/dev/null; then
    openjd check deploy/openjd/snell-frame.yaml
    if openjd run deploy/openjd/snell-frame.yaml --run-dependencies --step Merge \
        -p Scene="$scene" -p Shards="$shards" -p OutDir="$work/openjd-parts" \
        -p Output="$work/openjd.exr" -p Snell="$snell" -p RenderArgs="${opts[*]}" \
        >"$work/openjd.log" 2>&1; then
        grep -E "merged|Session ended|Chunks run" "$work/openjd.log" | sed 's/^/  /'
        check "openjd run, $shards shards" "$work/openjd.exr" "$work/one.exr"
    else
        tail -n 30 "$work/openjd.log"
        fail "openjd run"
    fi
else
    echo "deploy: skipped: Open Job Description (no openjd-cli)"
fi

# 3. Kubernetes: the schema, then the pods' own commands run here.
if command -v kubernetes-validate >/dev/null; then
    if kubernetes-validate --strict deploy/kubernetes/*.yaml; then
        echo "deploy: ok: Kubernetes manifests valid (kubernetes-validate --strict)"
        passed=$((passed + 1))
    else
        fail "kubernetes-validate"
    fi
else
    echo "deploy: skipped: the Kubernetes schema check (pip install kubernetes-validate to run it)"
fi
if python3 -c "import yaml" 2>/dev/null; then
    if python3 deploy/kubernetes/run_locally.py --snell "$snell" --scene "$scene" \
        --shards "$shards" --render-args "${opts[*]}" --frame "$work/k8s" \
        --output "$work/kubernetes.exr" >"$work/k8s.log" 2>&1; then
        grep "^job" "$work/k8s.log" | sed 's/^/  /'
        check "Kubernetes Indexed Job's pods, $shards shards" "$work/kubernetes.exr" "$work/one.exr"
    else
        cat "$work/k8s.log"
        fail "Kubernetes pods run locally"
    fi
else
    echo "deploy: skipped: the Kubernetes pods (no PyYAML)"
fi

echo "deploy/ci.sh: $((SECONDS - start)) s"
echo "deploy: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
