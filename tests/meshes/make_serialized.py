"""Writes tests/meshes/two_meshes.serialized, a Mitsuba .serialized file of two meshes built
byte by byte with zlib and struct from the format Mitsuba 3.9.1 reads (src/shapes/serialized.cpp),
then loads each with Mitsuba 3.9.1 and writes what it reads to
tests/meshes/two_meshes_mitsuba.txt, for tests/serialized_meshes.rs:

    mesh <shape_index> <vertices> <triangles> <has normals> <has uvs>
    v x y z [nx ny nz] [u v]        (one a vertex, as Mitsuba holds them)
    f i j k                         (one a triangle)

Mesh 0: version 4, single precision, normals and texture coordinates, a square (two
triangles). Mesh 1: double precision, texture coordinates and vertex colours but no normals
(Mitsuba computes them), a tetrahedron without its base, and the face-normals flag set.
Run from the repository's root: python3 tests/meshes/make_serialized.py
"""
import struct
import zlib

import numpy as np
import mitsuba as mi

HAS_NORMALS, HAS_TEXCOORDS, HAS_COLORS, FACE_NORMALS = 0x1, 0x2, 0x8, 0x10
SINGLE, DOUBLE = 0x1000, 0x2000


def mesh(flags, name, positions, normals, uvs, colors, faces):
    real = "d" if flags & DOUBLE else "f"
    body = struct.pack("<I", flags) + name.encode() + b"\0"
    body += struct.pack("<QQ", len(positions), len(faces))
    for arr in (positions, normals, uvs, colors):
        if arr is not None:
            body += struct.pack("<%d%s" % (len(arr) * len(arr[0]), real), *[x for v in arr for x in v])
    body += struct.pack("<%dI" % (3 * len(faces)), *[i for f in faces for i in f])
    return struct.pack("<HH", 0x041C, 4) + zlib.compress(body)


m0 = mesh(SINGLE | HAS_NORMALS | HAS_TEXCOORDS, "square",
          [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)],
          [(0, 0, 1), (0, 0.6, 0.8), (0, 0, 1), (0.6, 0, 0.8)],
          [(0, 0), (1, 0), (1, 0.75), (0, 0.75)], None,
          [(0, 1, 2), (0, 2, 3)])
m1 = mesh(DOUBLE | HAS_TEXCOORDS | HAS_COLORS | FACE_NORMALS, "tent",
          [(0, 0, 0), (2, 0, 0), (0, 2, 0), (0.5, 0.5, 1.5)], None,
          [(0, 0), (1, 0), (0, 1), (0.25, 0.25)],
          [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)],
          [(0, 1, 3), (1, 2, 3), (2, 0, 3)])
data = m0 + m1 + struct.pack("<QQI", 0, len(m0), 2)
path = "tests/meshes/two_meshes.serialized"
open(path, "wb").write(data)

mi.set_variant("scalar_rgb")
with open("tests/meshes/two_meshes_mitsuba.txt", "w") as out:
    for index in range(2):
        m = mi.load_dict({"type": "serialized", "filename": path, "shape_index": index})
        p = mi.traverse(m)
        pos = np.array(p["vertex_positions"]).reshape(-1, 3)
        nrm = np.array(p["vertex_normals"]).reshape(-1, 3) if m.has_vertex_normals() else None
        uv = np.array(p["vertex_texcoords"]).reshape(-1, 2) if m.has_vertex_texcoords() else None
        faces = np.array(p["faces"]).reshape(-1, 3)
        out.write("mesh %d %d %d %d %d\n" % (index, len(pos), len(faces), nrm is not None, uv is not None))
        for k in range(len(pos)):
            row = list(pos[k]) + (list(nrm[k]) if nrm is not None else []) + (list(uv[k]) if uv is not None else [])
            out.write("v " + " ".join("%.7g" % x for x in row) + "\n")
        for f in faces:
            out.write("f %d %d %d\n" % tuple(f))
print(open("tests/meshes/two_meshes_mitsuba.txt").read())
