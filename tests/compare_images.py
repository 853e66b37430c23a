#!/usr/bin/env python3
"""Compares two PFM images rayfilm wrote (tests/split_test.sh).

--max-rel R: every pixel channel within R of the first image's value, relatively, and the same
    pixels zero in both: the bound for one render split differently (only the order of the
    float additions differs; every addend is non-negative, so sums do not cancel).
--max-relmse M: relative MSE (mean of (a-b)^2 / (a^2 + 1e-4)) at most M: for images whose paths
    were traced by different devices (their float rounding differs path by path).
Prints the numbers; exit 1 when a bound fails."""
import argparse
import sys

import numpy as np


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    channels = 3 if kind == b"PF" else 1
    return data.reshape(h, w, channels).astype(np.float64)


ap = argparse.ArgumentParser()
ap.add_argument("a")
ap.add_argument("b")
ap.add_argument("--max-rel", type=float)
ap.add_argument("--max-relmse", type=float)
args = ap.parse_args()
a, b = read_pfm(args.a), read_pfm(args.b)
if a.shape != b.shape:
    print(f"sizes differ: {a.shape} and {b.shape}")
    sys.exit(1)
pos = a > 0
rel = np.abs(a - b)[pos] / a[pos] if pos.any() else np.zeros(1)
zero_mismatch = int(((a == 0) != (b == 0)).sum())
relmse = float(np.mean((a - b) ** 2 / (a * a + 1e-4)))
print(f"means {a.mean():.6g} {b.mean():.6g}, max relative difference {rel.max():.3g}, "
      f"relative MSE {relmse:.3g}, pixels zero in one only {zero_mismatch}, bitwise equal {np.mean(a == b):.3f}")
ok = True
if args.max_rel is not None and (rel.max() > args.max_rel or zero_mismatch > 0):
    print(f"FAIL: max relative difference above {args.max_rel} (or zero pixels differ)")
    ok = False
if args.max_relmse is not None and relmse > args.max_relmse:
    print(f"FAIL: relative MSE above {args.max_relmse}")
    ok = False
sys.exit(0 if ok else 1)
