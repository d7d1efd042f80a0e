"""Mitsuba 3.9.1's `mesh_attribute` texture on tests/meshes/colored_quad.ply and
colored_uchar.ply: the value at points hit by rays straight down (-z), printed as the rows of
`MITSUBA` in tests/mesh_attributes.rs: [file, name, scale, x, y, r, g, b].

Run from the repository's root: python3 tests/refs/mesh_attribute_values.py
"""
import mitsuba as mi

mi.set_variant("scalar_rgb")

POINTS = {
    "colored_quad.ply": [(0.25, 0.25), (1.5, 0.5), (0.6, 0.9), (1.9, 0.1), (2.6, 0.3), (2.1, 0.45)],
    "colored_uchar.ply": [(0.2, 0.3), (0.05, 0.9)],
}
for file, points in POINTS.items():
    for name in ["vertex_color", "face_color"]:
        if file == "colored_uchar.ply" and name == "face_color":
            continue
        for scale in [1.0, 0.5]:
            scene = mi.load_dict({
                "type": "scene",
                "m": {"type": "ply", "filename": f"tests/meshes/{file}"},
            })
            tex = mi.load_dict({"type": "mesh_attribute", "name": name, "scale": scale})
            for x, y in points:
                si = scene.ray_intersect(mi.Ray3f(mi.Point3f(x, y, 1.0), mi.Vector3f(0, 0, -1)))
                assert si.is_valid()
                c = tex.eval(si)
                print(f'    ("{file}", "{name}", {scale}, {x}, {y}, {c[0]:.7g}, {c[1]:.7g}, {c[2]:.7g}),')
