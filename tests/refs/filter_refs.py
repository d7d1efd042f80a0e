#!/usr/bin/env python3
"""References of the reconstruction-filter scenes of this folder (the Cornell box at 128x128
with a `tent` and a `gaussian` rfilter), rendered by Mitsuba 3.9.1 `scalar_rgb`
(pip install mitsuba==3.9.1):

    python3 tests/refs/filter_refs.py tests/refs/cbox_tent.xml tests/refs/cbox_gaussian.xml

writes, beside each scene, `<scene>.exr` (4096 spp, seed 0) and `<scene>.json` with
`mitsuba_64spp_relmse`: the mean over seeds 1..4 of the relative MSE of Mitsuba's own 64 spp
image against that reference, mean over pixels and channels of (a - r)^2 / (r^2 + 0.01) as
snell's `film::compare` computes it. tests/cameras.rs's filter test reads both.
"""
import json
import os
import sys

import mitsuba as mi
import numpy as np


def relmse(a, r):
    return float(np.mean((a - r) ** 2 / (r * r + 0.01)))


def main():
    mi.set_variant("scalar_rgb")
    for scene_path in sys.argv[1:]:
        scene = mi.load_file(scene_path)
        ref = np.array(mi.render(scene, spp=4096, seed=0), dtype=np.float64)[:, :, :3]
        base = os.path.splitext(scene_path)[0]
        mi.util.write_bitmap(base + ".exr", mi.TensorXf(ref.astype(np.float32)))
        figures = [
            relmse(np.array(mi.render(scene, spp=64, seed=s), dtype=np.float64)[:, :, :3], ref)
            for s in range(1, 5)
        ]
        out = {
            "scene": os.path.basename(scene_path),
            "renderer": "Mitsuba 3.9.1 scalar_rgb",
            "spp": 4096,
            "mitsuba_64spp_relmse": sum(figures) / len(figures),
            "mitsuba_64spp_relmse_per_seed": figures,
            "mean": ref.reshape(-1, 3).mean(axis=0).tolist(),
        }
        with open(base + ".json", "w") as f:
            json.dump(out, f, indent=1)
        print(out)


if __name__ == "__main__":
    main()
