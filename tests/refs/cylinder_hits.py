"""Mitsuba 3.9.1's `cylinder` hit by rays: writes tests/refs/cylinder_hits.txt, which
tests/instancing.rs reads (`cylinder_hits_equal_mitsubas`).

One line per ray that hits: origin (3), direction (3), t, point (3), normal (3), uv (2),
dp_du (3), dp_dv (3). The cylinder: p0 = (0.2, -0.1, 0.3), p1 = (-0.4, 0.9, 1.1), radius 0.35,
to_world = translate(0.5, 0.2, -0.3) rotate(axis (0.3, 1, 0.2) normalised, 40 degrees)
scale(1.7). Run: python3 tests/refs/cylinder_hits.py
"""
import os
import random

import drjit as dr
import mitsuba as mi

mi.set_variant("scalar_rgb")
T = mi.ScalarTransform4f
axis = dr.normalize(mi.ScalarVector3f(0.3, 1.0, 0.2))
to_world = T().translate([0.5, 0.2, -0.3]) @ T().rotate(axis, 40) @ T().scale(1.7)
scene = mi.load_dict({"type": "scene", "c": {"type": "cylinder", "p0": [0.2, -0.1, 0.3],
                                            "p1": [-0.4, 0.9, 1.1], "radius": 0.35,
                                            "to_world": to_world}})
random.seed(3)
lines = []
while len(lines) < 64:
    o = mi.Point3f(*(random.uniform(-3, 3) for _ in range(3)))
    # aimed near the cylinder, some from inside it
    if random.random() < 0.2:
        o = mi.Point3f(0.45, 1.1, 0.55)
    target = mi.Point3f(0.3 + random.uniform(-0.8, 0.8), 0.9 + random.uniform(-0.8, 0.8),
                        0.8 + random.uniform(-0.8, 0.8))
    d = dr.normalize(target - o)
    si = scene.ray_intersect(mi.Ray3f(o, d))
    if not si.is_valid():
        continue
    values = [*o, *d, si.t, *si.p, *si.n, *si.uv, *si.dp_du, *si.dp_dv]
    lines.append(" ".join(f"{float(v):.9g}" for v in values))
here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "cylinder_hits.txt"), "w") as f:
    f.write("\n".join(lines) + "\n")
