"""Mitsuba 3.9.1's `principled` and `principledthin` evaluated at fixed direction pairs, for
tests/bsdf_chi2_principled.rs (`principled_values.txt`, written beside this script).

Directions are in the local shading frame (s = x, t = y, n = z), which is Snell's frame for
the normal +z: `wo` points to the viewer (Mitsuba's si.wi), `wi` to the light (Mitsuba's wo),
z > 0 outside. Each line: kind, parameters (name=value;...), wo, wi, f = eval / |cos θ_i| (RGB,
radiance mode), pdf.

Run: python3 tests/refs/principled_values.py > tests/refs/principled_values.txt
"""
import math
import mitsuba as mi

mi.set_variant("scalar_rgb")


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


CASES = {
    "principled": [
        # isotropic dielectric with every reflection lobe
        dict(base_color=[0.8, 0.2, 0.1], roughness=0.3, specular=0.6, spec_tint=0.4,
             sheen=0.3, sheen_tint=0.5, flatness=0.3, clearcoat=0.5, clearcoat_gloss=0.8),
        # anisotropic metal (the feature scene's middle sphere)
        dict(base_color=[0.9, 0.7, 0.3], roughness=0.2, metallic=1.0, anisotropic=0.5),
        # transmitting, with sheen (the feature scene's right sphere, rougher)
        dict(base_color=[0.9, 0.9, 0.9], roughness=0.3, spec_trans=0.9, eta=1.45, sheen=0.3),
        # everything mixed, anisotropic and transmitting
        dict(base_color=[0.3, 0.6, 0.9], roughness=0.6, metallic=0.5, spec_trans=0.5,
             anisotropic=0.3, spec_tint=0.5, clearcoat=1.0, clearcoat_gloss=0.3, eta=1.33),
        # the defaults
        dict(),
    ],
    "principledthin": [
        dict(base_color=[0.8, 0.3, 0.2], roughness=0.4, spec_trans=0.6, eta=1.4,
             diff_trans=0.8, sheen=0.4, sheen_tint=0.3, spec_tint=0.5, flatness=0.4),
        dict(base_color=[0.5, 0.7, 0.9], roughness=0.25, anisotropic=0.6, spec_trans=0.3,
             eta=1.6, diff_trans=0.5),
        dict(),
        # only diffuse transmission, sheen without tint, low roughness
        dict(base_color=[0.6, 0.8, 0.4], roughness=0.1, diff_trans=2.0, sheen=0.5),
        # only the specular lobes, an index below 1 (the scaled roughness falls), tinted
        dict(base_color=[0.9, 0.5, 0.3], roughness=0.7, spec_trans=1.0, eta=0.8, spec_tint=1.0,
             anisotropic=0.2),
        # skewed sampling rates (the pdf's mixture), flatness and retro-reflection
        dict(base_color=[0.2, 0.4, 0.8], roughness=0.9, spec_trans=0.4, eta=1.33,
             diff_trans=1.0, flatness=1.0, sheen=0.2, sheen_tint=1.0,
             diffuse_reflectance_sampling_rate=0.5, specular_reflectance_sampling_rate=2.0,
             specular_transmittance_sampling_rate=0.3, diffuse_transmittance_sampling_rate=1.5),
    ],
}

WO = [unit(v) for v in ([0.3, 0.2, 0.9], [-0.6, 0.1, 0.4], [0.05, -0.9, 0.2],
                        [0.7, 0.0, 0.05], [0.2, -0.3, -0.8], [-0.5, 0.4, -0.3],
                        [0.1, 0.99, -0.04])]
WI = [unit(v) for v in ([-0.2, -0.1, 0.95], [0.5, 0.3, 0.6], [-0.4, 0.7, 0.3],
                        [0.1, 0.2, -0.9], [-0.3, -0.5, -0.5], [0.6, -0.1, 0.2],
                        [0.05, 0.0, 1.0], [-0.8, 0.3, -0.25])]


def load(kind, params):
    d = {"type": kind}
    for k, v in params.items():
        d[k] = {"type": "rgb", "value": v} if isinstance(v, list) else v
    return mi.load_dict(d)


def fmt(v):
    return " ".join("%.9g" % x for x in v)


ctx = mi.BSDFContext()
for kind, cases in CASES.items():
    for params in cases:
        bsdf = load(kind, params)
        pstr = ";".join("%s=%s" % (k, ",".join(map(str, v)) if isinstance(v, list) else v)
                        for k, v in params.items()) or "-"
        for wo in WO:
            for wi in WI:
                si = mi.SurfaceInteraction3f()
                si.p = [0, 0, 0]
                si.n = [0, 0, 1]
                si.sh_frame = mi.Frame3f([1, 0, 0], [0, 1, 0], [0, 0, 1])
                si.uv = [0.5, 0.5]
                si.wi = wo
                value = bsdf.eval(ctx, si, mi.Vector3f(wi))
                pdf = bsdf.pdf(ctx, si, mi.Vector3f(wi))
                f = [value[c] / abs(wi[2]) for c in range(3)]
                print(kind, pstr, fmt(wo), fmt(wi), fmt(f), "%.9g" % pdf)
