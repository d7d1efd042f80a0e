#!/usr/bin/env python3
"""Renders the references of tests/aov.rs with Mitsuba 3.9.1's aov integrator (scalar_rgb), from
tests/refs/aov.xml, and writes them beside it as Mitsuba's film writes them (the film's own
bitmap: R G B, the nested integrators' RGBA, then the AOVs):

    python3 tests/refs/aov_reference.py

- aov_centre.exr: 1 sample a pixel at the pixel centre (a stratified sampler without jitter), box
  filter: every AOV is that of the ray through the centre, deterministic;
- aov_box.exr: 64 independent samples a pixel, box filter;
- aov_gaussian.exr: 64 independent samples a pixel, Gaussian filter (stddev 0.5), splatted;
- aov_channels.txt: the film's channel names in its order (the EXR sorts them by name);
- aov_albedo.exr: the albedo AOV of aov_albedo.xml (rough conductor and dielectric) at the
  pixel centres.
"""
import os

import mitsuba as mi

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "aov.xml")


def render(name, text, **params):
    # written beside the scene, so that the mesh's relative path resolves the same way
    tmp = os.path.join(HERE, f".{name}.tmp.xml")
    with open(tmp, "w") as f:
        f.write(text)
    try:
        scene = mi.load_file(tmp, **params)
    finally:
        os.remove(tmp)
    mi.render(scene, seed=0)
    film = scene.sensors()[0].film()
    bitmap = film.bitmap()
    bitmap.write(os.path.join(HERE, f"{name}.exr"))
    print(name, bitmap.width(), bitmap.height())
    return [f.name for f in bitmap.struct_()]


def main():
    mi.set_variant("scalar_rgb")
    with open(SCENE) as f:
        text = f.read()
    count = '<integer name="sample_count" value="$spp"/>'
    assert count in text
    centre = text.replace(count, count + '\n            <boolean name="jitter" value="false"/>')
    names = render("aov_centre", centre, spp="1", sampler="stratified", filter="box")
    render("aov_box", text, spp="64", sampler="independent", filter="box")
    render("aov_gaussian", text, spp="64", sampler="independent", filter="gaussian")
    with open(os.path.join(HERE, "aov_channels.txt"), "w") as f:
        f.write("\n".join(names) + "\n")
    with open(os.path.join(HERE, "aov_albedo.xml")) as f:
        albedo = f.read()
    one = '<integer name="sample_count" value="1"/>'
    assert one in albedo
    render("aov_albedo", albedo.replace(one, one + '<boolean name="jitter" value="false"/>'))


if __name__ == "__main__":
    main()
