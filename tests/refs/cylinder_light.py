"""Mitsuba 3.9.1's render of tests/refs/cylinder_light.xml (an emissive cylinder lighting a
diffuse one, 256 spp): writes tests/refs/cylinder_light.exr, which tests/instancing.rs reads
(`a_cylinder_light_renders_as_mitsubas`). Run from tests/refs: python3 cylinder_light.py
"""
import mitsuba as mi

mi.set_variant("scalar_rgb")
scene = mi.load_file("cylinder_light.xml")
mi.util.write_bitmap("cylinder_light.exr", mi.render(scene, spp=256))
