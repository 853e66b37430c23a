#!/usr/bin/env python3
"""Mitsuba 3's bumpmap and normalmap evaluated at random surface points and direction pairs,
written to tests/data/maps/: the height and normal textures (EXR), the BSDFs as a scene file
(maps.xml, one rectangle per BSDF, in order) and eval.txt, the values tests/test_bsdf.cpp
(Bsdf.MapsEvalEqualMitsuba) compares rayfilm's perturbed shading (rf_bump.h) with.

    python3 -m pip install mitsuba==3.9.1 numpy && python3 scripts/map_table.py

Each line of eval.txt: the BSDF's index, the geometric normal, the shading normal, dp/du,
dp/dv, uv, the arriving direction (Mitsuba's si.wi, rayfilm's wo) and the evaluated one
(world), and Mitsuba's eval (f times the cosine, in the perturbed frame) as r g b. The
directions are drawn on the same side of the geometric and the shading normal (rayfilm refuses
the others before any BSDF is asked). A fixed seed draws everything.
"""
import math
import os
import random

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")

NESTED = {
    "diffuse": '<bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf>',
    "rough": '<bsdf type="roughconductor"><string name="distribution" value="ggx"/>'
             '<float name="alpha" value="0.3"/></bsdf>',
    "principled": '<bsdf type="principled"><rgb name="base_color" value="0.8, 0.3, 0.2"/>'
                  '<float name="roughness" value="0.4"/><float name="metallic" value="0.3"/>'
                  '<float name="clearcoat" value="0.5"/></bsdf>',
    "glass": '<bsdf type="roughdielectric"><string name="distribution" value="ggx"/>'
             '<float name="alpha" value="0.25"/></bsdf>',
}


def maps(nested):
    bump = ('<bsdf type="bumpmap"><texture type="bitmap" name="heights"><string name="filename" value="heights.exr"/>'
            '<boolean name="raw" value="true"/></texture><float name="scale" value="{s}"/>{n}</bsdf>')
    normal = ('<bsdf type="normalmap"><texture type="bitmap" name="normalmap">'
              '<string name="filename" value="normals.exr"/><boolean name="raw" value="true"/></texture>{n}</bsdf>')
    return [bump.format(s=0.05, n=nested), bump.format(s=0.3, n=nested), normal.format(n=nested)]


def bsdf_set():
    out = []
    for name in ("diffuse", "rough", "principled"):
        n = NESTED[name]
        for m in maps(n):
            out.append(m)  # one-sided
            out.append('<bsdf type="twosided">' + m + '</bsdf>')  # twosided outside the map
        for m in maps('<bsdf type="twosided">' + n + '</bsdf>'):
            out.append(m)  # twosided inside the map
    for m in maps(NESTED["glass"]):
        out.append(m)
    # Mitsuba's switches
    out.append(maps(NESTED["rough"])[1].replace('<float name="scale"',
                                                '<boolean name="flip_invalid_normals" value="false"/><float name="scale"'))
    out.append(maps(NESTED["rough"])[2].replace('<texture', '<boolean name="use_shadowing_function" value="false"/><texture', 1))
    # a normal map of one constant normal (Mitsuba cannot evaluate a checkerboard's eval_3)
    out.append('<bsdf type="normalmap"><rgb name="normalmap" value="0.7, 0.4, 0.85"/>' + NESTED["rough"] + '</bsdf>')
    out.append('<bsdf type="twosided"><bsdf type="normalmap"><rgb name="normalmap" value="0.3, 0.6, 0.9"/>'
               + NESTED["diffuse"] + '</bsdf></bsdf>')
    return out


def write_textures(d):
    n = 16
    y, x = np.mgrid[0:n, 0:n].astype(np.float32)
    h = 0.5 + 0.3 * np.sin(x * 0.9) * np.cos(y * 0.6) + 0.1 * np.sin(x * y * 0.37)
    mi.Bitmap(np.repeat(h[:, :, None], 3, axis=2).astype(np.float32)).write(os.path.join(d, "heights.exr"))
    rng = np.random.default_rng(3)
    t = rng.normal(0, 0.45, (n, n, 2)).astype(np.float32)
    t[0, 0] = (1.5, -1.2)  # strongly tilted texels
    t[3, 5] = (-2.5, 0.3)
    nz = np.ones((n, n, 1), np.float32)
    v = np.concatenate([t, nz], axis=2)
    v /= np.linalg.norm(v, axis=2, keepdims=True)
    mi.Bitmap((v * 0.5 + 0.5).astype(np.float32)).write(os.path.join(d, "normals.exr"))


def unit(v):
    l = math.sqrt(sum(x * x for x in v))
    return [x / l for x in v]


def dotv(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def rand_dir(rng):
    while True:
        v = [rng.uniform(-1, 1) for _ in range(3)]
        l = math.sqrt(dotv(v, v))
        if 0.05 < l <= 1:
            return [x / l for x in v]


def side_dir(rng, ng, ns, side):
    while True:
        w = rand_dir(rng)
        a, b = dotv(w, ng), dotv(w, ns)
        if a * side > 0.05 and b * side > 0.05:
            return w


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    d = os.path.join(root, "tests", "data", "maps")
    os.makedirs(d, exist_ok=True)
    write_textures(d)
    bsdfs = bsdf_set()
    with open(os.path.join(d, "maps.xml"), "w") as fh:
        fh.write("<!-- scripts/map_table.py: the BSDFs of eval.txt, one rectangle each, in order -->\n")
        fh.write('<scene version="3.0.0">\n  <sensor type="perspective"/>\n')
        for b in bsdfs:
            fh.write('  <shape type="rectangle">' + b + '</shape>\n')
        fh.write("</scene>\n")
    rng = random.Random(11)
    lines = []
    for k, b in enumerate(bsdfs):
        bsdf = mi.load_string(b.replace('value="heights.exr"', 'value="%s"' % os.path.join(d, "heights.exr"))
                              .replace('value="normals.exr"', 'value="%s"' % os.path.join(d, "normals.exr"))
                              .replace('<bsdf ', '<bsdf version="3.0.0" ', 1))
        transmits = "roughdielectric" in b
        for j in range(24):
            ng = rand_dir(rng)
            ns = unit([ng[i] + 0.35 * rng.uniform(-1, 1) for i in range(3)])
            a = unit(cross(ng, rand_dir(rng)))
            c = unit(cross(ng, a))
            dpdu = [rng.uniform(0.5, 2) * a[i] for i in range(3)]
            dpdv = [rng.uniform(0.5, 2) * (c[i] + rng.uniform(-0.5, 0.5) * a[i]) for i in range(3)]
            uv = [rng.uniform(0, 1.5), rng.uniform(0, 1.5)]
            side = 1 if j % 3 != 2 else -1  # a third of the hits on the back
            wo = side_dir(rng, ng, ns, side)
            wi = side_dir(rng, ng, ns, -side if transmits and j % 2 == 1 else side)
            si = mi.SurfaceInteraction3f()
            si.n = mi.Normal3f(ng)
            s = unit([dpdu[i] - ns[i] * dotv(ns, dpdu) for i in range(3)])
            fr = mi.Frame3f(mi.Vector3f(s), mi.Vector3f(cross(ns, s)), mi.Vector3f(ns))
            si.sh_frame = fr
            si.dp_du = mi.Vector3f(dpdu)
            si.dp_dv = mi.Vector3f(dpdv)
            si.uv = mi.Point2f(uv)
            si.wi = si.to_local(mi.Vector3f(wo))
            f = bsdf.eval(mi.BSDFContext(), si, si.to_local(mi.Vector3f(wi)))
            vals = [k] + ng + ns + dpdu + dpdv + uv + wo + wi + [f[0], f[1], f[2]]
            lines.append(" ".join(f"{x:.9g}" for x in vals))
    with open(os.path.join(d, "eval.txt"), "w") as fh:
        fh.write("# Mitsuba %s scalar_rgb bumpmap and normalmap eval (scripts/map_table.py)\n" % mi.__version__)
        fh.write("\n".join(lines) + "\n")
    print(len(bsdfs), "BSDFs,", len(lines), "values to", d)


if __name__ == "__main__":
    main()
