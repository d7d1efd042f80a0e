#!/usr/bin/env python3
"""Renders the reference images of this folder with Mitsuba 3.9.1 (pip install mitsuba==3.9.1),
in its scalar_rgb variant (no LLVM needed), at a high sample count:

    python3 tests/refs/render_reference.py tests/refs/roughconductor.xml 4096

writes tests/refs/roughconductor.exr beside the scene.
"""
import os
import sys

import mitsuba as mi


def main():
    scene_path, spp = sys.argv[1], int(sys.argv[2])
    mi.set_variant("scalar_rgb")
    scene = mi.load_file(scene_path)
    img = mi.render(scene, spp=spp, seed=0)
    out = os.path.splitext(scene_path)[0] + ".exr"
    mi.util.write_bitmap(out, img)
    print(out)


if __name__ == "__main__":
    main()
