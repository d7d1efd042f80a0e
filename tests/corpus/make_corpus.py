#!/usr/bin/env python3
"""Writes the malformed inputs of tests/corpus/ (issue #19, item 4), each with its expectation.

Every case is a scene file (`.toml` or `.xml`) whose first line says where the error must be
and a part of its message:

    # expect: FILE:LINE:COL: MESSAGE          (TOML)
    <!-- expect: FILE:LINE:COL: MESSAGE -->   (XML)

FILE is relative to the case's folder: the scene itself, or the mesh, included scene or
texture it names. Here a case's text marks the place of its error with `@@`, from which the
line and column are computed (the marker is removed). Files without such a first line (meshes,
textures, included scenes) belong to the cases that name them. tests/corpus.rs runs them all.

Run from the repository root: python3 tests/corpus/make_corpus.py (it rewrites the folders).
"""
import os
import shutil
import struct
import zlib

ROOT = os.path.dirname(os.path.abspath(__file__))
MARK = "@@"
COUNT = 0


def locate(text):
    """(text without the marker, line, column) of the marker; columns count characters."""
    i = text.index(MARK)
    before = text[:i]
    line = before.count("\n") + 1
    col = len(before) - (before.rfind("\n") + 1) + 1
    return text.replace(MARK, "", 1), line, col


def write(folder, name, data):
    path = os.path.join(ROOT, folder, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def load_messages():
    """The part of each case's message it must say: messages.txt, `folder/name<TAB>text`."""
    out = {}
    path = os.path.join(ROOT, "messages.txt")
    if os.path.exists(path):
        for line in open(path, encoding="utf-8"):
            if line.strip() and not line.startswith("#"):
                key, text = line.rstrip("\n").split("\t", 1)
                out[key] = text
    return out


MESSAGES = load_messages()


def message_of(folder, name, message):
    return message or MESSAGES.get(f"{folder}/{name}", "")


def header(kind, where, message):
    assert "-->" not in message and "\n" not in message
    if kind == "toml":
        return f"# expect: {where}: {message}\n"
    return f"<!-- expect: {where}: {message} -->\n"


def scene(folder, name, kind, text, message, raw_tail=b""):
    """A case whose error is in the scene file itself, at the marker."""
    global COUNT
    COUNT += 1
    body, line, col = locate(text)
    file = f"{name}.{kind}"
    write(folder, file, header(kind, f"{file}:{line + 1}:{col}", message_of(folder, name, message)).encode() + body.encode() + raw_tail)


def scene_pointing(folder, name, kind, text, where, message):
    """A case whose error is in another file (`where` is FILE:LINE:COL)."""
    global COUNT
    COUNT += 1
    write(folder, f"{name}.{kind}", header(kind, where, message_of(folder, name, message)) + text)


CAM = """[camera]
eye = [0, 1, 5]
look_at = [0, 0, 0]
fov = 40

[image]
width = 8
height = 6
"""

SPHERE_T = """
[[shapes]]
type = "sphere"
radius = 1
"""


def toml(name, text, message, folder="toml"):
    scene(folder, name, "toml", text.replace("{CAM}", CAM), message)


SENSOR = """    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>"""

SPHERE_X = '    <shape type="sphere"/>'


def xml(name, body, message, folder="xml"):
    text = '<scene version="3.0.0">\n' + body.replace("{SENSOR}", SENSOR).replace("{SPHERE}", SPHERE_X) + "\n</scene>\n"
    scene(folder, name, "xml", text, message)


# ---------------------------------------------------------------- TOML scenes
def toml_cases():
    # vectors with the wrong number of components, and their neighbours
    toml("eye_4_numbers", "[camera]\neye = @@[0, 1, 5, 1]\nlook_at = [0, 0, 0]\nfov = 40\n" + SPHERE_T, "")
    toml("eye_2_numbers", "[camera]\neye = @@[0, 1]\nlook_at = [0, 0, 0]\nfov = 40\n" + SPHERE_T, "")
    toml("eye_empty", "[camera]\neye = @@[]\nlook_at = [0, 0, 0]\nfov = 40\n" + SPHERE_T, "")
    toml("eye_10000_numbers", "[camera]\neye = @@[" + ", ".join(["0"] * 10000) + "]\nlook_at = [0, 0, 0]\nfov = 40\n" + SPHERE_T, "")
    toml("look_at_string", "[camera]\neye = [0, 1, 5]\nlook_at = @@\"origin\"\nfov = 40\n" + SPHERE_T, "")
    toml("eye_nested", "[camera]\neye = [@@[0, 1, 5]]\nlook_at = [0, 0, 0]\nfov = 40\n" + SPHERE_T, "")
    toml("background_4", "background = @@[0.1, 0.1, 0.1, 1]\n{CAM}" + SPHERE_T, "")
    toml("background_nan", "background = @@[nan, 0.1, 0.1]\n{CAM}" + SPHERE_T, "")
    toml("center_4", "{CAM}\n[[shapes]]\ntype = \"sphere\"\ncenter = @@[0, 0, 0, 0]\n", "")
    toml("reflectance_4", "{CAM}\n[materials.red]\ntype = \"diffuse\"\nreflectance = @@[0.8, 0.1, 0.1, 1]\n" + SPHERE_T, "")
    toml("reflectance_2", "{CAM}\n[materials.red]\ntype = \"diffuse\"\nreflectance = @@[0.8, 0.1]\n" + SPHERE_T, "")
    toml("intensity_4", "{CAM}" + SPHERE_T + "\n[[lights]]\ntype = \"point\"\nposition = [0, 5, 0]\nintensity = @@[1, 1, 1, 1]\n", "")
    # the camera
    toml("fov_string", "[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nfov = @@\"wide\"\n" + SPHERE_T, "")
    toml("fov_nan", "[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nfov = @@nan\n" + SPHERE_T, "")
    toml("fov_inf", "[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nfov = @@inf\n" + SPHERE_T, "")
    toml("fov_0", "[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nfov = @@0\n" + SPHERE_T, "")
    toml("fov_180", "[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nfov = @@180\n" + SPHERE_T, "")
    toml("eye_is_look_at", "[camera]\neye = [0, 0, 0]\nlook_at = @@[0, 0, 0]\nfov = 40\n" + SPHERE_T, "")
    toml("eye_inf", "[camera]\neye = @@[0, inf, 5]\nlook_at = [0, 0, 0]\nfov = 40\n" + SPHERE_T, "")
    toml("up_zero", "[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nup = @@[0, 0, 0]\nfov = 40\n" + SPHERE_T, "")
    toml("up_along_view", "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nup = @@[0, 0, 1]\nfov = 40\n" + SPHERE_T, "")
    toml("camera_unknown_key", "[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\n@@zoom = 2\n" + SPHERE_T, "")
    toml("camera_unknown_type", "[camera]\ntype = @@\"fisheye\"\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\n" + SPHERE_T, "")
    scene_pointing("toml", "no_camera", "toml", "[image]\nwidth = 8\n" + SPHERE_T, "no_camera.toml:1:1", "")
    toml("ortho_width_0", "[camera]\ntype = \"orthographic\"\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nwidth = @@0\n" + SPHERE_T, "")
    toml("thinlens_focus_negative", "[camera]\ntype = \"thinlens\"\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nfov = 40\naperture_radius = 0.1\nfocus_distance = @@-1\n" + SPHERE_T, "")
    # integers out of range
    img = "[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nfov = 40\n\n[image]\n"
    toml("width_2_32", img + "width = @@4294967296\nheight = 6\n" + SPHERE_T, "")
    toml("width_2_32_plus_1", img + "width = @@4294967297\nheight = 6\n" + SPHERE_T, "")
    toml("width_0", img + "width = @@0\nheight = 6\n" + SPHERE_T, "")
    toml("width_negative", img + "width = @@-8\nheight = 6\n" + SPHERE_T, "")
    toml("width_float", img + "width = @@8.5\nheight = 6\n" + SPHERE_T, "")
    toml("width_65537", img + "width = @@65537\nheight = 6\n" + SPHERE_T, "")
    toml("pixels_too_many", img + "width = @@65536\nheight = 65536\n" + SPHERE_T, "")
    toml("spp_1e12", img + "width = 8\nheight = 6\nspp = @@1000000000000\n" + SPHERE_T, "")
    toml("spp_2_32", img + "width = 8\nheight = 6\nspp = @@4294967296\n" + SPHERE_T, "")
    toml("spp_0", img + "width = 8\nheight = 6\nspp = @@0\n" + SPHERE_T, "")
    toml("spp_float_1e12", img + "width = 8\nheight = 6\nspp = @@1e12\n" + SPHERE_T, "")
    toml("seed_negative", img + "width = 8\nheight = 6\nseed = @@-1\n" + SPHERE_T, "")
    toml("seed_string", img + "width = 8\nheight = 6\nseed = @@\"one\"\n" + SPHERE_T, "")
    toml("sampler_unknown", img + "width = 8\nheight = 6\nsampler = @@\"halton\"\n" + SPHERE_T, "")
    toml("filter_unknown", img + "width = 8\nheight = 6\nfilter = @@\"sinc\"\n" + SPHERE_T, "")
    toml("integer_beyond_i64", img + "width = @@99999999999999999999\nheight = 6\n" + SPHERE_T, "")
    toml("max_depth_2_32_plus_1", "{CAM}\n[integrator]\ntype = \"path\"\nmax_depth = @@4294967297\n" + SPHERE_T, "")
    toml("max_depth_minus_2", "{CAM}\n[integrator]\ntype = \"path\"\nmax_depth = @@-2\n" + SPHERE_T, "")
    toml("whitted_depth_huge", "{CAM}\n[integrator]\ntype = \"whitted\"\nmax_depth = @@100000\n" + SPHERE_T, "")
    toml("integrator_unknown", "{CAM}\n[integrator]\ntype = @@\"bdpt\"\n" + SPHERE_T, "")
    toml("integrator_unknown_key", "{CAM}\n[integrator]\ntype = \"path\"\n@@samples = 4\n" + SPHERE_T, "")
    toml("rr_depth_string", "{CAM}\n[integrator]\ntype = \"path\"\nrr_depth = @@\"five\"\n" + SPHERE_T, "")
    # syntax
    toml("unclosed_array", "[camera]\neye = [0, 1, 5\n@@look_at = [0, 0, 0]\nfov = 40\n", "")
    toml("unterminated_string", "{CAM}\n[[shapes]]\ntype = \"sphere@@\n", "")
    toml("duplicate_key", "[camera]\neye = [0, 1, 5]\n@@eye = [0, 1, 4]\nlook_at = [0, 0, 0]\n", "")
    toml("duplicate_table", "{CAM}\n@@[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\n", "")
    toml("duplicate_material", "{CAM}\n[materials.red]\ntype = \"diffuse\"\n\n@@[materials.red]\ntype = \"mirror\"\n", "")
    toml("key_without_value", "{CAM}\n[[shapes]]\ntype = @@\n", "")
    toml("top_level_unknown", "@@ambient = 1\n{CAM}" + SPHERE_T, "")
    toml("bare_word_value", "{CAM}\n[[shapes]]\ntype = @@sphere\n", "")
    toml("datetime_value", "{CAM}\n[[shapes]]\ntype = \"sphere\"\nradius = @@1979-05-27\n", "")
    toml("control_character", "{CAM}\n[[shapes]]\ntype = \"sph@@\x01ere\"\n", "")
    scene("toml", "invalid_utf8", "toml", CAM + "\n[[shapes]]\ntype = \"sph@@", "", raw_tail=b"\xffere\"\n")
    scene("toml", "invalid_utf8_in_comment", "toml", CAM + "# caf@@", "", raw_tail=b"\xe9\n" + SPHERE_T.encode())
    scene("toml", "truncated_utf8", "toml", CAM + SPHERE_T + "# \u00e9@@", "", raw_tail=b"\xe2\x82")
    # shapes
    shape = "{CAM}\n[[shapes]]\n"
    toml("shape_unknown_type", shape + "type = @@\"teapot\"\n", "")
    toml("shape_no_type", "{CAM}\n@@[[shapes]]\nradius = 1\n", "")
    toml("shape_type_number", shape + "type = @@3\n", "")
    toml("radius_0", shape + "type = \"sphere\"\nradius = @@0\n", "")
    toml("radius_negative", shape + "type = \"sphere\"\nradius = @@-1\n", "")
    toml("radius_nan", shape + "type = \"sphere\"\nradius = @@nan\n", "")
    toml("radius_inf", shape + "type = \"sphere\"\nradius = @@inf\n", "")
    toml("radius_string", shape + "type = \"sphere\"\nradius = @@\"big\"\n", "")
    toml("radius_array", shape + "type = \"sphere\"\nradius = @@[1, 2, 3]\n", "")
    toml("radius_huge", shape + "type = \"sphere\"\nradius = @@1e300\n", "")
    toml("shape_unknown_key", shape + "type = \"sphere\"\n@@colour = \"red\"\n", "")
    toml("triangle_4_vertices", shape + "type = \"triangle\"\nvertices = @@[[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]\n", "")
    toml("triangle_2_vertices", shape + "type = \"triangle\"\nvertices = @@[[0, 0, 0], [1, 0, 0]]\n", "")
    toml("triangle_vertex_2_numbers", shape + "type = \"triangle\"\nvertices = @@[[0, 0, 0], [1, 0], [0, 1, 0]]\n", "")
    toml("triangle_collinear", shape + "type = \"triangle\"\nvertices = @@[[0, 0, 0], [1, 1, 1], [2, 2, 2]]\n", "")
    toml("triangle_nan", shape + "type = \"triangle\"\nvertices = @@[[0, 0, 0], [1, nan, 0], [0, 1, 0]]\n", "")
    toml("plane_normal_zero", shape + "type = \"plane\"\npoint = [0, 0, 0]\nnormal = @@[0, 0, 0]\n", "")
    toml("quad_zero_area", shape + "type = \"quad\"\ncorner = [0, 0, 0]\nedge1 = [1, 0, 0]\nedge2 = @@[2, 0, 0]\n", "")
    toml("quad_zero_edge", shape + "type = \"quad\"\ncorner = [0, 0, 0]\nedge1 = @@[0, 0, 0]\nedge2 = [0, 1, 0]\n", "")
    toml("quad_zero_area_light", "{CAM}\n[materials.lamp]\ntype = \"diffuse\"\nemission = [5, 5, 5]\n\n[[shapes]]\ntype = \"quad\"\ncorner = [0, 0, 0]\nedge1 = [1, 0, 0]\nedge2 = @@[-3, 0, 0]\nmaterial = \"lamp\"\n", "")
    toml("rectangle_zero_scale", shape + "type = \"rectangle\"\ntransform = @@[{ scale = [0, 1, 1] }]\n", "")
    toml("rectangle_zero_area_light", "{CAM}\n[materials.lamp]\ntype = \"diffuse\"\nemission = [5, 5, 5]\n\n[[shapes]]\ntype = \"rectangle\"\ntransform = @@[{ scale = [1, 0, 1] }]\nmaterial = \"lamp\"\n", "")
    toml("box_min_above_max", shape + "type = \"box\"\nmin = [0, 0, 0]\nmax = @@[1, -1, 1]\n", "")
    toml("disk_singular_matrix", shape + "type = \"disk\"\ntransform = @@[{ matrix = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1]] }]\n", "")
    toml("matrix_all_zero", shape + "type = \"cube\"\ntransform = @@[{ matrix = [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]] }]\n", "")
    toml("matrix_3_rows", shape + "type = \"cube\"\ntransform = [{ matrix = @@[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }]\n", "")
    toml("matrix_nan", shape + "type = \"cube\"\ntransform = @@[{ matrix = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, nan], [0, 0, 0, 1]] }]\n", "")
    toml("matrix_projective", shape + "type = \"cube\"\ntransform = @@[{ matrix = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]] }]\n", "")
    toml("rotate_zero_axis", shape + "type = \"cube\"\ntransform = [@@{ rotate = [0, 0, 0, 30] }]\n", "")
    toml("transform_two_ops", shape + "type = \"cube\"\ntransform = [@@{ scale = [1, 1, 1], translate = [0, 1, 0] }]\n", "")
    toml("transform_unknown_op", shape + "type = \"cube\"\ntransform = [{ @@shear = [1, 1, 1] }]\n", "")
    toml("translate_inf", shape + "type = \"cube\"\ntransform = @@[{ translate = [0, inf, 0] }]\n", "")
    toml("scale_tiny_overflow", shape + "type = \"cube\"\ntransform = @@[{ scale = [1e-30, 1e-30, 1e-30] }]\n", "")
    toml("sphere_nonuniform_scale", shape + "type = @@\"sphere\"\ntransform = [{ scale = [1, 2, 1] }]\n", "")
    toml("mesh_index_beyond", shape + "type = \"mesh\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = @@[[0, 1, 3]]\n", "")
    toml("mesh_index_negative", shape + "type = \"mesh\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = @@[[0, -1, 2]]\n", "")
    toml("mesh_index_2_32", shape + "type = \"mesh\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = @@[[0, 1, 4294967298]]\n", "")
    toml("mesh_index_float", shape + "type = \"mesh\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = @@[[0, 1.5, 2]]\n", "")
    toml("mesh_4_indices", shape + "type = \"mesh\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = @@[[0, 1, 2, 0]]\n", "")
    toml("mesh_position_4", shape + "type = \"mesh\"\npositions = @@[[0, 0, 0], [1, 0, 0, 0], [0, 1, 0]]\nindices = [[0, 1, 2]]\n", "")
    toml("mesh_normals_count", shape + "type = \"mesh\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = [[0, 1, 2]]\nnormals = @@[[0, 0, 1]]\n", "")
    toml("mesh_normal_nan", shape + "type = \"mesh\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = [[0, 1, 2]]\nnormals = @@[[0, 0, 1], [nan, nan, nan], [0, 0, 1]]\n", "")
    toml("mesh_normal_zero", shape + "type = \"mesh\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = [[0, 1, 2]]\nnormals = @@[[0, 0, 1], [0, 0, 0], [0, 0, 1]]\n", "")
    toml("mesh_no_indices", shape + "type = @@\"mesh\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\n", "")
    toml("mesh_file_missing", shape + "type = \"mesh\"\nfile = @@\"nowhere.obj\"\n", "")
    toml("mesh_file_unknown_extension", shape + "type = \"mesh\"\nfile = @@\"eye_4_numbers.toml\"\n", "")
    toml("mesh_file_is_folder", shape + "type = \"mesh\"\nfile = @@\"folder.obj\"\n", "")
    toml("mesh_file_and_positions", shape + "type = \"mesh\"\nfile = \"nowhere.obj\"\npositions = @@[[0, 0, 0], [1, 0, 0], [0, 1, 0]]\n", "")
    toml("shading_unknown", shape + "type = \"mesh\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = [[0, 1, 2]]\nshading = @@\"phong\"\n", "")
    # materials and references
    mat = "{CAM}\n[materials.m]\n"
    toml("material_unknown_type", mat + "type = @@\"velvet\"\n" + SPHERE_T, "")
    toml("material_unknown_ref", "{CAM}\n[[shapes]]\ntype = \"sphere\"\nmaterial = @@\"gold\"\n", "")
    toml("material_ref_number", "{CAM}\n[[shapes]]\ntype = \"sphere\"\nmaterial = @@7\n", "")
    toml("reflectance_negative", mat + "type = \"diffuse\"\nreflectance = @@[-0.5, 0.5, 0.5]\n" + SPHERE_T, "")
    toml("reflectance_nan", mat + "type = \"diffuse\"\nreflectance = @@[0.5, nan, 0.5]\n" + SPHERE_T, "")
    toml("emission_negative", mat + "type = \"diffuse\"\nemission = @@[-1, 1, 1]\n" + SPHERE_T, "")
    toml("emission_inf", mat + "type = \"diffuse\"\nemission = @@[inf, 1, 1]\n" + SPHERE_T, "")
    toml("ior_zero", mat + "type = \"dielectric\"\nint_ior = @@0\n" + SPHERE_T, "")
    toml("ior_unknown_name", mat + "type = \"dielectric\"\nint_ior = @@\"unobtainium\"\n" + SPHERE_T, "")
    toml("ior_equal", mat + "type = @@\"roughdielectric\"\nint_ior = 1.5\next_ior = 1.5\n" + SPHERE_T, "")
    toml("conductor_unknown_metal", mat + "type = \"conductor\"\nmaterial = @@\"Mithril\"\n" + SPHERE_T, "")
    toml("conductor_eta_only", mat + "type = @@\"conductor\"\neta = [0.2, 0.4, 1.4]\n" + SPHERE_T, "")
    toml("phong_exponent_negative", mat + "type = \"phong\"\nexponent = @@-5\n" + SPHERE_T, "")
    toml("alpha_negative", mat + "type = \"roughconductor\"\nalpha = @@-0.1\n" + SPHERE_T, "")
    toml("distribution_unknown", mat + "type = \"roughconductor\"\ndistribution = @@\"phong\"\n" + SPHERE_T, "")
    toml("principled_metallic_2", mat + "type = \"principled\"\nmetallic = @@2\n" + SPHERE_T, "")
    toml("alias_and_name", mat + "type = \"diffuse\"\nreflectance = [0.5, 0.5, 0.5]\n@@diffuse_reflectance = [0.5, 0.5, 0.5]\n" + SPHERE_T, "")
    toml("blend_unknown_bsdf", "{CAM}\n[materials.a]\ntype = \"diffuse\"\n\n[materials.m]\ntype = \"blendbsdf\"\nweight = 0.5\nbsdfs = @@[\"a\", \"b\"]\n" + SPHERE_T, "")
    toml("blend_cycle", "{CAM}\n[materials.a]\ntype = \"blendbsdf\"\nweight = 0.5\nbsdfs = [\"b\", \"b\"]\n\n[materials.b]\ntype = \"mask\"\nbsdf = @@\"a\"\n" + SPHERE_T, "")
    toml("mask_self", "{CAM}\n[materials.a]\ntype = \"mask\"\nbsdf = @@\"a\"\n" + SPHERE_T, "")
    # a mask's opacity and a blend's weight are probabilities
    toml("mask_opacity_2", "{CAM}\n[materials.a]\ntype = \"diffuse\"\n\n[materials.m]\ntype = \"mask\"\nopacity = @@2.0\nbsdf = \"a\"\n" + SPHERE_T, "opacity must lie within [0, 1], not 2")
    toml("blend_weight_negative", "{CAM}\n[materials.a]\ntype = \"diffuse\"\n\n[materials.m]\ntype = \"blendbsdf\"\nweight = @@-0.5\nbsdfs = [\"a\", \"a\"]\n" + SPHERE_T, "weight must lie within [0, 1], not -0.5")
    toml("blend_one_bsdf", "{CAM}\n[materials.a]\ntype = \"diffuse\"\n\n[materials.m]\ntype = @@\"blendbsdf\"\nbsdfs = [\"a\"]\n" + SPHERE_T, "")
    toml("twosided_three", "{CAM}\n[materials.a]\ntype = \"diffuse\"\n\n[materials.m]\ntype = @@\"twosided\"\nbsdfs = [\"a\", \"a\", \"a\"]\n" + SPHERE_T, "")
    # textures
    tex = "{CAM}\n[materials.m]\ntype = \"diffuse\"\nreflectance = "
    toml("texture_unknown_kind", tex + "@@{ texture = \"noise\" }\n" + SPHERE_T, "")
    toml("texture_missing_file", tex + "@@{ texture = \"bitmap\", filename = \"nowhere.png\" }\n" + SPHERE_T, "")
    toml("texture_wrap_unknown", tex + "@@{ texture = \"checkerboard\", wrap_mode = \"tile\" }\n" + SPHERE_T, "")
    toml("texture_color_4", tex + "@@{ texture = \"checkerboard\", color0 = [1, 1, 1, 1] }\n" + SPHERE_T, "")
    toml("texture_to_uv_3", tex + "@@{ texture = \"checkerboard\", to_uv = [1, 2, 3] }\n" + SPHERE_T, "")
    toml("texture_kind_number", tex + "@@{ texture = 5 }\n" + SPHERE_T, "")
    toml("texture_to_uv_nan", tex + "@@{ texture = \"checkerboard\", to_uv = [nan, 1] }\n" + SPHERE_T, "to_uv must be finite")
    toml("texture_to_uv_inf", tex + "@@{ texture = \"checkerboard\", to_uv = [1, -inf] }\n" + SPHERE_T, "to_uv must be finite")
    # lights
    light = "{CAM}" + SPHERE_T + "\n[[lights]]\n"
    toml("light_unknown_type", light + "type = @@\"laser\"\n", "")
    toml("light_intensity_negative", light + "type = \"point\"\nintensity = @@[-1, 1, 1]\n", "")
    toml("light_intensity_nan", light + "type = \"point\"\nintensity = @@[nan, 1, 1]\n", "")
    toml("light_position_and_transform", light + "type = \"point\"\nposition = [0, 1, 0]\n@@transform = [{ translate = [0, 1, 0] }]\n", "")
    toml("spot_cutoff_0", light + "type = \"spot\"\ncutoff_angle = @@0\n", "")
    toml("spot_cutoff_200", light + "type = \"spot\"\ncutoff_angle = @@200\n", "")
    toml("directional_zero", light + "type = \"directional\"\ndirection = @@[0, 0, 0]\n", "")
    toml("envmap_missing", light + "type = \"envmap\"\nfilename = @@\"sky.exr\"\n", "")
    toml("envmap_scale_negative", light + "type = \"envmap\"\nfilename = \"../image/good.png\"\nscale = @@-1\n", "")
    toml("projector_no_irradiance", light + "type = @@\"projector\"\n", "")
    # groups and instances
    grp = "{CAM}\n[[groups]]\nid = \"g\"\n\n[[groups.shapes]]\ntype = \"sphere\"\n"
    toml("group_duplicate_id", grp + "\n[[groups]]\nid = @@\"g\"\n", "")
    toml("instance_unknown_group", grp + "\n[[shapes]]\ntype = \"instance\"\ngroup = @@\"h\"\n", "")
    toml("instance_singular", grp + "\n[[shapes]]\ntype = \"instance\"\ngroup = \"g\"\ntransform = @@[{ scale = [1, 0, 1] }]\n", "")
    toml("instance_with_material", grp + "\n[materials.m]\ntype = \"diffuse\"\n\n[[shapes]]\ntype = \"instance\"\ngroup = \"g\"\nmaterial = @@\"m\"\n", "")
    toml("group_plane", "{CAM}\n[[groups]]\nid = \"g\"\n\n[[groups.shapes]]\ntype = @@\"plane\"\n", "")
    toml("group_emitter", "{CAM}\n[materials.lamp]\ntype = \"diffuse\"\nemission = [1, 1, 1]\n\n[[groups]]\nid = \"g\"\n\n[[groups.shapes]]\ntype = @@\"sphere\"\nmaterial = \"lamp\"\n", "")
    toml("group_instance", grp + "\n[[groups.shapes]]\ntype = @@\"instance\"\ngroup = \"g\"\n", "")
    # files in the mesh/texture folders that must exist: a folder named like a mesh
    os.makedirs(os.path.join(ROOT, "toml", "folder.obj"), exist_ok=True)
    write("toml", "folder.obj/.keep", b"")


# ---------------------------------------------------------------- Mitsuba XML scenes
def xml_cases():
    # the document
    scene("xml", "not_xml", "xml", "@@hello, this is not a scene\n", "")
    scene("xml", "no_root", "xml", "<!-- nothing -->@@\n", "")
    scene("xml", "unclosed", "xml", '<scene version="3.0.0">\n' + SENSOR + "\n" + SPHERE_X + "@@\n", "")
    scene("xml", "mismatched_tag", "xml", '<scene version="3.0.0">\n' + SENSOR + '\n    <shape type="sphere">\n    @@</bsdf>\n</scene>\n', "")
    scene("xml", "root_not_scene", "xml", '@@<shape type="sphere"/>\n', "")
    scene("xml", "no_version", "xml", "@@<scene>\n" + SENSOR + "\n" + SPHERE_X + "\n</scene>\n", "")
    scene("xml", "bad_version", "xml", '<scene version="@@three">\n' + SENSOR + "\n" + SPHERE_X + "\n</scene>\n", "")
    scene("xml", "two_roots", "xml", '<scene version="3.0.0">\n' + SENSOR + "\n</scene>\n@@<scene version=\"3.0.0\"/>\n", "")
    scene("xml", "attribute_twice", "xml", '<scene version="3.0.0">\n' + SENSOR + '\n    <shape type="sphere" @@type="cube"/>\n</scene>\n', "")
    scene("xml", "multibyte_syntax_error", "xml", '<scene version="3.0.0">\n    <shape type=@@\u00e9/>\n</scene>\n', "")
    scene("xml", "invalid_utf8", "xml", '<scene version="3.0.0">\n    <shape type="sph@@', "", raw_tail=b'\xffere"/>\n</scene>\n')
    scene("xml", "entity_unknown", "xml", '<scene version="3.0.0">\n    <shape type="sphere@@&bogus;"/>\n</scene>\n', "")
    scene("xml", "doctype_entities", "xml", '@@<!DOCTYPE scene [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;"><!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;"><!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;"><!ENTITY e "&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;"><!ENTITY f "&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;">]>\n<scene version="3.0.0">\n    <string name="x" value="&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;"/>\n</scene>\n', "")
    # elements and plugins
    xml("unknown_element", "{SENSOR}\n    @@<teapot/>\n{SPHERE}", "")
    xml("unknown_shape", "{SENSOR}\n    <shape type=\"@@teapot\"/>", "")
    xml("unknown_bsdf", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"@@velvet\"/></shape>", "")
    xml("unknown_emitter", "{SENSOR}\n{SPHERE}\n    <emitter type=\"@@laser\"/>", "")
    xml("unknown_integrator", "    <integrator type=\"@@bdpt\"/>\n{SENSOR}\n{SPHERE}", "")
    xml("unknown_sensor", "    <sensor type=\"@@radiancemeter\"/>\n{SPHERE}", "")
    xml("unknown_sampler", "    <sensor type=\"perspective\"><sampler type=\"@@halton\"/></sensor>\n{SPHERE}", "")
    xml("unknown_film", "    <sensor type=\"perspective\"><film type=\"@@specfilm\"/></sensor>\n{SPHERE}", "")
    xml("unknown_rfilter", "    <sensor type=\"perspective\"><film type=\"hdrfilm\"><rfilter type=\"@@sinc\"/></film></sensor>\n{SPHERE}", "")
    xml("unknown_texture", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"diffuse\"><texture type=\"@@noise\" name=\"reflectance\"/></bsdf></shape>", "")
    xml("unknown_parameter", "{SENSOR}\n    <shape type=\"sphere\">@@<float name=\"size\" value=\"1\"/></shape>", "")
    xml("shape_without_type", "{SENSOR}\n    @@<shape/>", "")
    xml("float_without_name", "{SENSOR}\n    <shape type=\"sphere\">@@<float value=\"1\"/></shape>", "")
    xml("float_without_value", "{SENSOR}\n    <shape type=\"sphere\">@@<float name=\"radius\"/></shape>", "")
    xml("parameter_twice", "{SENSOR}\n    <shape type=\"sphere\"><float name=\"radius\" value=\"1\"/>@@<float name=\"radius\" value=\"2\"/></shape>", "")
    xml("text_content", "{SENSOR}\n    <shape type=\"sphere\">@@radius 2</shape>", "")
    xml("film_twice", "    <sensor type=\"perspective\"><film type=\"hdrfilm\"/>@@<film type=\"hdrfilm\"/></sensor>\n{SPHERE}", "")
    xml("pixel_format_unknown", "    <sensor type=\"perspective\"><film type=\"hdrfilm\"><string name=\"pixel_format\" value=\"@@cmyk\"/></film></sensor>\n{SPHERE}", "")
    # numbers
    num = "{SENSOR}\n    <shape type=\"sphere\"><float name=\"radius\" value=\"@@%s\"/></shape>"
    for case, value in [("nan", "nan"), ("inf", "inf"), ("minus_inf", "-inf"), ("word", "big"), ("two_points", "1.0.0"),
                        ("empty", ""), ("zero", "0"), ("negative", "-1"), ("overflow", "1e39"), ("hex", "0x10"), ("comma", "1,5")]:
        xml(f"radius_{case}", num % value, "")
    spp = "    <sensor type=\"perspective\"><sampler type=\"independent\"><integer name=\"sample_count\" value=\"@@%s\"/></sampler></sensor>\n{SPHERE}"
    for case, value in [("2_32", "4294967296"), ("2_32_plus_1", "4294967297"), ("1e12", "1000000000000"), ("1e12_float", "1e12"),
                        ("negative", "-4"), ("float", "4.5"), ("beyond_i64", "99999999999999999999"), ("plus_sign_word", "+four")]:
        xml(f"spp_{case}", spp % value, "")
    xml("seed_negative", "    <sensor type=\"perspective\"><sampler type=\"independent\"><integer name=\"seed\" value=\"@@-1\"/></sampler></sensor>\n{SPHERE}", "")
    xml("seed_2_64", "    <sensor type=\"perspective\"><sampler type=\"independent\"><integer name=\"seed\" value=\"@@18446744073709551616\"/></sampler></sensor>\n{SPHERE}", "")
    film = "    <sensor type=\"perspective\"><film type=\"hdrfilm\"><integer name=\"width\" value=\"@@%s\"/></film></sensor>\n{SPHERE}"
    for case, value in [("2_32_plus_32", "4294967328"), ("negative", "-8")]:
        xml(f"width_{case}", film % value, "")
    # a size the film cannot have is refused at the film
    film = "    <sensor type=\"perspective\">@@<film type=\"hdrfilm\"><integer name=\"width\" value=\"%s\"/></film></sensor>\n{SPHERE}"
    for case, value in [("zero", "0"), ("65537", "65537")]:
        xml(f"width_{case}", film % value, "")
    xml("max_depth_2_32_plus_1", "    <integrator type=\"path\"><integer name=\"max_depth\" value=\"@@4294967297\"/></integrator>\n{SENSOR}\n{SPHERE}", "")
    xml("max_depth_minus_2", "    <integrator type=\"path\"><integer name=\"max_depth\" value=\"@@-2\"/></integrator>\n{SENSOR}\n{SPHERE}", "")
    xml("boolean_maybe", "{SENSOR}\n    <shape type=\"sphere\"><boolean name=\"flip_normals\" value=\"@@maybe\"/></shape>", "")
    # vectors and colours
    xml("point_4", "{SENSOR}\n    <shape type=\"sphere\"><point name=\"center\" value=\"@@1, 2, 3, 4\"/></shape>", "")
    xml("point_2", "{SENSOR}\n    <shape type=\"sphere\"><point name=\"center\" value=\"@@1, 2\"/></shape>", "")
    xml("point_attribute_word", "{SENSOR}\n    <shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"@@up\" z=\"0\"/></shape>", "")
    xml("point_nan", "{SENSOR}\n    <shape type=\"sphere\">@@<point name=\"center\" value=\"0, nan, 0\"/></shape>", "")
    xml("rgb_4", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"@@0.5, 0.5, 0.5, 1\"/></bsdf></shape>", "")
    xml("rgb_2", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"@@0.5, 0.5\"/></bsdf></shape>", "")
    xml("rgb_negative", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"@@-0.5, 0.5, 0.5\"/></bsdf></shape>", "")
    xml("rgb_inf", "{SENSOR}\n    <shape type=\"sphere\"><emitter type=\"area\"><rgb name=\"radiance\" value=\"@@inf, 1, 1\"/></emitter></shape>", "")
    xml("spectrum_bad", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"@@400:0.5, 500:x\"/></bsdf></shape>", "")
    xml("spectrum_unsorted", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"@@500:0.5, 400:0.5\"/></bsdf></shape>", "")
    xml("spectrum_negative_wavelength", "{SENSOR}\n{SPHERE}\n    <emitter type=\"constant\"><spectrum name=\"radiance\" value=\"@@-500:1, 600:1\"/></emitter>", "a spectrum's wavelengths must be positive nanometres and its values finite (at -500)")
    xml("spectrum_infinite_value", "{SENSOR}\n{SPHERE}\n    <emitter type=\"constant\"><spectrum name=\"radiance\" value=\"@@400:1, 600:inf\"/></emitter>", "a spectrum's wavelengths must be positive nanometres and its values finite (at 600)")
    # wrong types
    xml("type_float_for_integer", "    <sensor type=\"perspective\"><sampler type=\"independent\"><float name=\"sample_count\" value=\"@@4\"/></sampler></sensor>\n{SPHERE}", "")
    xml("type_string_for_float", "{SENSOR}\n    <shape type=\"sphere\"><string name=\"radius\" value=\"@@1\"/></shape>", "")
    xml("type_rgb_for_float", "{SENSOR}\n    <shape type=\"sphere\"><rgb name=\"radius\" value=\"@@1, 1, 1\"/></shape>", "")
    # a <point> where a colour is read is taken as one (TOML colours are arrays, too)
    # xml("type_point_for_colour", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"diffuse\">@@<point name=\"reflectance\" value=\"1, 1, 1\"/></bsdf></shape>", "")
    xml("bsdf_as_emitter", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"@@area\"/></shape>", "")
    # transforms
    tr = "{SENSOR}\n    <shape type=\"rectangle\"><transform name=\"to_world\">%s</transform></shape>"
    # a transform that is not invertible is refused at its <transform>
    trt = "{SENSOR}\n    <shape type=\"rectangle\">@@<transform name=\"to_world\">%s</transform></shape>"
    xml("scale_zero", trt % "<scale value=\"0\"/>", "")
    xml("scale_zero_axis", trt % "<scale x=\"1\" y=\"0\"/>", "")
    xml("scale_zero_light", "{SENSOR}\n    <shape type=\"rectangle\">@@<transform name=\"to_world\"><scale x=\"0\"/></transform><emitter type=\"area\"/></shape>", "")
    xml("matrix_15", tr % "<matrix value=\"@@1 0 0 0 0 1 0 0 0 0 1 0 0 0 0\"/>", "")
    xml("matrix_zero", trt % "<matrix value=\"0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\"/>", "")
    xml("matrix_singular", trt % "<matrix value=\"1 0 0 0 0 1 0 0 1 1 0 0 0 0 0 1\"/>", "")
    xml("matrix_nan", trt % "<matrix value=\"1 0 0 0 0 1 0 0 0 0 1 nan 0 0 0 1\"/>", "")
    xml("lookat_same_points", "    <sensor type=\"perspective\"><transform name=\"to_world\">@@<lookat origin=\"1, 1, 1\" target=\"1, 1, 1\"/></transform></sensor>\n{SPHERE}", "")
    xml("lookat_up_parallel", "    <sensor type=\"perspective\"><transform name=\"to_world\">@@<lookat origin=\"0, 0, 5\" target=\"0, 0, 0\" up=\"0, 0, 1\"/></transform></sensor>\n{SPHERE}", "")
    xml("rotate_zero_axis", tr % "@@<rotate angle=\"30\"/>", "")
    xml("translate_word", tr % "<translate x=\"@@left\"/>", "")
    xml("transform_unknown_step", tr % "@@<shear value=\"1\"/>", "")
    xml("sphere_nonuniform", "{SENSOR}\n    <shape type=\"@@sphere\"><transform name=\"to_world\"><scale x=\"1\" y=\"2\" z=\"1\"/></transform></shape>", "")
    xml("rectangle_zero_area_light", "{SENSOR}\n    <shape type=\"rectangle\">@@<transform name=\"to_world\"><matrix value=\"1 1 0 0 1 1 0 0 0 0 1 0 0 0 0 1\"/></transform><emitter type=\"area\"/></shape>", "")
    xml("triangle_4_vertices", "{SENSOR}\n    <shape type=\"triangle\"><string name=\"vertices\" value=\"@@0 0 0 1 0 0 0 1 0 1 1 0\"/></shape>", "")
    # ids and references
    xml("ref_unknown", "{SENSOR}\n    <shape type=\"sphere\"><ref id=\"@@gold\"/></shape>", "")
    xml("ref_wrong_kind", "{SENSOR}\n    @@<texture type=\"checkerboard\" id=\"t\"/>\n    <shape type=\"sphere\"><ref id=\"t\"/></shape>", "")
    # Snell resolves ids over the whole document: a <ref> may come first
    # xml("ref_before_definition", "{SENSOR}\n    <shape type=\"sphere\">@@<ref id=\"m\"/></shape>\n    <bsdf type=\"diffuse\" id=\"m\"/>", "")
    xml("duplicate_id", "{SENSOR}\n    <bsdf type=\"diffuse\" id=\"m\"/>\n    <bsdf type=\"diffuse\" id=\"@@m\"/>\n    <shape type=\"sphere\"><ref id=\"m\"/></shape>", "")
    xml("ref_without_id", "{SENSOR}\n    <shape type=\"sphere\">@@<ref/></shape>", "")
    xml("blend_weight_2", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"@@2\"/><bsdf type=\"diffuse\"/><bsdf type=\"conductor\"/></bsdf></shape>", "weight must lie within [0, 1], not 2")
    # <ref>s that make a cycle, used or not, and a chain of them too deep (issue #19: each
    # overflowed the stack while the scene was built)
    xml("ref_self", "{SENSOR}\n    <bsdf type=\"twosided\" id=\"a\"><ref id=\"@@a\"/></bsdf>\n    <shape type=\"sphere\"><ref id=\"a\"/></shape>", "the <ref>s make a cycle: a -> a")
    xml("ref_cycle_unused", "{SENSOR}\n    <bsdf type=\"twosided\" id=\"a\"><ref id=\"b\"/></bsdf>\n    <bsdf type=\"twosided\" id=\"b\"><ref id=\"@@a\"/></bsdf>\n{SPHERE}", "the <ref>s make a cycle: a -> b -> a")
    # counted from the innermost (c200): the ref that names c72 makes 129 levels
    chain = "".join(f'    <bsdf type="twosided" id="c{i}"><ref id="{"@@" if i == 200 - 129 else ""}c{i + 1}"/></bsdf>\n' for i in range(200))
    xml("ref_chain_too_deep", "{SENSOR}\n" + chain + "    <bsdf type=\"diffuse\" id=\"c200\"/>\n{SPHERE}", "objects nested more than 128 deep through <ref>s")
    # reconstruction filters wider than Snell's 16 pixels (a tent of radius 1e9 panicked)
    for case, kind, name, value, limit in [("tent_radius_1e9", "tent", "radius", "1e9", "16"), ("tent_radius_17", "tent", "radius", "17", "16"), ("gaussian_stddev_1e6", "gaussian", "stddev", "1e6", "4")]:
        xml(f"rfilter_{case}", f'    <sensor type="perspective"><film type="hdrfilm"><rfilter type="{kind}"><float name="{name}" value="@@{value}"/></rfilter></film></sensor>\n{{SPHERE}}', f"{name} must be at most {limit}")
    # the plugin names the mesh format, whatever the file's extension (as in Mitsuba)
    write("xml", "triangle_for_ply.obj", TRI + "f 1 2 3\n")
    scene_pointing("xml", "ply_plugin_obj_file", "xml", '<scene version="3.0.0">\n' + SENSOR + '\n    <shape type="ply"><string name="filename" value="triangle_for_ply.obj"/></shape>\n</scene>\n', "triangle_for_ply.obj:1:1", "a PLY file starts with the line `ply`")
    xml("instance_unknown", "{SENSOR}\n    <shape type=\"instance\"><ref id=\"@@g\"/></shape>", "")
    xml("instance_of_bsdf", "{SENSOR}\n    @@<bsdf type=\"diffuse\" id=\"g\"/>\n    <shape type=\"instance\"><ref id=\"g\"/></shape>", "")
    xml("shapegroup_emitter", "{SENSOR}\n    <shape type=\"shapegroup\" id=\"g\"><shape type=\"sphere\">@@<emitter type=\"area\"/></shape></shape>", "")
    xml("twosided_three", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"@@twosided\"><bsdf type=\"diffuse\"/><bsdf type=\"diffuse\"/><bsdf type=\"diffuse\"/></bsdf></shape>", "")
    xml("twosided_empty", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"@@twosided\"/></shape>", "")
    xml("two_bsdfs_in_shape", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"diffuse\"/>@@<bsdf type=\"diffuse\"/></shape>", "")
    # parameters and defaults
    xml("undefined_parameter", "    <sensor type=\"perspective\"><sampler type=\"independent\"><integer name=\"sample_count\" value=\"@@$spp\"/></sampler></sensor>\n{SPHERE}", "")
    xml("default_without_value", "    @@<default name=\"spp\"/>\n{SENSOR}\n{SPHERE}", "")
    xml("default_bad_value", "    <default name=\"spp\" value=\"many\"/>\n    <sensor type=\"perspective\"><sampler type=\"independent\"><integer name=\"sample_count\" value=\"@@$spp\"/></sampler></sensor>\n{SPHERE}", "")
    # includes
    xml("include_missing", "{SENSOR}\n    <include filename=\"@@nowhere.xml\"/>", "")
    xml("include_self", "{SENSOR}\n    <include filename=\"@@include_self.xml\"/>", "")
    xml("include_without_filename", "{SENSOR}\n    @@<include/>", "")
    xml("path_missing", "    <path value=\"@@no_such_folder\"/>\n{SENSOR}\n{SPHERE}", "")
    inc = '<scene version="3.0.0">\n    <include filename="cycle_b.inc.xml"/>\n</scene>\n'
    write("xml", "cycle_a.inc.xml", inc)
    write("xml", "cycle_b.inc.xml", '<scene version="3.0.0">\n    <include filename="cycle_a.inc.xml"/>\n</scene>\n')
    global COUNT
    COUNT += 1
    write("xml", "include_cycle.xml", header("xml", "cycle_b.inc.xml:2:24", message_of("xml", "include_cycle", ""))
          + '<scene version="3.0.0">\n' + SENSOR + '\n    <include filename="cycle_a.inc.xml"/>\n</scene>\n')
    write("xml", "broken.inc.xml", '<scene version="3.0.0">\n    <shape type="sphere"><float name="radius" value="-2"/></shape>\n</scene>\n')
    COUNT += 1
    write("xml", "include_broken.xml", header("xml", "broken.inc.xml:2:54", message_of("xml", "include_broken", ""))
          + '<scene version="3.0.0">\n' + SENSOR + '\n    <include filename="broken.inc.xml"/>\n</scene>\n')
    write("xml", "bad_syntax.inc.xml", '<scene version="3.0.0">\n    <shape type="sphere">\n</scene>\n')
    COUNT += 1
    write("xml", "include_bad_syntax.xml", header("xml", "bad_syntax.inc.xml:3:1", message_of("xml", "include_bad_syntax", ""))
          + '<scene version="3.0.0">\n' + SENSOR + '\n    <include filename="bad_syntax.inc.xml"/>\n</scene>\n')
    # an included file whose root is not <scene> is included as that one element (as in
    # Mitsuba 3.9.1's parser)
    # meshes named by shapes
    xml("obj_missing", "{SENSOR}\n    <shape type=\"obj\"><string name=\"filename\" value=\"@@nowhere.obj\"/></shape>", "")
    xml("ply_missing", "{SENSOR}\n    <shape type=\"ply\"><string name=\"filename\" value=\"@@nowhere.ply\"/></shape>", "")
    xml("obj_no_filename", "{SENSOR}\n    <shape type=\"@@obj\"/>", "")
    xml("serialized_index_beyond", "{SENSOR}\n    <shape type=\"serialized\"><string name=\"filename\" value=\"@@../../meshes/two_meshes.serialized\"/><integer name=\"shape_index\" value=\"7\"/></shape>", "")
    xml("serialized_not_serialized", "{SENSOR}\n    <shape type=\"serialized\"><string name=\"filename\" value=\"@@no_root.xml\"/></shape>", "")
    xml("envmap_missing", "{SENSOR}\n{SPHERE}\n    <emitter type=\"envmap\"><string name=\"filename\" value=\"@@sky.exr\"/></emitter>", "")
    xml("texture_missing", "{SENSOR}\n    <shape type=\"sphere\"><bsdf type=\"diffuse\"><texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"@@nowhere.png\"/></texture></bsdf></shape>", "")


# ---------------------------------------------------------------- meshes
def mesh_case(folder, name, ext, data, message, fmt, where=None):
    """A mesh file with an error at its marker (text) or at FILE only, and a scene naming it."""
    global COUNT
    COUNT += 1
    if isinstance(data, str) and MARK in data:
        assert where is None
        body, line, col = locate(data)
        where = f"{name}.{ext}:{line}:{col}"
        data = body.encode()
    raw = data if isinstance(data, bytes) else data.encode()
    write(folder, f"{name}.{ext}", raw)
    if fmt == "xml":
        text = ('<scene version="3.0.0">\n' + SENSOR + f'\n    <shape type="{ext}"><string name="filename" value="{name}.{ext}"/></shape>\n</scene>\n')
        if where is None:
            where = f"{name}.xml:6:{text.splitlines()[4].index(name + '.' + ext) + 1}"
        write(folder, f"{name}.xml", header("xml", where, message_of(folder, name, message)) + text)
    else:
        text = CAM + f'\n[[shapes]]\ntype = "mesh"\nfile = "{name}.{ext}"\n'
        if where is None:
            where = f"{name}.toml:{text.count(chr(10)) + 1}:8"
        write(folder, f"{name}.toml", header("toml", where, message_of(folder, name, message)) + text)


TRI = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"


def obj_cases():
    o = lambda name, body, fmt="xml": mesh_case("obj", name, "obj", body, "", fmt)
    o("face_missing_vt", TRI + "f 1/@@5 2/5 3/5\n")
    o("face_missing_vn", TRI + "vn 0 0 1\nf 1//1 2//1 3//@@2\n", "toml")
    o("face_vt_none", TRI + "vt 0 0\nf 1/1 2/@@2 3/1\n")
    o("face_index_0", TRI + "f @@0 1 2\n")
    o("face_index_beyond", TRI + "f 1 2 @@4\n", "toml")
    o("face_index_negative_beyond", TRI + "f 1 2 @@-4\n")
    o("face_index_2_32_plus_1", TRI + "f 1 2 @@4294967297\n")
    o("face_index_beyond_i64", TRI + "f 1 2 @@99999999999999999999\n")
    o("face_2_vertices", TRI + "@@f 1 2\n")
    o("face_word", TRI + "f 1 @@two 3\n")
    o("face_four_slashes", TRI + "f 1 @@2/1/1/1 3\n")
    o("face_empty_vertex_index", TRI + "f 1 @@/1 3\n")
    o("vertex_2_numbers", "v 0 0 0\n@@v 1 0\nv 0 1 0\nf 1 2 3\n")
    o("vertex_5_numbers", "v 0 0 0\n@@v 1 0 0 1 1\nv 0 1 0\nf 1 2 3\n")
    o("vertex_nan", "v 0 0 0\nv 1 @@nan 0\nv 0 1 0\nf 1 2 3\n", "toml")
    o("vertex_inf", "v 0 0 0\nv 1 0 @@inf\nv 0 1 0\nf 1 2 3\n")
    o("vertex_overflow", "v 0 0 0\nv 1 0 @@1e999\nv 0 1 0\nf 1 2 3\n")
    o("vertex_word", "v 0 0 0\nv 1 @@zero 0\nv 0 1 0\nf 1 2 3\n")
    o("normal_nan", TRI + "vn @@nan nan nan\nf 1//1 2//1 3//1\n")
    o("normal_zero", TRI + "@@vn 0 0 0\nf 1//1 2//1 3//1\n")
    o("normal_2_numbers", TRI + "@@vn 0 1\nf 1//1 2//1 3//1\n")
    o("texcoord_inf", TRI + "vt 0 @@-inf\nf 1/1 2/1 3/1\n")
    o("texcoord_1_number", TRI + "@@vt 0\nf 1/1 2/1 3/1\n")
    # a file of no faces: most likely no OBJ file (a PLY file given to the obj plugin
    # rendered as an empty scene)
    o("no_faces", "@@v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    o("comments_only", "@@# nothing\n", "toml")
    o("ply_text", "@@" + PLY_HEAD + PLY_BODY)
    mesh_case("obj", "invalid_utf8", "obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \xff3\n", "", "xml", where="invalid_utf8.obj:4:7")
    mesh_case("obj", "binary_garbage", "obj", bytes(range(256)) * 4, "", "xml", where="binary_garbage.obj:2:118")


PLY_HEAD = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
PLY_BODY = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"


def ply_cases():
    p = lambda name, body, fmt="xml": mesh_case("ply", name, "ply", body, "", fmt)
    p("wrong_magic", "@@PLY\n" + PLY_HEAD[4:] + PLY_BODY)
    p("magic_only", "ply\n@@")
    p("format_unknown", "ply\n@@format ascii 2.0\n" + PLY_HEAD[21:] + PLY_BODY)
    p("format_middle_endian", "ply\n@@format binary_middle_endian 1.0\n" + PLY_HEAD[21:] + PLY_BODY)
    p("count_word", PLY_HEAD.replace("element vertex 3", "@@element vertex three") + PLY_BODY)
    p("count_negative", PLY_HEAD.replace("element vertex 3", "@@element vertex -1") + PLY_BODY)
    p("count_2_32", PLY_HEAD.replace("element vertex 3", "element vertex 4294967296") + PLY_BODY)
    p("count_2_32_plus_3", PLY_HEAD.replace("element vertex 3", "element vertex 4294967299") + PLY_BODY)
    p("property_type_unknown", PLY_HEAD.replace("property float y", "@@property float128 y") + PLY_BODY)
    p("property_before_element", "ply\nformat ascii 1.0\n@@property float x\nelement vertex 3\nend_header\n" + PLY_BODY)
    p("list_count_float", PLY_HEAD.replace("property list uchar int", "@@property list float int") + PLY_BODY)
    p("no_end_header", PLY_HEAD.replace("end_header\n", "") + "@@")
    p("no_positions", PLY_HEAD.replace("property float z", "property float w") + PLY_BODY)
    p("extra_value", PLY_HEAD + "0 0 0\n1 0 0 @@1\n0 1 0\n3 0 1 2\n", "toml")
    p("too_few_values", PLY_HEAD + "0 0 0\n1 0@@\n0 1 0\n3 0 1 2\n")
    p("word_value", PLY_HEAD + "0 0 0\n1 @@zero 0\n0 1 0\n3 0 1 2\n")
    p("nan_value", PLY_HEAD + "0 0 0\n1 0 0\n0 @@nan 0\n3 0 1 2\n", "toml")
    p("inf_value", PLY_HEAD + "0 0 0\n1 0 0\n0 1 @@inf\n3 0 1 2\n")
    p("overflow_value", PLY_HEAD + "0 0 0\n1 0 0\n0 1 @@1e999\n3 0 1 2\n")
    p("face_index_beyond", PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1 @@3\n")
    p("face_index_negative", PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 @@-1 2\n")
    p("face_2_vertices", PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n@@2 0 1\n")
    p("face_count_300", PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n@@300 0 1 2\n")
    p("face_list_short", PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1@@\n")
    p("face_index_2_32", PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1 @@4294967297\n")
    p("truncated", PLY_HEAD + "0 0 0\n1 0 0\n")
    p("normal_nan", PLY_HEAD.replace("property float z\n", "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n")
      + "0 0 0 0 0 1\n1 0 0 @@nan nan nan\n0 1 0 0 0 1\n3 0 1 2\n")
    p("normal_zero", PLY_HEAD.replace("property float z\n", "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n")
      + "0 0 0 0 0 1\n@@1 0 0 0 0 0\n0 1 0 0 0 1\n3 0 1 2\n")
    p("uchar_300", PLY_HEAD.replace("property float z\n", "property float z\nproperty uchar red\n") + "0 0 0 7\n1 0 0 @@300\n0 1 0 7\n3 0 1 2\n")
    mesh_case("ply", "invalid_utf8_header", "ply", b"ply\nformat ascii 1.0\ncomment caf\xe9\n" + PLY_HEAD[21:].encode() + PLY_BODY.encode(), "", "xml")
    head = PLY_HEAD.replace("ascii", "binary_little_endian").encode()
    mesh_case("ply", "binary_truncated", "ply", head + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\x03\x00", "", "xml")
    mesh_case("ply", "binary_index_beyond", "ply", head + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\x03" + struct.pack("<3i", 0, 1, 9), "", "xml")
    mesh_case("ply", "binary_nan", "ply", head + struct.pack("<9f", 0, 0, 0, 1, float("nan"), 0, 0, 1, 0) + b"\x03" + struct.pack("<3i", 0, 1, 2), "", "xml")
    # bytes after the last element are not read (as in Mitsuba)
    # mesh_case("ply", "binary_trailing", "ply", head + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\x03" + struct.pack("<3i", 0, 1, 2) + b"junk", "", "toml")


# ---------------------------------------------------------------- images
def png(width, height, rows=None, crc_ok=True):
    def chunk(kind, data):
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc if crc_ok else crc ^ 1)
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    raw = rows if rows is not None else b"".join(b"\x00" + b"\x80" * (3 * width) for _ in range(height))
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def png_rgba16(width, height):
    """A PNG header of RGBA at 16 bits (8 bytes a texel) with one byte of image data."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    ihdr = struct.pack(">IIBBBBB", width, height, 16, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\x00")) + chunk(b"IEND", b"")


def image_case(name, ext, data, fmt):
    """A texture file and a scene that names it: the error is at the name in the scene."""
    global COUNT
    COUNT += 1
    write("image", f"{name}.{ext}", data)
    file = f"{name}.{ext}"
    if fmt == "xml":
        line = f'    <shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="{file}"/></texture></bsdf></shape>'
        text = '<scene version="3.0.0">\n' + SENSOR + "\n" + line + "\n</scene>\n"
        where = f"{name}.xml:6:{line.index(file) + 1}"
    elif fmt == "envmap":
        line = f'    <emitter type="envmap"><string name="filename" value="{file}"/></emitter>'
        text = '<scene version="3.0.0">\n' + SENSOR + "\n" + SPHERE_X + "\n" + line + "\n</scene>\n"
        where = f"{name}.xml:7:{line.index(file) + 1}"
    else:
        text = CAM + f'\n[materials.m]\ntype = "diffuse"\nreflectance = {{ texture = "bitmap", filename = "{file}" }}\n' + SPHERE_T + 'material = "m"\n'
        where = f"{name}.toml:{CAM.count(chr(10)) + 5}:15"
    write("image", f"{name}.{fmt if fmt != 'envmap' else 'xml'}".replace(".envmap", ".xml"), header("xml" if fmt != "toml" else "toml", where, message_of("image", name, "")) + text)


def image_cases():
    write("image", "good.png", png(4, 3))
    image_case("png_text", "png", b"this is not a PNG image\n", "xml")
    image_case("png_empty", "png", b"", "toml")
    image_case("png_truncated", "png", png(4, 3)[:40], "xml")
    image_case("png_bad_crc", "png", png(4, 3, crc_ok=False), "xml")
    image_case("png_huge", "png", png(100000, 100000, rows=b"\x00"), "xml")
    # within the side limit, but 2.15 GB to decode: past the decoder's 2 GiB, before it
    # allocates (a few hundred bytes must not make Snell allocate gigabytes)
    image_case("png_decode_over_2_gib", "png", png_rgba16(16400, 16400), "xml")
    image_case("png_zero_width", "png", png(0, 3, rows=b""), "toml")
    image_case("png_short_data", "png", png(4, 3, rows=b"\x00\x80\x80"), "envmap")
    # a PNG named .jpg is read by its content
    # image_case("png_as_jpg", "jpg", png(4, 3), "xml")
    image_case("jpg_garbage", "jpg", b"\xff\xd8\xff\xe0garbage", "xml")
    image_case("hdr_garbage", "hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n\x02\x02", "envmap")
    image_case("bmp_unsupported", "bmp", b"BM" + b"\x00" * 60, "xml")
    exr = tiny_exr()
    image_case("exr_text", "exr", b"not an exr file\n", "envmap")
    image_case("exr_magic_only", "exr", exr[:4], "xml")
    image_case("exr_truncated_header", "exr", exr[:120], "toml")
    image_case("exr_truncated_pixels", "exr", exr[: len(exr) - 30], "envmap")
    big = bytearray(exr)
    at = big.index(b"dataWindow") + len(b"dataWindow\x00box2i\x00") + 4
    big[at + 8:at + 12] = struct.pack("<i", 0x7FFFFFF0)
    big[at + 12:at + 16] = struct.pack("<i", 0x7FFFFFF0)
    image_case("exr_huge_window", "exr", bytes(big), "xml")
    neg = bytearray(exr)
    neg[at + 8:at + 12] = struct.pack("<i", -5)
    image_case("exr_inverted_window", "exr", bytes(neg), "envmap")


def tiny_exr():
    """A 3 x 2 RGB float EXR, as Mitsuba 3.9.1 wrote it (kept in the corpus folder)."""
    with open(os.path.join(ROOT, "image", "tiny.exr.orig"), "rb") as f:
        return f.read()


if __name__ == "__main__":
    for folder in ["toml", "xml", "obj", "ply"]:
        shutil.rmtree(os.path.join(ROOT, folder), ignore_errors=True)
    for f in os.listdir(os.path.join(ROOT, "image")) if os.path.isdir(os.path.join(ROOT, "image")) else []:
        if f != "tiny.exr.orig":
            os.remove(os.path.join(ROOT, "image", f))
    toml_cases()
    xml_cases()
    obj_cases()
    ply_cases()
    image_cases()
    print(COUNT, "cases")
