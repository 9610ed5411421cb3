"""Checks that two checkpoints of the same case and step, written on different rank counts, hold
the same datasets and attributes bit for bit (io/checkpoint.hpp: the content does not depend on
the rank count). Only what must differ is skipped: the writer's rank count, the code version and
wall-clock times. Exit 0 when equal, 1 naming the first difference.

    /usr/bin/python3 compare_checkpoints.py A.h5 B.h5
"""
import sys

import h5py
import numpy as np

SKIP_ATTRIBUTES = {"ranks", "code_version", "wall_seconds", "stage_wall_seconds"}
SKIP_DATASETS = {"/case/completed_wall_seconds"}


def items(f):
    out = {}
    def visit(name, obj):
        out["/" + name] = obj
    f.visititems(visit)
    out["/"] = f
    return out


def main():
    a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
    ia, ib = items(a), items(b)
    if ia.keys() != ib.keys():
        sys.exit(f"objects differ: {sorted(set(ia) ^ set(ib))}")
    datasets = 0
    for name, oa in ia.items():
        ob = ib[name]
        for key in set(oa.attrs) | set(ob.attrs):
            if key in SKIP_ATTRIBUTES:
                continue
            if key not in oa.attrs or key not in ob.attrs or not np.array_equal(oa.attrs[key], ob.attrs[key]):
                sys.exit(f"{name} attribute {key} differs")
        if isinstance(oa, h5py.Dataset) and name not in SKIP_DATASETS:
            va, vb = oa[()], ob[()]
            # Bitwise: compare the bytes (so -0.0 != 0.0 and NaN payloads count).
            if va.dtype != vb.dtype or va.shape != vb.shape or va.tobytes() != vb.tobytes():
                sys.exit(f"dataset {name} differs ({va.shape} {va.dtype} vs {vb.shape} {vb.dtype})")
            datasets += 1
    print(f"{datasets} datasets and their attributes identical "
          f"(written on {a.attrs['ranks']} and {b.attrs['ranks']} ranks)")


main()
