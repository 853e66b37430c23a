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

Beside each reference, NAME.var.exr holds the reference's own variance: one channel Y, per
pixel the variance of the reference's channel mean (R + G + B) / 3, estimated from VARIANCE_SEEDS
independent renders of VARIANCE_SPP samples per pixel each (the spread of those renders'
pixels, scaled to the reference's sample count: the variance of a mean of N samples is the
per-sample variance over N). The parity tests' two-sample statistic takes it as the
reference's side. `--variance-only` renders these alone, for references that exist.
"""
import json
import os
import sys
import time

import mitsuba as mi

SCENES = ["cbox", "mirror", "meshes", "rough", "point", "spot", "sun", "dof", "teapot", "glass", "plastic",
          "textured", "envlit",
          # Mitsuba's principled BSDF as Blender's exporter writes it
          "principled",
          # bump and normal maps, as the exporter writes them
          "bumped",
          # blendbsdf (with a null part, a textured weight, under a bump map), twosided of two
          "blended",
          # principledthin
          "thin",
          # a crop window and a principal point offset (Blender's camera shift)
          "framed",
          # the real-files corpus (tests/scenes/real; its assets from scripts/make_real_corpus.py)
          "real/studio", "real/filter_tent", "real/filter_gaussian", "real/masked", "real/clipped", "real/sky",
          # difficult visibility, for the Metropolis integrators (tests/test_integrators.cpp)
          "door"]
REFERENCE_SPP = 4096
# Scenes whose path-traced reference needs far more samples: rendered with the vectorized
# variant in passes of PASS_SPP (one pass of all of them would not fit in memory), averaged.
OVERRIDES = {"door": {"variant": "llvm_ad_rgb", "spp": 262144}}
PASS_SPP = 8192
VARIANCE_SEEDS = 16
VARIANCE_SPP = 64


def write_variance(scene_path, variant, ref_spp, out_path):
    """NAME.var.exr: the variance of the reference's pixel channel means (module docstring)."""
    import numpy as np

    mi.set_variant(variant)
    scene = mi.load_file(scene_path, spp=VARIANCE_SPP)
    runs = [np.asarray(mi.render(scene, seed=1000 + k), np.float64)[:, :, :3].mean(axis=2)
            for k in range(VARIANCE_SEEDS)]
    per_render = np.var(np.stack(runs), axis=0, ddof=1)  # of a VARIANCE_SPP-sample pixel
    var = (per_render * VARIANCE_SPP / ref_spp).astype(np.float32)
    mi.Bitmap(var[:, :, None], mi.Bitmap.PixelFormat.Y).write(out_path)


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out_dir = os.path.join(root, "tests", "data", "mitsuba")
    os.makedirs(out_dir, exist_ok=True)
    meta_path = os.path.join(out_dir, "refs.json")
    args = [a for a in sys.argv[1:] if a != "--variance-only"]
    variance_only = len(args) != len(sys.argv[1:])
    names = args or SCENES
    for n in names:
        if n not in SCENES:
            sys.exit(f"unknown parity scene {n} (known: {' '.join(SCENES)})")
    meta = {"mitsuba": mi.__version__, "variant": "scalar_rgb", "scenes": {}}
    if (args or variance_only) and os.path.exists(meta_path):
        with open(meta_path) as f:
            meta["scenes"] = json.load(f).get("scenes", {})
    for name in names:
        path = os.path.join(root, "tests", "scenes", name + ".xml")
        o = OVERRIDES.get(name, {})
        spp = o.get("spp", REFERENCE_SPP)
        stem = os.path.join(out_dir, name.replace("/", "_"))
        t0 = time.time()
        # scalar_rgb for every scene: the variant changes the speed, not the estimator
        write_variance(path, "scalar_rgb", spp, stem + ".var.exr")
        meta["scenes"].setdefault(name, {})["variance"] = {"seeds": VARIANCE_SEEDS, "spp": VARIANCE_SPP}
        print(f"{name}: variance, {time.time() - t0:.1f} s", file=sys.stderr)
        if variance_only:
            continue
        mi.set_variant(o.get("variant", "scalar_rgb"))
        t0 = time.time()
        if spp <= REFERENCE_SPP:
            img = mi.render(mi.load_file(path, spp=spp), seed=12345)
        else:
            scene = mi.load_file(path, spp=PASS_SPP)
            passes = spp // PASS_SPP
            img = None
            for k in range(passes):
                part = mi.TensorXf(mi.render(scene, seed=12345 + k)) / passes
                img = part if img is None else img + part
                print(f"{name}: pass {k + 1}/{passes}, {time.time() - t0:.0f} s", file=sys.stderr)
        mi.Bitmap(img).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32).write(
            stem + ".exr")
        meta["scenes"][name].update({"spp": spp, "seconds": round(time.time() - t0, 1)})
        if "variant" in o:
            meta["scenes"][name]["variant"] = o["variant"]
        print(f"{name}: {time.time() - t0:.1f} s", file=sys.stderr)
    with open(meta_path, "w") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
