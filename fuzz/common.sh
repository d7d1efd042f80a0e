# shellcheck shell=bash disable=SC2034 # sourced: run.sh and ci.sh use these
# What run.sh and ci.sh share (sourced, not run): the compiler, the build, the seeds and the
# libFuzzer options.

# cargo-fuzz passes unstable flags: the nightly compiler if there is one, else the default
# one allowed them (RUSTC_BOOTSTRAP=1 set beforehand picks the default one)
if [ -z "${RUSTC_BOOTSTRAP:-}" ] && rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
    toolchain=(+nightly)
else
    toolchain=()
    export RUSTC_BOOTSTRAP=1
fi

# no sanitizer (Rust is memory-safe: a panic, an abort, a hang or runaway memory need none to
# be seen), debug assertions and overflow checks on (-a), optimised
build=(-s none -a)

# -timeout: an input that takes longer than 10 s is a hang; -rss_limit_mb: one that takes
# more than 4 GiB is a failure to bound memory; -max_len: inputs of at most 16 KiB (enough
# for every seed; a larger input makes each execution slower); -reload=0: one process, so
# no other writes to the corpus folder, which libFuzzer would otherwise list every second
libfuzzer_options=(-timeout=10 -rss_limit_mb=4096 -max_len=16384 -reload=0 -print_final_stats=1)

# The folders TARGET starts from (relative to fuzz/): its seeds, and the malformed files of
# tests/corpus/ that it reads (an image there has no first byte to pick its format, so the
# image target has only its seeds).
seed_dirs() {
    case "$1" in
    toml_scene) echo "seeds/toml_scene ../tests/corpus/toml" ;;
    mitsuba_xml) echo "seeds/mitsuba_xml ../tests/corpus/xml ../tests/corpus/obj ../tests/corpus/ply ../tests/corpus/image" ;;
    obj_mesh) echo "seeds/obj_mesh ../tests/corpus/obj" ;;
    ply_mesh) echo "seeds/ply_mesh ../tests/corpus/ply" ;;
    *) echo "seeds/$1" ;;
    esac
}
