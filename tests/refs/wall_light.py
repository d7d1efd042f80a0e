#!/usr/bin/env python3
"""Renders the reference of scenes/bench/wall_light.xml (a rectangle light close to the floor
and spheres, for measuring how rectangle lights are sampled: tests/light_sampling.rs) with
Mitsuba 3.9.1, which samples rectangles by area, at a high sample count:

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 python3 tests/refs/wall_light.py 4096

writes tests/refs/wall_light.exr.
"""
import os
import sys

import mitsuba as mi

here = os.path.dirname(os.path.abspath(__file__))


def main():
    spp = int(sys.argv[1]) if len(sys.argv) > 1 else 4096
    mi.set_variant("llvm_ad_rgb")
    scene = mi.load_file(os.path.join(here, "..", "..", "scenes", "bench", "wall_light.xml"))
    img = mi.render(scene, spp=spp, seed=0)
    out = os.path.join(here, "wall_light.exr")
    mi.util.write_bitmap(out, img)
    print(out)


if __name__ == "__main__":
    main()
