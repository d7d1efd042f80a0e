"""Values of Mitsuba 3.9.1's `envmap` emitter (scalar_rgb) in chosen directions, for
tests/envmap.rs: the feature scene's sky (EXR, scale 1.5, rotated 30 degrees about y) and an
sRGB PNG with a rotation about x. Prints one Rust array row per direction of travel of the
escaping ray: [dx, dy, dz, r, g, b]."""
import drjit as dr
import mitsuba as mi

mi.set_variant("scalar_rgb")
FEATURES = "../shared/scenes/mitsuba/features/textures/"
DIRS = [(0, 1, 0), (0, -1, 0), (0, 0, -1), (0, 0, 1), (1, 0, 0), (-1, 0, 0),
        (0.3, 0.5, -0.81), (-0.62, 0.2, 0.4), (0.1, -0.7, 0.3), (0.577, 0.577, 0.577),
        (0.05, 0.99, 0.02), (-0.2, 0.05, -0.97), (0.001, 0.3, -0.9), (-0.001, 0.3, -0.9)]
CASES = [
    ("sky.exr", 1.5, mi.ScalarTransform4f().rotate([0, 1, 0], 30)),
    ("tiles.png", 1.0, mi.ScalarTransform4f().rotate([1, 0, 0], 50)),
]
for name, scale, to_world in CASES:
    em = mi.load_dict({"type": "envmap", "filename": FEATURES + name, "scale": scale,
                       "to_world": to_world})
    print(f"// {name} scale={scale}")
    for d in DIRS:
        d = mi.ScalarVector3f(d)
        d = d / dr.norm(d)
        si = mi.SurfaceInteraction3f()
        si.wi = -mi.Vector3f(d)
        c = em.eval(si)
        print(f"[{d[0]:.7}, {d[1]:.7}, {d[2]:.7}, {c[0]:.7}, {c[1]:.7}, {c[2]:.7}],")
