"""Mitsuba 3.9.1's `plastic` and `roughplastic` evaluated at fixed directions, the reference
values of tests/bsdf_chi2_plastic.rs (`mitsuba_values`): run with Mitsuba 3.9.1 installed,
`python3 tests/refs/plastic_values.py`, and paste its output there.

Snell's convention: wo is the direction toward the viewer (Mitsuba's si.wi), wi the one toward
the light (Mitsuba's wo); f = Mitsuba's eval / cos(wi), the BSDF without the cosine, and pdf
the solid-angle density of sampling wi. Directions are in the local frame (z the normal).
"""
import math
import mitsuba as mi

mi.set_variant("scalar_rgb")

def direction(theta_deg, phi_deg):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    return mi.Vector3f(math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t))

# (name, the BSDF's dictionary)
CASES = [
    ("plastic_19", {"type": "plastic", "int_ior": 1.9,
                    "diffuse_reflectance": {"type": "rgb", "value": [0.1, 0.25, 0.7]}}),
    ("plastic_default_nonlinear", {"type": "plastic", "nonlinear": True}),
    ("plastic_13_spec", {"type": "plastic", "int_ior": 1.3,
                         "specular_reflectance": {"type": "rgb", "value": [0.5, 0.6, 0.7]},
                         "diffuse_reflectance": {"type": "rgb", "value": [0.8, 0.3, 0.2]}}),
    ("rough_ggx_01", {"type": "roughplastic", "distribution": "ggx", "alpha": 0.1,
                      "diffuse_reflectance": {"type": "rgb", "value": [0.7, 0.2, 0.1]}}),
    ("rough_beckmann_03_nl", {"type": "roughplastic", "distribution": "beckmann", "alpha": 0.3,
                              "nonlinear": True,
                              "diffuse_reflectance": {"type": "rgb", "value": [0.2, 0.6, 0.2]}}),
    ("rough_ggx_005_19", {"type": "roughplastic", "distribution": "ggx", "alpha": 0.05,
                          "int_ior": 1.9}),
    ("rough_beckmann_1_13", {"type": "roughplastic", "distribution": "beckmann", "alpha": 1.0,
                             "int_ior": 1.3, "sample_visible": False}),
    ("rough_ggx_03_13_hidden", {"type": "roughplastic", "distribution": "ggx", "alpha": 0.3,
                                "int_ior": 1.3, "sample_visible": False,
                                "specular_reflectance": {"type": "rgb", "value": [0.5, 0.6, 0.7]}}),
    ("rough_beckmann_005", {"type": "roughplastic", "distribution": "beckmann", "alpha": 0.05,
                            "sample_visible": False}),
]

# (wo, wi) as (θ, φ) in degrees
PAIRS = [
    ((0, 0), (30, 180)),
    ((30, 0), (30, 180)),
    ((60, 20), (45, 200)),
    ((87.1, 0), (80, 180)),   # grazing: cos θ_o ≈ 0.05
    ((45, 0), (10, 90)),
    ((75, 0), (75, 180)),
    ((20, 0), (70, 150)),
]

ctx = mi.BSDFContext()
for name, d in CASES:
    bsdf = mi.load_dict(d)
    for (to, po), (ti, pi) in PAIRS:
        si = mi.SurfaceInteraction3f()
        si.wi = direction(to, po)
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        wi = direction(ti, pi)
        value = bsdf.eval(ctx, si, wi)
        pdf = bsdf.pdf(ctx, si, wi)
        cos_i = wi.z
        f = [value[k] / cos_i for k in range(3)]
        print(f'    ("{name}", ({to:.1f}, {po:.1f}), ({ti:.1f}, {pi:.1f}), [{f[0]:.8e}, {f[1]:.8e}, {f[2]:.8e}], {pdf:.8e}),')
