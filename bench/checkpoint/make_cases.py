"""Writes the checkpoint benchmark's case files.

    python3 bench/checkpoint/make_cases.py OUT_DIR

ckpt_100k.toml (100,000 spheres) and ckpt_1m.toml (1,000,000 spheres): two interleaved cubic
lattice groups ("a" at the cube corners, "b" shifted by half the spacing on every axis: a
body-centred cubic packing) of d = 10 mm spheres at spacing s = 11.5 mm. Same-group neighbours are
s > d apart (no contact); each sphere has 8 neighbours of the other group at s*sqrt(3)/2 =
9.959 mm, an overlap of 0.041 mm (0.4 % of d), so nearly every body carries 8 touching contacts
(about 3.9 contact histories per body in the file). The floor and four side walls are set 0.02 mm
into the outer layers, so the outer bodies carry wall-contact histories too. Gravity on, the W1-like
linear law with friction (E* = 20 MPa, mu = 0.3, local damping 0.7); one stage of 100 steps that
the benchmark cuts at step 1 or 2 with --stop-at-step. No snapshots, no stage-end checkpoint.

Sizes: 100k = 2 x (50 x 50 x 20), 1M = 2 x (100 x 100 x 50) lattice sites.
"""
import os
import sys

R = 0.005       # m, sphere radius
S = 0.0115      # m, lattice spacing (>= 2 R, as the lattice type requires)
INSET = 2e-5    # m, walls this far into the outer layers
EPS = 1e-6      # m, region slack so the last site fits


def case(name, n_xy, n_z):
    ext = 2 * R + (n_xy - 1) * S           # extent of one group along x and y
    height = 2 * R + (n_z - 1) * S
    outer = S / 2 + ext                    # outer face of group b
    count = n_xy * n_xy * n_z
    text = f"""# Checkpoint I/O benchmark case, written by bench/checkpoint/make_cases.py (see there).
# {2 * count} spheres d = {2 * R} m: body-centred cubic lattice (groups a and b), spacing {S} m.
[case]
name = "{name}"
seed = 1

[numerics]
dt = "auto"
skin = 0.001
gravity = [0.0, 0.0, -9.81]

[[materials]]
name = "grain"
density = 2650.0
emod = 20e6
kratio = 1.5
friction = 0.3
local_damping = 0.7

[[materials]]
name = "steel"
wall = true
emod = 20e6
kratio = 1.5
friction = 0.0
"""
    walls = [("floor", [0.0, 0.0, INSET], [0.0, 0.0, 1.0]),
             ("x_lo", [INSET, 0.0, 0.0], [1.0, 0.0, 0.0]),
             ("x_hi", [outer - INSET, 0.0, 0.0], [-1.0, 0.0, 0.0]),
             ("y_lo", [0.0, INSET, 0.0], [0.0, 1.0, 0.0]),
             ("y_hi", [0.0, outer - INSET, 0.0], [0.0, -1.0, 0.0])]
    for wname, point, normal in walls:
        text += (f'\n[[walls]]\nname = "{wname}"\ntype = "plane"\nmaterial = "steel"\n'
                 f"point = {point!r}\nnormal = {normal!r}\n")
    for gname, o in (("a", 0.0), ("b", S / 2)):
        text += f"""
[[bodies]]
name = "{gname}"
type = "lattice"
material = "grain"
region = {{ lo = [{o!r}, {o!r}, {o!r}], hi = [{o + ext + EPS!r}, {o + ext + EPS!r}, {o + height + EPS!r}] }}
radius = {R}
spacing = {S}
count = {count}
"""
    text += """
[[stages]]
name = "hold"
max_steps = 100

[output]
series_interval = 1000
snapshots = false
checkpoint_at_stage_end = false
progress_seconds = 60
"""
    return text


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    for name, n_xy, n_z in (("ckpt_100k", 50, 20), ("ckpt_1m", 100, 50)):
        with open(os.path.join(out, name + ".toml"), "w") as f:
            f.write(case(name, n_xy, n_z))


if __name__ == "__main__":
    main()
