"""Values of Mitsuba 3.9.1's `spot`, `directional` and `projector` emitters (scalar_rgb):
`sample_direction` from chosen points, for tests/lights.rs. Prints one Rust array row per
lookup: [px, py, pz, dx, dy, dz, dist, r, g, b] (the direction towards the light, the
distance to it, and the weight = what arrives: I falloff / r^2, or the irradiance).
Run from the repository's root: python3 tests/refs/light_values.py"""
import mitsuba as mi

mi.set_variant("scalar_rgb")
T = mi.ScalarTransform4f
FEATURES = "../shared/scenes/mitsuba/features/textures/"
POINTS = [(-0.3, 0.0, 0.0), (0.0, 0.0, 0.0), (-0.6, 0.0, 0.3), (0.3, 0.1, -0.2),
          (-1.5, 0.0, 0.5), (0.5, 0.0, 0.0), (-0.3, 0.5, -0.4), (2.0, 0.0, 2.0)]
CASES = [
    ("spot cutoff 25 beam 15", {"type": "spot", "cutoff_angle": 25.0, "beam_width": 15.0,
        "intensity": {"type": "rgb", "value": [40, 35, 30]},
        "to_world": T().look_at(origin=[-1, 3, 1.5], target=[-0.3, 0, 0], up=[0, 1, 0])}),
    ("spot default (cutoff 20, beam 15)", {"type": "spot",
        "to_world": T().look_at(origin=[-1, 3, 1.5], target=[-0.3, 0, 0], up=[0, 1, 0])}),
    ("spot cutoff 30 textured", {"type": "spot", "cutoff_angle": 30.0,
        "intensity": {"type": "rgb", "value": [2, 3, 4]},
        "texture": {"type": "bitmap", "filename": FEATURES + "tiles.png"},
        "to_world": T().look_at(origin=[-1, 3, 1.5], target=[-0.3, 0, 0], up=[0, 1, 0])}),
    ("directional", {"type": "directional", "direction": [0.6, -1, -0.4],
        "irradiance": {"type": "rgb", "value": [0.6, 0.7, 1.0]}}),
    ("directional to_world", {"type": "directional",
        "to_world": T().look_at(origin=[0, 0, 0], target=[0.2, -1, 0.1], up=[0, 0, 1])}),
    ("projector fov 40 scale 2", {"type": "projector", "fov": 40.0, "scale": 2.0,
        "irradiance": {"type": "bitmap", "filename": FEATURES + "tiles.png"},
        "to_world": T().look_at(origin=[-1, 3, 1.5], target=[-0.3, 0, 0], up=[0, 1, 0])}),
    ("projector focal_length default, stripes", {"type": "projector",
        "irradiance": {"type": "bitmap", "filename": FEATURES + "stripes.png"},
        "to_world": T().look_at(origin=[0, 3, 0], target=[0, 0, 0], up=[0, 0, 1])}),
]
for name, d in CASES:
    em = mi.load_dict(d)
    print(f"// {name}")
    for p in POINTS:
        it = mi.SurfaceInteraction3f()
        it.p = mi.Point3f(*p)
        ds, w = em.sample_direction(it, mi.Point2f(0.5, 0.5))
        print(f"[{p[0]}, {p[1]}, {p[2]}, {ds.d[0]:.7}, {ds.d[1]:.7}, {ds.d[2]:.7}, "
              f"{ds.dist:.7}, {w[0]:.7}, {w[1]:.7}, {w[2]:.7}],")
