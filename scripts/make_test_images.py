#!/usr/bin/env python3
"""Writes the images the parity scenes use: tests/scenes/checker.png (an sRGB texture) and
tests/scenes/sky.exr (a small latitude-longitude environment map with a bright sun), and
tests/scenes/bumps.png, normals.png (the bump- and normal-mapped scene's heights and normals).
Run once: python3 scripts/make_test_images.py (needs numpy and mitsuba for the writers).
Also tests/scenes/checker.jpg, the PNG as a JPEG, for the image reader's tests."""
import os

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")
root = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tests", "scenes")

# 32x32 texture: 4x4 tiles of distinct colors with a diagonal gradient, as 8-bit sRGB.
tex = np.zeros((32, 32, 3), np.float32)
colors = np.array([[0.9, 0.2, 0.1], [0.1, 0.7, 0.2], [0.2, 0.3, 0.9], [0.9, 0.85, 0.2]], np.float32)
for y in range(32):
    for x in range(32):
        c = colors[((x // 8) + 2 * (y // 8)) % 4]
        tex[y, x] = c * (0.55 + 0.45 * (x + y) / 62.0)
tex8 = mi.Bitmap((tex * 255 + 0.5).astype(np.uint8), mi.Bitmap.PixelFormat.RGB)
tex8.write(os.path.join(root, "checker.png"))
tex8.write(os.path.join(root, "checker.jpg"), quality=95)  # the same texture through libjpeg

# 64x32 sky: a blue gradient above the horizon, dark ground below, and a sun of radiance ~40
# at 50 degrees from the zenith (Mitsuba's envmap: +y up, u = atan2(x, -z) / 2 pi).
W, H = 64, 32
sky = np.zeros((H, W, 3), np.float32)
sun_theta, sun_phi = np.radians(50.0), np.radians(120.0)
sun = np.array([np.sin(sun_phi) * np.sin(sun_theta), np.cos(sun_theta), -np.cos(sun_phi) * np.sin(sun_theta)])
for y in range(H):
    theta = np.pi * y / (H - 1)
    for x in range(W):
        phi = 2 * np.pi * (x + 0.5) / W
        d = np.array([np.sin(phi) * np.sin(theta), np.cos(theta), -np.cos(phi) * np.sin(theta)])
        if theta < np.pi / 2:
            t = np.cos(theta)
            c = np.array([0.35, 0.55, 0.95]) * (0.6 + 0.6 * t) + np.array([0.4, 0.35, 0.3]) * (1 - t)
        else:
            c = np.array([0.18, 0.14, 0.10])
        c = c + np.array([40.0, 36.0, 30.0]) * np.exp(-(1 - np.dot(d, sun)) / 0.004)
        sky[y, x] = c
mi.Bitmap(sky).write(os.path.join(root, "sky.exr"))

# 64x64 heights and tangent-space normals for the bump- and normal-mapped parity scene
# (tests/scenes/bumped.xml), as 8-bit images read raw, as Blender's exporter writes its
# non-color textures: rounded bumps on a grid with a ridge, and the normals of tilted tiles.
N = 64
yy, xx = np.mgrid[0:N, 0:N].astype(np.float32)
h = 0.5 + 0.35 * np.sin(xx * 2 * np.pi / 16) * np.sin(yy * 2 * np.pi / 16) + 0.15 * np.cos((xx + 2 * yy) * 0.2)
h8 = (np.clip(h, 0, 1) * 255 + 0.5).astype(np.uint8)
mi.Bitmap(np.repeat(h8[:, :, None], 3, axis=2), mi.Bitmap.PixelFormat.RGB).write(os.path.join(root, "bumps.png"))
tile = (xx // 16 + 4 * (yy // 16)).astype(np.int32)
ang = tile * 2.4
tilt = 0.25 + 0.5 * ((tile * 7) % 5) / 4.0
nrm = np.stack([np.cos(ang) * tilt, np.sin(ang) * tilt, np.ones_like(ang)], axis=2)
nrm /= np.linalg.norm(nrm, axis=2, keepdims=True)
n8 = ((nrm * 0.5 + 0.5) * 255 + 0.5).astype(np.uint8)
mi.Bitmap(n8, mi.Bitmap.PixelFormat.RGB).write(os.path.join(root, "normals.png"))
