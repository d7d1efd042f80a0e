#!/usr/bin/env python3
"""Render a Mitsuba 3 scene with Mitsuba itself and time it, for `snell bench render --mitsuba`.

Usage: mitsuba_render.py SCENE.xml SPP THREADS OUT.exr [VARIANT [REPEATS]]
Prints one JSON line: {"variant", "seconds", "samples_per_s", "width", "height", "spp"}.
The first render (JIT compilation, loading) is not timed; of the REPEATS (default 1) after it,
each with its own seed, the median time is reported, as `snell bench render` does for Snell.
Install: pip install mitsuba==3.9.1; the LLVM variants need Debian's libllvm19.
"""
import json
import os
import sys
import time

os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")

import drjit as dr  # noqa: E402
import mitsuba as mi  # noqa: E402


def main():
    scene_path, spp, threads, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    variant = sys.argv[5] if len(sys.argv) > 5 else "llvm_ad_rgb"
    repeats = max(1, int(sys.argv[6])) if len(sys.argv) > 6 else 1
    mi.set_variant(variant)
    dr.set_thread_count(threads)
    scene = mi.load_file(scene_path)
    img = mi.render(scene, spp=spp, seed=0)
    dr.eval(img)
    dr.sync_thread()
    times = []
    for seed in range(1, repeats + 1):
        start = time.perf_counter()
        img = mi.render(scene, spp=spp, seed=seed)
        dr.eval(img)
        dr.sync_thread()
        times.append(time.perf_counter() - start)
    seconds = sorted(times)[len(times) // 2]
    mi.util.write_bitmap(out, img)
    w, h = scene.sensors()[0].film().crop_size()
    print(json.dumps({
        "variant": variant, "seconds": seconds, "samples_per_s": w * h * spp / seconds,
        "width": int(w), "height": int(h), "spp": spp,
    }))


if __name__ == "__main__":
    main()
