#!/usr/bin/env python3
"""Renders the parity scenes (tests/scenes/*.xml, tests/scenes/real/*.xml) with Mitsuba 3 into reference
EXRs (tests/data/mitsuba/NAME.exr, real_NAME.exr) that tests/test_scene_files.cpp compares rayfilm
against.

Mitsuba's scalar_rgb variant, the scene's own independent sampler and filter, at
REFERENCE_SPP samples per pixel; the spp of each reference is kept in refs.json so that the test
knows the reference's noise level. Rerun after changing a parity scene:

    python3 -m pip install mitsuba && python3 scripts/render_mitsuba_refs.py [NAME ...]

With names, only those scenes are rendered (the others' entries in refs.json stay). The
teapot scene's mesh comes from rayfilm: build/tests/teapot_ply tests/scenes/teapot.ply; the
texture and environment images from scripts/make_test_images.py.
"""
import json
import os
import sys
import time

import mitsuba as mi

SCENES = ["cbox", "mirror", "meshes", "rough", "point", "spot", "sun", "dof", "teapot", "glass", "plastic",
          "textured", "envlit",
          # the real-files corpus (tests/scenes/real; its assets from scripts/make_real_corpus.py)
          "real/studio", "real/filter_tent", "real/filter_gaussian", "real/masked", "real/clipped", "real/sky"]
REFERENCE_SPP = 4096


def main():
    mi.set_variant("scalar_rgb")
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out_dir = os.path.join(root, "tests", "data", "mitsuba")
    os.makedirs(out_dir, exist_ok=True)
    meta_path = os.path.join(out_dir, "refs.json")
    names = sys.argv[1:] or SCENES
    for n in names:
        if n not in SCENES:
            sys.exit(f"unknown parity scene {n} (known: {' '.join(SCENES)})")
    meta = {"mitsuba": mi.__version__, "variant": "scalar_rgb", "scenes": {}}
    if sys.argv[1:] and os.path.exists(meta_path):
        with open(meta_path) as f:
            meta["scenes"] = json.load(f).get("scenes", {})
    for name in names:
        path = os.path.join(root, "tests", "scenes", name + ".xml")
        scene = mi.load_file(path, spp=REFERENCE_SPP)
        t0 = time.time()
        img = mi.render(scene, seed=12345)
        mi.Bitmap(img).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32).write(
            os.path.join(out_dir, name.replace("/", "_") + ".exr"))
        meta["scenes"][name] = {"spp": REFERENCE_SPP, "seconds": round(time.time() - t0, 1)}
        print(f"{name}: {time.time() - t0:.1f} s", file=sys.stderr)
    with open(meta_path, "w") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
