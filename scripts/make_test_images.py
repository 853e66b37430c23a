#!/usr/bin/env python3
"""Writes the images the parity scenes use: tests/scenes/checker.png (an sRGB texture) and
tests/scenes/sky.exr (a small latitude-longitude environment map with a bright sun).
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
