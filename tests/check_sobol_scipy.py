#!/usr/bin/env python3
"""Checks rayfilm's Sobol table against scipy.stats.qmc.Sobol (Joe-Kuo numbers, its own
implementation): every unscrambled point of the first N indices in all table dimensions.

SciPy emits points in Gray-code order: its n-th point is the direct-order point of index
n ^ (n >> 1). Usage: check_sobol_scipy.py PATH_TO_sobol_dump
"""
import subprocess
import sys

import numpy as np
from scipy.stats import qmc

N = 4096
DIMS = 128


def main():
    out = subprocess.run([sys.argv[1], str(N), str(DIMS)], check=True, capture_output=True, text=True).stdout
    ours = np.array([[int(v, 16) for v in line.split()] for line in out.splitlines()], dtype=np.uint64)
    assert ours.shape == (N, DIMS), ours.shape
    ref = qmc.Sobol(d=DIMS, scramble=False, bits=32).random(N)
    ref_bits = np.round(ref * 2.0**32).astype(np.uint64)
    gray = np.arange(N) ^ (np.arange(N) >> 1)
    mismatch = np.argwhere(ours[gray] != ref_bits)
    if mismatch.size:
        n, d = mismatch[0]
        print(f"FAIL: point {n} dim {d}: rayfilm {int(ours[gray[n], d]):08x} scipy {int(ref_bits[n, d]):08x} "
              f"({len(mismatch)} mismatches)")
        return 1
    print(f"ok: {N} points x {DIMS} dimensions equal SciPy's Sobol")
    return 0


if __name__ == "__main__":
    sys.exit(main())
