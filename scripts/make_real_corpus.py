#!/usr/bin/env python3
"""Writes the assets of the real-files corpus (tests/scenes/real/common/): meshes in the formats
and styles that scene files in the wild use, and their images.

  meshes/knot.serialized  Mitsuba's zlib mesh format, version 4, two meshes: a torus with normals
                          and uv (single precision) and an icosphere without (double
                          precision), with the table of mesh offsets at the end of the file
  meshes/pillar.ply       binary little-endian PLY: a hexagonal prism of triangles, a degenerate
                          face, uv as (s, t), vertex colours and a face property
  meshes/bowl.obj         OBJ with quads and a 24-gon, texture coordinates on some faces only,
                          o/g/usemtl lines and an mtllib that is not there (Mitsuba's OBJ reader
                          has no negative indices: tests cover those)
  textures/opacity.png    8-bit grey stripes (a mask's opacity)
  textures/glow.png       8-bit RGB (a textured area emitter)
  textures/sky.hdr        a Radiance RGBE latitude-longitude sky

Run: python3 scripts/make_real_corpus.py (needs numpy; no Mitsuba). The .serialized writer is
the test helper the corpus's serialized meshes come from (tests also write their own).
"""
import math
import os
import struct
import zlib

import numpy as np

root = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tests", "scenes", "real", "common")
os.makedirs(os.path.join(root, "meshes"), exist_ok=True)
os.makedirs(os.path.join(root, "textures"), exist_ok=True)


def torus(R=1.0, r=0.35, nu=144, nv=72):
    P, N, T, F = [], [], [], []
    for i in range(nu + 1):
        u = 2 * math.pi * i / nu
        for j in range(nv + 1):
            v = 2 * math.pi * j / nv
            c = [math.cos(u), math.sin(u), 0.0]
            n = [math.cos(v) * c[0], math.cos(v) * c[1], math.sin(v)]
            P.append([R * c[0] + r * n[0], R * c[1] + r * n[1], r * n[2]])
            N.append(n)
            T.append([i / nu, j / nv])
    for i in range(nu):
        for j in range(nv):
            a, b = i * (nv + 1) + j, (i + 1) * (nv + 1) + j
            F += [[a, b, b + 1], [a, b + 1, a + 1]]
    return np.array(P), np.array(N), np.array(T), np.array(F)


def icosahedron():
    t = (1 + 5 ** 0.5) / 2
    P = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
         [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    F = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6],
         [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
         [8, 6, 7], [9, 8, 1]]
    P = [list(np.array(p, float) / math.sqrt(1 + t * t)) for p in P]
    for _ in range(2):  # subdivided twice: 162 vertices, 320 faces
        mid, G = {}, []
        def m(a, b):
            k = (min(a, b), max(a, b))
            if k not in mid:
                c = np.array(P[a]) + np.array(P[b])
                P.append(list(c / np.linalg.norm(c)))
                mid[k] = len(P) - 1
            return mid[k]
        for a, b, c in F:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            G += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        F = G
    return np.array(P, float), np.array(F)


def serialized_mesh(name, P, F, N=None, T=None, double=False):
    """One mesh of a version 4 .serialized file: the uncompressed header, then the zlib stream."""
    flags = (0x0001 if N is not None else 0) | (0x0002 if T is not None else 0) | (0x2000 if double else 0x1000)
    fmt = "<%dd" if double else "<%df"
    body = struct.pack("<I", flags) + name.encode() + b"\0" + struct.pack("<QQ", len(P), len(F))
    for arr in (P, N, T):
        if arr is not None:
            flat = np.asarray(arr, float).ravel()
            body += struct.pack(fmt % len(flat), *flat)
    body += struct.pack("<%dI" % (3 * len(F)), *np.asarray(F).ravel())
    return struct.pack("<HH", 0x041C, 4) + zlib.compress(body)


def write_serialized(path, meshes):
    blob, offsets = b"", []
    for m in meshes:
        offsets.append(len(blob))
        blob += m
    blob += struct.pack("<%dQ" % len(offsets), *offsets) + struct.pack("<I", len(offsets))
    open(path, "wb").write(blob)


P, N, T, F = torus()
Pi, Fi = icosahedron()
write_serialized(os.path.join(root, "meshes", "knot.serialized"),
                 [serialized_mesh("torus", P, F, N, T), serialized_mesh("ico", Pi, Fi, double=True)])

# A hexagonal prism: six quad sides and two hexagonal caps, split into triangles, one
# degenerate face, (s, t) texture coordinates, vertex colours and a per-face flag.
verts, faces = [], []
for k in range(6):
    a = 2 * math.pi * k / 6
    for z in (0.0, 1.0):
        verts.append([0.5 * math.cos(a), 0.5 * math.sin(a), z, k / 6, z, 200, 100, 50])
for k in range(6):
    a, b = 2 * k, 2 * ((k + 1) % 6)
    faces.append([a, b, b + 1, a + 1])
faces.append([0, 2, 4, 6, 8, 10][::-1])  # bottom hexagon, facing -z
faces.append([1, 3, 5, 7, 9, 11])  # top hexagon
faces.append([0, 0, 2])  # degenerate: no area
faces = [[f[0], f[k - 1], f[k]] for f in faces for k in range(2, len(f))]  # Mitsuba's PLY reads triangles only
header = ("ply\nformat binary_little_endian 1.0\ncomment written by scripts/make_real_corpus.py\n"
          "element vertex %d\nproperty float x\nproperty float y\nproperty float z\nproperty float s\n"
          "property float t\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
          "element face %d\nproperty list uchar int vertex_indices\nproperty uchar flags\nend_header\n"
          % (len(verts), len(faces)))
data = header.encode()
for v in verts:
    data += struct.pack("<5f3B", *v)
for f in faces:
    data += struct.pack("<B%di" % len(f), len(f), *f) + struct.pack("<B", 1)
open(os.path.join(root, "meshes", "pillar.ply"), "wb").write(data)

# A bowl: rings of quads between three circles, and a 24-gon bottom without uv.
lines = ["# written by scripts/make_real_corpus.py", "mtllib missing.mtl", "o bowl", "g outside", "usemtl clay"]
n = 24
for ring, (rad, z) in enumerate([(0.3, 0.0), (0.6, 0.35), (0.75, 0.7)]):
    for k in range(n):
        a = 2 * math.pi * k / n
        lines.append("v %.6f %.6f %.6f" % (rad * math.cos(a), rad * math.sin(a), z))
        lines.append("vt %.6f %.6f" % (k / n, ring / 2))
for ring in range(2):
    for k in range(n):
        a, b = ring * n + k, ring * n + (k + 1) % n
        c, d = b + n, a + n
        lines.append("f " + " ".join("%d/%d" % (i + 1, i + 1) for i in (a, b, c, d)))
lines.append("g bottom")
lines.append("f " + " ".join(str(k + 1) for k in range(n)[::-1]))
open(os.path.join(root, "meshes", "bowl.obj"), "w").write("\n".join(lines) + "\n")


def write_png(path, img):
    """8-bit PNG (grey or RGB) with zlib, no dependency beyond the standard library."""
    h, w = img.shape[:2]
    c = 1 if img.ndim == 2 else img.shape[2]
    raw = b"".join(b"\0" + img[y].astype(np.uint8).tobytes() for y in range(h))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0 if c == 1 else 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
    open(path, "wb").write(png)


yy, xx = np.mgrid[0:16, 0:16]
write_png(os.path.join(root, "textures", "opacity.png"), np.where(((xx + yy) // 4) % 2 == 0, 255, 40))
glow = np.zeros((16, 16, 3))
glow[..., 0] = 255 * (xx / 15)
glow[..., 1] = 180
glow[..., 2] = 255 * (yy / 15)
write_png(os.path.join(root, "textures", "glow.png"), glow)


def write_hdr(path, img):
    """Radiance RGBE, uncompressed scanlines."""
    h, w, _ = img.shape
    out = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (h, w)
    m = img.max(-1)
    e = np.where(m > 1e-32, np.floor(np.log2(np.maximum(m, 1e-32))) + 1, 0)
    scale = np.where(m > 1e-32, 256.0 / np.exp2(e), 0)
    rgbe = np.concatenate([np.clip(img * scale[..., None], 0, 255), np.where(m > 1e-32, e + 128, 0)[..., None]], -1)
    open(path, "wb").write(out + rgbe.astype(np.uint8).tobytes())


H, W = 16, 32
sky = np.zeros((H, W, 3))
for y in range(H):
    theta = math.pi * (y + 0.5) / H
    for x in range(W):
        phi = 2 * math.pi * (x + 0.5) / W
        up = math.cos(theta)
        sky[y, x] = [0.3 + 0.5 * max(up, 0), 0.4 + 0.6 * max(up, 0), 0.7 + 0.9 * max(up, 0)] if up > 0 else [0.15, 0.12, 0.1]
        sky[y, x] *= 1.0 + 0.6 * math.cos(phi)
sky[3, 9] = [30.0, 26.0, 20.0]  # a small sun
write_hdr(os.path.join(root, "textures", "sky.hdr"), sky)
