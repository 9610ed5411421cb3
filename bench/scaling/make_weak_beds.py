#!/usr/bin/env python3
"""Weak-scaling beds cut from the settled W1 100k bed (bench/peers/data/bed_100k.data.gz).

  python3 bench/scaling/make_weak_beds.py IN.data.gz OUTDIR

writes OUTDIR/bed_w50k.data (one rank's share: the spheres of the half x <= 0.6 - r, box
0.6 x 1.2 m) and OUTDIR/bed_w100k.data (that half and its mirror image x -> 1.2 - x: exactly
twice the spheres in the full 1.2 x 1.2 m box, the same local structure on both halves). Both
re-settle untimed like every W1 launch; spheres within r of the cut are dropped so that nothing
starts inside a wall or its mirror.
"""
import gzip
import sys

HALF = 0.6  # m, the cut plane (W1 100k box side 1.2 m)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: make_weak_beds.py bed_100k.data.gz OUTDIR")
    with gzip.open(sys.argv[1], "rt") as f:
        lines = f.read().splitlines()
    start = lines.index("Atoms") + 2
    atoms = []
    zhi = None
    for line in lines[:start]:
        if line.endswith("zlo zhi"):
            zhi = line.split()[:2]
    for line in lines[start:]:
        p = line.split()
        if len(p) < 7:
            break
        d, rho, x, y, z = (float(v) for v in p[2:7])
        if x + 0.5 * d <= HALF:
            atoms.append((d, rho, x, y, z))
    if zhi is None or not atoms:
        sys.exit(f"{sys.argv[1]}: not a W1 bed (no 'zlo zhi' line or no atoms)")
    n = len(atoms)
    write(f"{sys.argv[2]}/bed_w50k.data", atoms, HALF, zhi)
    mirrored = atoms + [(d, rho, 2 * HALF - x, y, z) for d, rho, x, y, z in atoms]
    write(f"{sys.argv[2]}/bed_w100k.data", mirrored, 2 * HALF, zhi)
    print(f"bed_w50k: {n} spheres in {HALF} x 1.2 m; bed_w100k: {2 * n} in 1.2 x 1.2 m")


def write(path, atoms, lx, zhi):
    with open(path, "w") as f:
        f.write(f"weak-scaling bed N={len(atoms)} Lx={lx} Ly=1.2 cut from the W1 100k bed\n\n")
        f.write(f"{len(atoms)} atoms\n1 atom types\n\n")
        f.write(f"-0.001000 {lx + 0.001:.6f} xlo xhi\n-0.001000 1.201000 ylo yhi\n")
        f.write(f"{zhi[0]} {zhi[1]} zlo zhi\n\nAtoms\n\n")
        for i, (d, rho, x, y, z) in enumerate(atoms, 1):
            f.write(f"{i} 1 {d:g} {rho:g} {x:.9f} {y:.9f} {z:.9f}\n")


if __name__ == "__main__":
    main()
