#!/usr/bin/env python3
"""Renders the particle tracer's reference (tests/ptracer.rs) with Mitsuba 3.9.1's `ptracer`
(pip install mitsuba==3.9.1), in its scalar_rgb variant:

    python3 tests/refs/ptracer_reference.py tests/refs/ptracer.xml 4096

writes tests/refs/ptracer.exr (seed 0, at the given spp) and tests/refs/ptracer.json: the
reference's channel means and Mitsuba's own relative MSE against it at 64 spp (seeds 1 to 4;
`mitsuba_64spp_relmse` is seed 1's), with Snell's definition of the relative MSE
(src/film/compare.rs: the mean over pixels and channels of (a - r)^2 / (r^2 + 0.01)).
"""
import json
import os
import sys

import mitsuba as mi


def values(image):
    """The image's channel values as a flat list (row by row, RGB)."""
    return [float(v) for v in mi.TensorXf(image).array]


def relative_mse(a, r):
    total = 0.0
    for x, y in zip(a, r):
        d = x - y
        total += d * d / (y * y + 0.01)
    return total / len(r)


def main():
    scene_path, spp = sys.argv[1], int(sys.argv[2])
    mi.set_variant("scalar_rgb")
    scene = mi.load_file(scene_path)
    reference = mi.render(scene, spp=spp, seed=0)
    base = os.path.splitext(scene_path)[0]
    mi.util.write_bitmap(base + ".exr", reference)
    ref = values(reference)
    per_seed = []
    for seed in (1, 2, 3, 4):
        img = values(mi.render(scene, spp=64, seed=seed))
        per_seed.append(relative_mse(img, ref))
    pixels = len(ref) // 3
    mean = [sum(ref[c::3]) / pixels for c in range(3)]
    info = {
        "scene": os.path.basename(scene_path),
        "renderer": "Mitsuba 3.9.1 scalar_rgb, ptracer",
        "spp": spp,
        "mitsuba_64spp_relmse": per_seed[0],
        "mitsuba_64spp_relmse_per_seed": per_seed,
        "mean": mean,
    }
    with open(base + ".json", "w") as f:
        json.dump(info, f, indent=1)
        f.write("\n")
    print(base + ".exr", info)


if __name__ == "__main__":
    main()
