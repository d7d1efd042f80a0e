"""Mitsuba 3.9.1's vertices of the feature scenes' meshes, for tests/smooth_meshes.rs.

Writes tests/refs/<mesh>_mitsuba.txt: one line a vertex, "x y z nx ny nz u v", as Mitsuba 3.9.1
(scalar_rgb) loads the file with its default parameters (OBJ: vertex normals computed where the
file has none, v flipped; PLY: the file's normals and texture coordinates). Run from the
repository's root: python3 tests/refs/mitsuba_mesh_vertices.py
"""
import numpy as np
import mitsuba as mi

mi.set_variant("scalar_rgb")
MESHES = "../shared/scenes/mitsuba/features/meshes/"
for name, kind in [("uvsphere_flat.obj", "obj"), ("torus.ply", "ply")]:
    mesh = mi.load_dict({"type": kind, "filename": MESHES + name})
    p = mi.traverse(mesh)
    pos = np.array(p["vertex_positions"]).reshape(-1, 3)
    nrm = np.array(p["vertex_normals"]).reshape(-1, 3)
    uv = np.array(p["vertex_texcoords"]).reshape(-1, 2)
    out = "tests/refs/" + name.replace(".", "_") + "_mitsuba.txt"
    with open(out, "w") as f:
        for a, b, c in zip(pos, nrm, uv):
            f.write(" ".join("%.7g" % x for x in (*a, *b, *c)) + "\n")
    print(out, len(pos), "vertices")
