"""Values of Mitsuba 3.9.1's `bitmap` texture (scalar_rgb) at chosen (u, v), for
tests/textures.rs: every filter and wrap mode, sRGB-decoded and raw, on the feature scenes'
images. Prints one Rust array row per lookup: [u, v, r, g, b]."""
import mitsuba as mi

mi.set_variant("scalar_rgb")
FEATURES = "../shared/scenes/mitsuba/features/textures/"
UVS = [(0.1, 0.2), (0.5, 0.5), (0.93, 0.07), (-0.3, 1.4), (1.7, -0.6), (0.0, 0.0), (2.51, 3.49)]
CASES = [
    ("tiles.png", False, "bilinear", "repeat"),
    ("tiles.png", False, "nearest", "mirror"),
    ("stripes.png", False, "bilinear", "mirror"),
    ("stripes.png", True, "bilinear", "clamp"),
    ("tiles.png", False, "nearest", "clamp"),
    ("roughness.exr", True, "bilinear", "repeat"),
]
for name, raw, filt, wrap in CASES:
    tex = mi.load_dict({"type": "bitmap", "filename": FEATURES + name, "raw": raw,
                        "filter_type": filt, "wrap_mode": wrap})
    print(f"// {name} raw={raw} {filt} {wrap}")
    for u, v in UVS:
        si = mi.SurfaceInteraction3f()
        si.uv = mi.Point2f(u, v)
        c = tex.eval(si)
        print(f"[{u}, {v}, {c[0]:.7}, {c[1]:.7}, {c[2]:.7}],")
