#!/usr/bin/env python3
"""The Cornell box of ../shared/scenes/mitsuba/cbox.xml as a ray-casting benchmark, so that the
rays a path tracer casts there can be timed against Embree with bench/embree_rounds.py.

Usage: python3 bench/cbox_rays.py [OUT_DIR]     (default /tmp/snell-cbox; needs numpy)
then:  python3 bench/embree_rounds.py 3 OUT_DIR/cbox

Writes OUT_DIR/cbox.ply (the 36 triangles of the scene's six rectangles and two cubes, with the
transforms of cbox.xml), cbox.coh.rays (the camera's rays through the centres of 512x512 pixels)
and cbox.inc.rays (2^20 rays like diffuse bounces: from points uniform by area on the surfaces,
offset 1e-5 along the normal, in cosine-distributed directions around the side each surface
scatters to: the walls' inside, the cubes' outside). Formats as ../shared/bench/README.md says.
Deterministic (seeded).
"""
import os
import struct
import sys

import numpy as np


def rotation(axis, degrees):
    """Rodrigues' rotation matrix about a unit axis."""
    a = np.radians(degrees)
    x, y, z = axis
    c, s = np.cos(a), np.sin(a)
    return np.array([
        [c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
        [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
        [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)],
    ])


# Mitsuba's rectangle: [-1, 1]^2 at z = 0, normal +z; its cube: [-1, 1]^3, normals outward
RECT_V = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
RECT_F = [[0, 1, 2], [0, 2, 3]]


def cube():
    v = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    faces = []
    for axis in range(3):
        for side in (-1, 1):
            quad = [i for i in range(8) if v[i][axis] == side]
            a, b = [k for k in range(3) if k != axis]
            quad.sort(key=lambda i: np.arctan2(v[i][b], v[i][a]))
            for tri in ([quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]):
                n = np.cross(v[tri[1]] - v[tri[0]], v[tri[2]] - v[tri[0]])
                faces.append(tri if n[axis] * side > 0 else [tri[0], tri[2], tri[1]])
    return v, faces


def placed(v, scale=(1, 1, 1), rotate=None, translate=(0, 0, 0)):
    """Mitsuba's order: scale, then rotate, then translate."""
    v = v * np.array(scale, float)
    if rotate is not None:
        v = v @ rotation(*rotate).T
    return v + np.array(translate, float)


def scene():
    cube_v, cube_f = cube()
    x, y = (1, 0, 0), (0, 1, 0)
    shapes = [
        (placed(RECT_V, (0.23, 0.19, 0.19), (x, 90), (0, 0.99, 0.01)), RECT_F),  # light
        (placed(RECT_V, rotate=(x, -90), translate=(0, -1, 0)), RECT_F),  # floor
        (placed(RECT_V, rotate=(x, 90), translate=(0, 1, 0)), RECT_F),  # ceiling
        (placed(RECT_V, translate=(0, 0, -1)), RECT_F),  # back wall
        (placed(RECT_V, rotate=(y, -90), translate=(1, 0, 0)), RECT_F),  # right wall
        (placed(RECT_V, rotate=(y, 90), translate=(-1, 0, 0)), RECT_F),  # left wall
        (placed(cube_v, (0.3, 0.3, 0.3), (y, -17), (0.335, -0.7, 0.38)), cube_f),
        (placed(cube_v, (0.3, 0.61, 0.3), (y, 18.25), (-0.33, -0.4, -0.28)), cube_f),
    ]
    vertices, faces = [], []
    for v, f in shapes:
        base = len(vertices)
        vertices += list(v)
        faces += [[base + i for i in t] for t in f]
    return np.array(vertices, np.float32), np.array(faces, np.int32)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/snell-cbox"
    os.makedirs(out, exist_ok=True)
    v, f = scene()
    with open(os.path.join(out, "cbox.ply"), "wb") as ply:
        ply.write((
            "ply\nformat binary_little_endian 1.0\n"
            f"element vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n"
            f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n"
        ).encode())
        ply.write(v.tobytes())
        for t in f:
            ply.write(struct.pack("<B3i", 3, *t))

    rng = np.random.default_rng(5)
    tri = v[f].astype(np.float64)
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    n = np.cross(e1, e2)
    area = np.linalg.norm(n, axis=1)
    n /= area[:, None]
    count = 1 << 20
    k = rng.choice(len(f), count, p=area / area.sum())
    u = rng.random((count, 2))
    s = np.sqrt(u[:, 0])
    p = tri[k, 0] + e1[k] * (s * (1 - u[:, 1]))[:, None] + e2[k] * (s * u[:, 1])[:, None]
    # cosine-distributed directions around the normal (Malley: a uniform disk point lifted)
    r, phi = np.sqrt(rng.random(count)), 2 * np.pi * rng.random(count)
    local = np.stack([r * np.cos(phi), r * np.sin(phi), np.sqrt(np.maximum(0, 1 - r * r))], 1)
    nk = n[k]
    helper = np.where(np.abs(nk[:, :1]) > 0.9, [[0.0, 1.0, 0.0]], [[1.0, 0.0, 0.0]])
    t = np.cross(nk, helper)
    t /= np.linalg.norm(t, axis=1)[:, None]
    b = np.cross(nk, t)
    d = local[:, :1] * t + local[:, 1:2] * b + local[:, 2:] * nk
    d /= np.linalg.norm(d, axis=1)[:, None]
    origin = p + nk * 1e-5 * np.linalg.norm(v.max(0) - v.min(0))
    np.hstack([origin, d]).astype(np.float32).tofile(os.path.join(out, "cbox.inc.rays"))

    # the camera of cbox.xml: at (0, 0, 3.9) looking down -z, 39.3077 degrees of field of view
    w = 512
    half = np.tan(np.radians(39.3077) / 2)
    c = (np.arange(w) + 0.5) / w * 2 - 1
    px, py = np.meshgrid(c * half, -c * half)
    d = np.stack([px, py, -np.ones_like(px)], -1).reshape(-1, 3)
    d /= np.linalg.norm(d, axis=1)[:, None]
    o = np.tile([0.0, 0.0, 3.9], (len(d), 1))
    np.hstack([o, d]).astype(np.float32).tofile(os.path.join(out, "cbox.coh.rays"))
    print(f"{out}/cbox: {len(f)} triangles, {count} incoherent and {len(d)} camera rays")


if __name__ == "__main__":
    main()
