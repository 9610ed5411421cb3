#!/usr/bin/python3
"""Checks that a geogrid sheet's intact bonds carry the force of their stretch.

    sheet_bonds.py CONFIG RUN_DIR [--tolerance-mm T]
    sheet_bonds.py CONFIG FIRST.h5 LATER.h5 [...] [--tolerance-mm T]

A linear parallel bond's normal force is k̄n Ā times its stretch (MODELS.md b.2), so its implied
rest length L - Fn / (k̄n Ā) is the length it was made at, whatever happened since. This compares
the implied rest lengths of every bond intact in both checkpoints: with a run folder, its first
checkpoint that holds bonds and its newest one (run the case with a large `checkpoint_keep`).
k̄n Ā comes from the CONFIG's bond models and the pebble radii (bonded bodies are single spheres,
as a geogrid's are). A checkpoint's positions are one step ahead of its forces, so a vibrating
sheet shows a few µm. Prints one line per later checkpoint; exits 1 when a drift passes the
tolerance, 2 on bad input.
"""
import argparse
import math
import os
import sys
import tomllib

import h5py
import numpy as np


def fail(msg):
    print(f"sheet_bonds.py: {msg}", file=sys.stderr)
    sys.exit(2)


def bond_models(config):
    try:
        with open(config, "rb") as f:
            models = tomllib.load(f).get("bond_models", [])
    except (OSError, tomllib.TOMLDecodeError) as e:
        fail(f"{config}: {e}")
    if not models:
        fail(f"{config}: no [[bond_models]]")
    for k, m in enumerate(models):
        if "emod" not in m:
            fail(f"{config}: bond_models[{k}] ('{m.get('name', '?')}') has no emod")
    return models


def load(path, models):
    """Bond keys, states and implied rest lengths (m) of one checkpoint."""
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        fail(f"{path}: not a readable checkpoint ({e})")
    with f:
        if "bonds/key1" not in f or "bodies/gid" not in f:
            fail(f"{path}: no bonds/ or bodies/ datasets")
        gid = f["bodies/gid"][:]
        x = f["bodies/x"][:]
        radius = f["bodies/scale"][:] * f["templates/pebble_radius"][:][f["templates/pebble_first"][:][f["bodies/template"][:]]]
        order = np.argsort(gid)
        key1, key2 = f["bonds/key1"][:], f["bonds/key2"][:]
        body = lambda key: order[np.searchsorted(gid[order], key >> 16)]  # pebble key = gid << 16 | pebble
        i1, i2 = body(key1), body(key2)
        if len(key1) and (not np.array_equal(gid[i1], key1 >> 16) or not np.array_equal(gid[i2], key2 >> 16)):
            fail(f"{path}: a bond names a body the checkpoint does not hold")
        model = f["bonds/model"][:]
        if len(model) and model.max() >= len(models):
            fail(f"{path}: bond model {model.max()} but the config has {len(models)}")
        emod = np.array([m["emod"] for m in models])[model]
        rmul = np.array([m.get("radius_multiplier", 1.0) for m in models])[model]
        r1, r2 = radius[i1], radius[i2]
        kn_area = emod / (r1 + r2) * math.pi * (rmul * np.minimum(r1, r2)) ** 2  # eqs 11a, 12a
        length = np.linalg.norm(x[i2] - x[i1], axis=1)
        return {"step": int(f.attrs["step"]), "key": (key1, key2), "state": f["bonds/state"][:],
                "rest": length - f["bonds/fn"][:] / kn_area, "length": length}


def checkpoints_of(run_dir):
    folder = os.path.join(run_dir, "checkpoints")
    names = sorted(n for n in os.listdir(folder) if n.startswith("checkpoint_") and n.endswith(".h5")) \
        if os.path.isdir(folder) else []
    with_bonds = []
    for n in names:
        with h5py.File(os.path.join(folder, n), "r") as f:
            if "bonds/key1" in f and len(f["bonds/key1"]):
                with_bonds.append(os.path.join(folder, n))
    if len(with_bonds) < 2:
        fail(f"{run_dir}: fewer than two checkpoints with bonds in {folder}")
    return [with_bonds[0], with_bonds[-1]]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("config")
    ap.add_argument("paths", nargs="+", help="a run folder, or two or more checkpoints")
    ap.add_argument("--tolerance-mm", type=float, default=0.02)
    a = ap.parse_args()
    models = bond_models(a.config)
    paths = checkpoints_of(a.paths[0]) if len(a.paths) == 1 else a.paths
    first = load(paths[0], models)
    worst = 0.0
    for p in paths[1:]:
        later = load(p, models)
        if not all(np.array_equal(u, v) for u, v in zip(first["key"], later["key"])):
            fail(f"{p}: not the bonds of {paths[0]}")
        intact = (first["state"] == 3) & (later["state"] == 3)  # BondState::kBonded
        drift = np.abs(later["rest"] - first["rest"])[intact]
        top = drift.max() if drift.size else 0.0
        worst = max(worst, top)
        print(f"steps {first['step']} -> {later['step']}: {intact.sum()} of {len(intact)} bonds intact in both, "
              f"longest {later['length'][intact].max() * 1e3:.2f} mm; rest-length drift max {top * 1e3:.4f} mm, "
              f"mean {drift.mean() * 1e3:.4f} mm, {int((drift > a.tolerance_mm * 1e-3).sum())} over {a.tolerance_mm} mm")
    sys.exit(1 if worst > a.tolerance_mm * 1e-3 else 0)


if __name__ == "__main__":
    main()
