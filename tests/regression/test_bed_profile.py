#!/usr/bin/env python3
"""cases/footing/bed_profile.py on a checkpoint-shaped file whose answers are known: a simple
cubic lattice of touching spheres (6 x 6 x 6, spacing a) in a box of 6a x 6a. One slab per
lattice layer holds 36 spheres: porosity 1 - pi/6 in every slab. The axial neighbours touch:
C = 3 x 6 x 6 x 5 = 540 pairs, Z = 2C/N = 5 (no rattlers, Z_m = 5). Left out, as the tool must:
a contact record not touching, a second record of the same pair (another pebble), and a 4 mm
geogrid sphere (no soil volume, no contacts counted)."""
import math
import os
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "cases", "footing"))
import bed_profile  # noqa: E402

a, n = 0.02, 6
idx = np.array([(i, j, k) for i in range(n) for j in range(n) for k in range(n)])
x = (idx + 0.5) * a
gid = np.arange(len(x))
lookup = {tuple(v): g for v, g in zip(idx, gid)}
pairs = [(lookup[tuple(v)], lookup[tuple(v + d)]) for v in idx for d in np.eye(3, dtype=int)
         if tuple(v + d) in lookup]
key1 = [p << 16 for p, _ in pairs] + [0, 1 << 16 | 1]
key2 = [q << 16 for _, q in pairs] + [7 << 16, 2 << 16 | 3]  # 0-7 not touching; 1-2 again
flags = [1] * len(pairs) + [0, 1]
# The geogrid sphere: gid after the lattice, radius 2 mm, halfway up.
x = np.vstack([x, [0.05, 0.05, 0.061]])
gid = np.append(gid, len(gid))
scale = np.append(np.full(n**3, a / 2), 0.002)

failures = []
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "lattice.h5")
    with h5py.File(path, "w") as f:
        b = f.create_group("bodies")
        b["gid"], b["x"] = gid, x
        b["q"] = np.tile([1.0, 0.0, 0.0, 0.0], (len(gid), 1))
        b["template"], b["scale"] = np.zeros(len(gid), np.int32), scale
        t = f.create_group("templates")
        t["pebble_first"], t["pebble_pos"] = [0, 1], np.zeros((1, 3))
        t["pebble_radius"], t["volume"] = [1.0], [4.0 / 3.0 * math.pi]
        w = f.create_group("walls")
        w.attrs["names"] = np.bytes_("floor\nx0\nx1\ny0\ny1")
        w["origin"] = [[0, 0, 0], [0, 0, 0], [n * a, 0, 0], [0, 0, 0], [0, n * a, 0]]
        c = f.create_group("contacts")
        c["key1"], c["key2"] = np.array(key1, np.int64), np.array(key2, np.int64)
        c["flags"] = np.array(flags, np.uint8)
    r = bed_profile.profile(path, layers=n)

expect = 1.0 - math.pi / 6.0
if abs(r["surface_m"] - n * a) > 1e-12:
    failures.append(f"surface {r['surface_m']} m, not {n * a}")
for s in r["slabs"]:
    if abs(s["porosity"] - expect) > 1e-9 or abs(s["porosity_pebbles"] - expect) > 1e-9:
        failures.append(f"slab {s['z_lo']:.3f}: porosity {s['porosity']} / {s['porosity_pebbles']}, not {expect}")
    if s["bodies"] != n * n:
        failures.append(f"slab {s['z_lo']:.3f}: {s['bodies']} bodies, not {n * n}")
if r["soil_bodies"] != n**3 or r["geogrid_particles"] != 1:
    failures.append(f"{r['soil_bodies']} soil bodies, {r['geogrid_particles']} geogrid particles")
if abs(r["coordination"] - 5.0) > 1e-12 or abs(r["mechanical_coordination"] - 5.0) > 1e-12:
    failures.append(f"Z {r['coordination']}, Z_m {r['mechanical_coordination']}, not 5")
# Per slab (bodies in the slab of their centre): in-plane neighbours 2 x 2n(n-1)/n^2 per body, plus
# two vertical ones inside, one in the bottom and top slabs.
inner = [s["coordination"] for s in r["slabs"][1:-1]]
outer = [r["slabs"][0]["coordination"], r["slabs"][-1]["coordination"]]
side = 2.0 * 2 * n * (n - 1) / (n * n)  # in-plane neighbours per body of a layer
if any(abs(z - (side + 2.0)) > 1e-12 for z in inner) or any(abs(z - (side + 1.0)) > 1e-12 for z in outer):
    failures.append(f"slab coordination {inner} / {outer}, not {side + 2} / {side + 1}")
sphere = bed_profile.union_volume(np.zeros((1, 3)), np.array([1.0]))
if abs(sphere - 4.0 / 3.0 * math.pi) > 1e-12:
    failures.append(f"one pebble's union volume {sphere}")
two = bed_profile.union_volume(np.array([[0, 0, 0], [1.0, 0, 0]]), np.array([1.0, 1.0]))
lens = 2 * 4.0 / 3.0 * math.pi - 5.0 * math.pi / 12.0  # two unit spheres 1 apart: lens 5 pi/12
if abs(two - lens) > 1e-3 * lens:
    failures.append(f"two pebbles' union volume {two}, not {lens}")
print(f"porosity {r['porosity']:.6f} (expected {expect:.6f}), Z {r['coordination']}, union {two:.4f} ({lens:.4f})")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
