#!/usr/bin/env python3
"""check_layers.py SRC: imports go one way. Each directory of src/ is a layer, lowest first;
a file may include its own layer's headers and lower layers', never a higher one's (the
shared kernels' code, src/shared/, includes only itself; src/kernels/ only shared and kernels;
the front ends, app/ and python/, include the job and below, never each other).
Prints every include that runs upward and exits 1 if there is one."""
import os
import re
import sys

ORDER = ["shared", "util", "scene", "device", "film", "render", "mpi", "job", "app", "python"]
RANK = {d: i for i, d in enumerate(ORDER)}


def upward(src):
    bad = []
    for root, _, files in os.walk(src):
        for f in sorted(files):
            path = os.path.join(root, f)
            layer = os.path.relpath(path, src).split(os.sep)[0]
            if layer == "kernels":
                allowed = lambda d: d in ("shared", "kernels")
            elif layer in ("app", "python"):  # the two front ends: each over the job, neither over the other
                allowed = lambda d, me=layer: d not in RANK or d == me or RANK[d] <= RANK["job"]
            elif layer in RANK:
                allowed = lambda d, r=RANK[layer]: d not in RANK or RANK[d] <= r
            else:
                continue
            with open(path, encoding="utf-8", errors="replace") as fh:
                for n, line in enumerate(fh, 1):
                    m = re.match(r'\s*#\s*include\s+"([A-Za-z_]+)/', line)
                    if m and not allowed(m.group(1)):
                        bad.append(f"{path}:{n}: {layer} includes {m.group(1)}: {line.strip()}")
    return bad


def self_test():
    """The control: a tree with two upward includes and a downward one is caught twice."""
    import tempfile
    with tempfile.TemporaryDirectory() as t:
        for path, text in [("film/a.cpp", '#include "render/b.h"\n#include "util/c.h"\n'),
                           ("shared/d.h", '#include "util/e.h"\n'), ("render/b.h", '#include "film/a.h"\n')]:
            os.makedirs(os.path.join(t, os.path.dirname(path)), exist_ok=True)
            with open(os.path.join(t, path), "w") as fh:
                fh.write(text)
        found = upward(t)
        if len(found) != 2:
            print("the control tree gave", found)
            return 1
    return 0


def main(args):
    if self_test() != 0:
        return 1
    bad = upward(args[0] if args else "src")
    for b in bad:
        print(b)
    print(f"{len(bad)} includes run upward" if bad else "imports go one way")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
