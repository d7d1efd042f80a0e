#!/usr/bin/env python3
"""Mitsuba 3.9.1's roughdielectric evaluated at a few pairs of directions (scalar_rgb,
mi.load_dict), for tests/bsdf_chi2_glass.rs (`values_match_mitsuba`), which holds the numbers
this prints (the value rows, then the albedo rows):

    python3 tests/refs/roughdielectric_values.py

First the pairs of directions (`MITSUBA_PAIRS`): front, wo, wi (Snell's directions: wo on
the side of the local normal +z, front = whether that side is the outside). Then each
configuration (distribution, alpha, sample_visible, int_ior, ext_ior) with, at each pair,
f = Mitsuba's eval / |cos theta_i| (Mitsuba's eval includes the cosine of the light's
direction, Snell's does not) and Mitsuba's pdf (`MITSUBA`). Mitsuba's local frame has its normal outside:
for front = false both directions are mirrored through the tangent plane.
"""
import math

import mitsuba as mi

mi.set_variant("scalar_rgb")


def unit(x, y, z):
    n = math.sqrt(x * x + y * y + z * z)
    return (x / n, y / n, z / n)


CONFIGS = [
    ("ggx", 0.1, True, 1.5046, 1.000277),
    ("ggx", 0.3, True, 1.5, 1.0),
    ("ggx", 0.3, False, 1.5, 1.0),
    ("beckmann", 0.1, True, 1.33, 1.0),
    ("beckmann", 0.35, False, 1.33, 1.0),
]

PAIRS = [
    # front, wo, wi
    (True, unit(0.3, 0.0, 0.9), unit(-0.25, 0.05, 0.95)),
    (True, unit(0.3, 0.0, 0.9), unit(-0.2, 0.1, -0.9)),
    (True, unit(0.6, 0.2, 0.5), unit(-0.35, -0.1, -0.8)),
    (False, unit(0.2, 0.1, 0.9), unit(-0.3, -0.1, -0.9)),
    (False, unit(0.2, 0.1, 0.9), unit(-0.15, -0.05, 0.95)),
    (False, unit(0.1, 0.0, 0.9), unit(-0.1, 0.0, -0.9)),
]


def albedos():
    """The albedo at normal incidence of a rough conductor with Fresnel one (material
    "none"), by the midpoint rule in (cos theta, phi) over Mitsuba's eval (which includes the
    cosine): for `rough_conductor_of_fresnel_one_passes_the_white_furnace`."""
    ctx = mi.BSDFContext()
    si = mi.SurfaceInteraction3f()
    si.wi = mi.Vector3f(0, 0, 1)
    nz, nphi = 2000, 8
    for dist in ["ggx", "beckmann"]:
        for alpha in [0.1, 0.2, 0.3]:
            bsdf = mi.load_dict({"type": "roughconductor", "distribution": dist,
                                 "alpha": alpha, "material": "none"})
            total = 0.0
            for i in range(nz):
                z = (i + 0.5) / nz
                s = math.sqrt(1 - z * z)
                for j in range(nphi):
                    phi = (j + 0.5) / nphi * 2 * math.pi
                    w = mi.Vector3f(s * math.cos(phi), s * math.sin(phi), z)
                    total += bsdf.eval(ctx, si, w)[0]
            print(f'("{dist}", {alpha}, {total * 2 * math.pi / (nz * nphi):.5f}),')


def vector(v):
    return f"[{v[0]:.9}, {v[1]:.9}, {v[2]:.9}]"


def main():
    for front, wo, wi in PAIRS:
        print(f"({str(front).lower()}, {vector(wo)}, {vector(wi)}),")
    ctx = mi.BSDFContext()
    for dist, alpha, visible, int_ior, ext_ior in CONFIGS:
        bsdf = mi.load_dict({
            "type": "roughdielectric",
            "distribution": dist,
            "alpha": alpha,
            "sample_visible": visible,
            "int_ior": int_ior,
            "ext_ior": ext_ior,
        })
        print(f'(("{dist}", {alpha}, {str(visible).lower()}, {int_ior}, {ext_ior}), [')
        for front, wo, wi in PAIRS:
            s = 1.0 if front else -1.0
            si = mi.SurfaceInteraction3f()
            si.wi = mi.Vector3f(wo[0], wo[1], s * wo[2])
            w = mi.Vector3f(wi[0], wi[1], s * wi[2])
            value = bsdf.eval(ctx, si, w)[0] / abs(wi[2])
            pdf = bsdf.pdf(ctx, si, w)
            print(f"    ({value:.9e}, {pdf:.9e}),")
        print("]),")


if __name__ == "__main__":
    main()
    albedos()
