"""Writes the JPEG seeds of the image_texture target (fuzz/seeds/image_texture/tiny_jpg, a 4x4
RGB gradient, and grey_jpg, a 3x2 grey image) with Mitsuba 3's Bitmap writer. As the target
reads its input, the first byte picks the extension: 3 is `jpg` (see
fuzz/fuzz_targets/image_texture.rs).

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 python3 fuzz/seeds/make_jpeg_seeds.py
"""

import os
import tempfile

import mitsuba as mi

mi.set_variant("scalar_rgb")
HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "image_texture")
JPG = bytes([3])


def write_seed(name, bitmap, quality):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "seed.jpg")
        bitmap.write(path, quality=quality)
        with open(path, "rb") as f:
            data = f.read()
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(JPG + data)


rgb = []
for y in range(4):
    for x in range(4):
        rgb += [x / 3, y / 3, 0.5]
gradient = mi.Bitmap(mi.TensorXf(rgb, shape=(4, 4, 3)))
write_seed("tiny_jpg", gradient.convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8, True), 90)
grey = mi.Bitmap(mi.TensorXf([0.3] * 6, shape=(2, 3, 1)))
write_seed("grey_jpg", grey.convert(mi.Bitmap.PixelFormat.Y, mi.Struct.Type.UInt8, True), 75)
