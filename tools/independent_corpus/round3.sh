#!/bin/bash
# Round 3: manual cases (run from $R). Each prints rc; see report for expected results.
S=${SNELL:-$(cd "$(dirname "$0")/../.." && pwd)/target/release/snell}; R=${SNELL_INDEP:-/tmp/snell-indep}; V=$R/cases/toml/valid.toml; O=$R/out/r3; mkdir -p $O
mkdir -p $O/isdir.png; $S render $V -o $O/isdir.png --quiet; echo "out_is_dir rc=$?"
$S render $V -o $V/out.png --quiet; echo "out_parent_is_file rc=$?"
$S render $V -o $O/out.png --checkpoint $O/ckdir --quiet; echo "checkpoint_no_ext rc=$? (accepted: writes an EXR part named ckdir)"
mkdir -p $O/ckd.exr; $S render $V -o $O/out2.png --checkpoint $O/ckd.exr --quiet; echo "checkpoint_is_dir rc=$?"
echo SENT > $O/sig.png; $S render $V -o $O/sig.png --spp 100000000 --sampler independent --threads 1 --quiet --pass-samples 1000000 & P=$!; sleep 2; kill -TERM $P; wait $P; echo "SIGTERM rc=$?"
echo SENT > $O/sig2.png; $S render $V -o $O/sig2.png --spp 100000000 --sampler independent --threads 1 --quiet --pass-samples 10000000 & P=$!; sleep 2; kill -INT $P; sleep 0.3; kill -INT $P; wait $P; echo "SIGINT x2 rc=$?"
echo SENT > $O/sig3.png; $S render $V -o $O/sig3.png --spp 100000000 --sampler independent --threads 1 --quiet --pass-samples 10000000 & P=$!; sleep 2; kill -KILL $P; wait $P; echo "SIGKILL rc=$? leftover:"; ls -a $O | grep snell
for wh in "4096 4096" "16384 16384"; do set -- $wh; ( ulimit -v 8000000; /usr/bin/time -f "MAXRSS=%MkB" $S render cases/r3/empty_scene.toml --width $1 --height $2 -o $O/big_$1.png --threads 1 --quiet 2>&1 | grep -v '^ ' | head -2 ); done
for r in 1000 3000; do ( ulimit -v 8000000; /usr/bin/time -f "MAXRSS=%MkB" $S render cases/r3/tent_$r.xml -o $O/tent_$r.png --threads 1 --quiet ); echo "tent radius $r rc=$?"; done
$S render cases/r3/obj_plugin_ply_file.xml -o $O/o.png --quiet; echo "obj plugin reading a PLY file rc=$?"
$S render cases/r3/toml_obj_type_ply_file.toml -o $O/o2.png --quiet; echo "toml type=obj reading a PLY file rc=$?"
