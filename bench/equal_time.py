#!/usr/bin/env python3
"""Error at equal time: each integrator renders a scene for the same wall-clock budget, several
seeds, interleaved (seed by seed, so that a slow moment of a shared machine falls on all of
them), and its relative MSE against a reference is reported with the ratios between them. A
benchmark, not a test: its numbers depend on the machine and on what else it runs.

    PYTHONPATH=build/python python3 bench/equal_time.py [--scene tests/scenes/door.xml]
        [--reference tests/data/mitsuba/door.exr] [--seconds 3.6] [--seeds 5]
        [--integrators pt,ibpt,pssmlt,mmlt] [--device cpu] [--json out.json]

The relative MSE: the mean over pixels of (image - reference)^2 / (reference^2 + (0.1 m)^2),
channel-averaged, m the reference's mean (the floor keeps black pixels from dominating). Writes a table to
stdout and, with --json, the runs, medians and ratios with the machine's CPU and vector ISA.
"""
import argparse
import json
import os
import platform
import re
import statistics
import sys

import numpy as np

import rayfilm


def relative_mse(img, ref):
    a, r = np.asarray(img, np.float64).mean(axis=2), np.asarray(ref, np.float64).mean(axis=2)
    floor = 0.01 * r.mean() ** 2
    return float(np.mean((a - r) ** 2 / (r * r + floor)))


def cpu():
    name, isa = platform.processor() or "unknown", set()
    try:
        with open("/proc/cpuinfo") as f:
            text = f.read()
        m = re.search(r"^model name\s*:\s*(.*)$", text, re.M)
        name = m.group(1).strip() if m else name
        isa = set(re.findall(r"\b(avx512[a-z_0-9]*|avx2)\b", text))
    except OSError:
        pass
    return {"model": name, "isa": sorted(isa), "cores": os.cpu_count()}


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", default=os.path.join(root, "tests/scenes/door.xml"))
    ap.add_argument("--reference", default=os.path.join(root, "tests/data/mitsuba/door.exr"))
    ap.add_argument("--seconds", type=float, default=3.6)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--integrators", default="pt,ibpt,pssmlt,mmlt")
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--json")
    a = ap.parse_args()
    if a.seconds <= 0 or a.seeds < 1:
        sys.exit("equal_time: --seconds must be positive and --seeds at least 1")
    # the output may not be a file the benchmark reads (the scene, the reference)
    if a.json and os.path.exists(a.json):
        for path in (a.scene, a.reference):
            if os.path.exists(path) and os.path.samefile(a.json, path):
                sys.exit(f"equal_time: --json {a.json} is the file {path} that the benchmark reads")
    ref = rayfilm.read(a.reference)
    scene = rayfilm.load_file(a.scene)
    names = a.integrators.split(",")
    runs = {n: [] for n in names}
    for seed in range(a.seeds):
        for n in names:
            # far more samples than the budget allows: the time stops each render
            img = rayfilm.render(scene, integrator=n, spp=1_000_000, time=a.seconds, seed=20 + seed, device=a.device)
            if img.shape != ref.shape:
                sys.exit(f"equal_time: the image is {img.shape[1]}x{img.shape[0]}, the reference "
                         f"{ref.shape[1]}x{ref.shape[0]}")
            s = img.summary
            runs[n].append({"seed": 20 + seed, "relative_mse": relative_mse(img, ref),
                            "seconds": s.get("seconds"), "samples": s.get("samples")})
    med = {n: statistics.median(r["relative_mse"] for r in runs[n]) for n in names}
    ratios = {f"{o}/{n}": med[o] / med[n] for n in names for o in names if o != n and med[n] > 0}
    print(f"equal time: {os.path.basename(a.scene)}, {a.seconds} s each, {a.seeds} seeds, device {a.device}")
    print(f"{'integrator':12} {'rel. MSE (median)':>18} {'min':>10} {'max':>10} {'samples (median)':>17}")
    for n in names:
        e = [r["relative_mse"] for r in runs[n]]
        samples = statistics.median(r["samples"] or 0 for r in runs[n])
        print(f"{n:12} {med[n]:18.4g} {min(e):10.4g} {max(e):10.4g} {samples:17.4g}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"scene": a.scene, "reference": a.reference, "seconds": a.seconds, "device": a.device,
                       "cpu": cpu(), "runs": runs, "median_relative_mse": med, "ratios": ratios}, f, indent=1)


if __name__ == "__main__":
    main()
