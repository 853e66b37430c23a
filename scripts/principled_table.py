#!/usr/bin/env python3
"""Mitsuba 3's principled BSDF evaluated over a grid of its parameters and of direction pairs,
written to tests/data/principled/eval.txt: the values tests/test_bsdf.cpp
(Bsdf.PrincipledEvalEqualsMitsuba) compares rayfilm's principled_eval with, lobe by lobe; and
principledthin likewise, to thin_eval.txt (Bsdf.PrincipledThinEvalEqualsMitsuba).

    python3 -m pip install mitsuba==3.9.1 && python3 scripts/principled_table.py

Each line: the parameters (base_color r g b, roughness, anisotropic, metallic, spec_trans,
spec_tint, sheen, sheen_tint, clearcoat, clearcoat_gloss, flatness, eta), the incident
direction (Mitsuba's si.wi, rayfilm's wo), the sampled one, the mode (0 radiance,
1 importance), and Mitsuba's eval (f times the cosine) as r g b. A fixed seed draws the
directions; the parameter sets are each lobe alone at its ends and middle, and mixes.
"""
import os
import random

import mitsuba as mi

mi.set_variant("scalar_rgb")

NAMES = ["roughness", "anisotropic", "metallic", "spec_trans", "spec_tint", "sheen", "sheen_tint", "clearcoat",
         "clearcoat_gloss", "flatness"]
SETS = [
    # base_color, roughness, anisotropic, metallic, spec_trans, spec_tint, sheen, sheen_tint, clearcoat, gloss, flatness, eta
    ((0.8, 0.6, 0.4), 0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.5),
    ((0.8, 0.6, 0.4), 0.1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.5),
    ((0.8, 0.6, 0.4), 1.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.5),
    ((0.95, 0.64, 0.37), 0.35, 0.6, 1, 0, 0, 0, 0, 0, 0, 0, 1.5),
    ((0.8, 0.6, 0.4), 0.4, 0.8, 0.5, 0, 0.5, 0, 0, 0, 0, 0, 1.5),
    ((0.9, 0.95, 1.0), 0.2, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1.45),
    ((0.8, 0.6, 0.4), 0.5, 0.5, 0.2, 0.5, 0.3, 0.5, 0.5, 0.5, 0.5, 0.5, 1.5),
    ((0.7, 0.08, 0.05), 0.6, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1.5),
    ((0.7, 0.08, 0.05), 0.6, 0, 0, 0, 0, 0.8, 0.4, 1, 0.8, 0, 1.5),
    ((0.2, 0.5, 0.9), 0.5, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1.5),
    ((0.2, 0.5, 0.9), 0.7, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1.5),
    ((0.3, 0.3, 0.3), 0.3, 0, 0.2, 0, 0.7, 0, 0, 0, 0, 0.5, 1.8),
]


def direction(rng, lower):
    while True:
        v = [rng.uniform(-1, 1) for _ in range(3)]
        n = sum(x * x for x in v) ** 0.5
        if 0.05 < n <= 1:
            v = [x / n for x in v]
            if abs(v[2]) > 0.02 and (v[2] < 0) == lower:
                return v


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = os.path.join(root, "tests", "data", "principled", "eval.txt")
    rng = random.Random(7)
    lines = []
    for p in SETS:
        d = {"type": "principled", "base_color": {"type": "rgb", "value": list(p[0])}, "eta": p[11]}
        for name, v in zip(NAMES, p[1:11]):
            if v != 0:  # as the exporter and Mitsuba's get_flag: a zero leaves the lobe out
                d[name] = v
        bsdf = mi.load_dict(d)
        transmits = p[4] > 0
        for k in range(40):
            wi_lower = transmits and k % 4 == 3
            wi = direction(rng, wi_lower)
            wo = direction(rng, (k % 2 == 1) if transmits else False)
            for mode in (0, 1):
                ctx = mi.BSDFContext(mi.TransportMode.Radiance if mode == 0 else mi.TransportMode.Importance)
                si = mi.SurfaceInteraction3f()
                si.wi = mi.Vector3f(wi)
                si.n = mi.Normal3f(0, 0, 1)
                si.sh_frame = mi.Frame3f(si.n)
                si.uv = mi.Point2f(0.5, 0.5)
                f = bsdf.eval(ctx, si, mi.Vector3f(wo))
                vals = list(p[0]) + list(p[1:])
                lines.append(" ".join(f"{x:.9g}" for x in vals + wi + wo + [mode] + [f[0], f[1], f[2]]))
    with open(out, "w") as fh:
        fh.write("# Mitsuba %s scalar_rgb principled eval (scripts/principled_table.py)\n" % mi.__version__)
        fh.write("\n".join(lines) + "\n")
    print(len(lines), "values to", out)


THIN_NAMES = ["roughness", "anisotropic", "spec_trans", "spec_tint", "sheen", "sheen_tint", "flatness", "diff_trans"]
THIN_SETS = [
    # base_color, roughness, anisotropic, spec_trans, spec_tint, sheen, sheen_tint, flatness, diff_trans, eta
    ((0.8, 0.6, 0.4), 0.5, 0, 0, 0, 0, 0, 0, 0, 1.5),
    ((0.8, 0.6, 0.4), 0.1, 0, 0.5, 0, 0, 0, 0, 0, 1.5),
    ((0.9, 0.95, 1.0), 0.2, 0, 1, 0, 0, 0, 0, 0, 1.45),
    ((0.3, 0.7, 0.2), 0.6, 0, 0, 0, 0, 0, 0, 1.0, 1.5),
    ((0.3, 0.7, 0.2), 0.6, 0, 0, 0, 0, 0, 0, 2.0, 1.5),
    ((0.7, 0.08, 0.05), 0.6, 0, 0, 0, 1, 1, 0, 0, 1.5),
    ((0.2, 0.5, 0.9), 0.7, 0, 0, 0, 0, 0, 1, 0, 1.5),
    ((0.8, 0.6, 0.4), 0.4, 0.7, 0.6, 0.5, 0, 0, 0, 0, 1.5),
    ((0.8, 0.6, 0.4), 0.5, 0.5, 0.5, 0.3, 0.5, 0.5, 0.5, 0.8, 1.3),
    ((0.6, 0.6, 0.3), 0.3, 0, 0.8, 1, 0, 0, 0, 0.4, 2.0),
]


def thin():
    """principledthin (Bsdf.PrincipledThinEvalEqualsMitsuba): each line the parameters
    (base_color r g b, roughness, anisotropic, spec_trans, spec_tint, sheen, sheen_tint,
    flatness, diff_trans, eta), si.wi, the other direction, and Mitsuba's eval as r g b. The
    BSDF has no inside: both directions are drawn from both sides."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = os.path.join(root, "tests", "data", "principled", "thin_eval.txt")
    rng = random.Random(11)
    lines = []
    for p in THIN_SETS:
        d = {"type": "principledthin", "base_color": {"type": "rgb", "value": list(p[0])}, "eta": p[9]}
        for name, v in zip(THIN_NAMES, p[1:9]):
            if v != 0:
                d[name] = v
        bsdf = mi.load_dict(d)
        for k in range(40):
            wi = direction(rng, k % 4 == 3)
            wo = direction(rng, k % 2 == 1)
            si = mi.SurfaceInteraction3f()
            si.wi = mi.Vector3f(wi)
            si.n = mi.Normal3f(0, 0, 1)
            si.sh_frame = mi.Frame3f(si.n)
            si.uv = mi.Point2f(0.5, 0.5)
            f = bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(wo))
            vals = list(p[0]) + list(p[1:])
            lines.append(" ".join(f"{x:.9g}" for x in vals + wi + wo + [f[0], f[1], f[2]]))
    with open(out, "w") as fh:
        fh.write("# Mitsuba %s scalar_rgb principledthin eval (scripts/principled_table.py)\n" % mi.__version__)
        fh.write("\n".join(lines) + "\n")
    print(len(lines), "values to", out)


if __name__ == "__main__":
    main()
    thin()
