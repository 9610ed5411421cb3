#!/usr/bin/python3
"""Writes the direct shear case (paper section 2.2, Fig 5): the box meshes and the configs.

usage: make_case.py            (rewrites the files next to this script)

Three specimens side by side along y, one per normal stress (25, 50, 75 kPa), each in a split box
L x B x H = 304.8 x 304.8 x 130.9 mm (mini: 152.4 x 152.4 x 65.45 mm): a lower half (floor and
four sides, z in [0, H/2]) that slides along +x, an upper half (four sides from H/2 up) that
stays, and a platen (a bounded plate) servo-controlled to the normal stress on the sliding
contact area L (B - d) (paper eqs 5-6). Each half has a flange at the shear plane, 60 mm long,
outside the specimen (the lower half's behind x = 0, the upper half's beyond x = B): as the
halves slide apart it closes the gap that opens, as the collars of a laboratory box do.
The meshes are one-sided (`one_sided = true`), their normals pointing into the specimen.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from meshes import rect, write_stl  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
STRESSES_KPA = [25.0, 50.0, 75.0]


def box_meshes(prefix, B, L, H, top, flange):
    """Lower half, upper half and platen of one box at the origin (x along the slide)."""
    h = H / 2.0
    # Normals (e1 x e2) point into the specimen: the walls are one-sided (a clump put in place of
    # a sphere at a wall may poke a pebble centre through it; it is pushed back, not out).
    lower = (rect([0, 0, 0], [B, 0, 0], [0, L, 0])            # floor, +z
             + rect([0, 0, 0], [0, L, 0], [0, 0, h])          # x = 0, +x
             + rect([B, 0, 0], [0, 0, h], [0, L, 0])          # x = B, -x
             + rect([0, 0, 0], [0, 0, h], [B, 0, 0])          # y = 0, +y
             + rect([0, L, 0], [B, 0, 0], [0, 0, h])          # y = L, -y
             + rect([-flange, 0, h], [flange, 0, 0], [0, L, 0]))  # flange behind x = 0, +z
    upper = (rect([0, 0, h], [0, L, 0], [0, 0, top - h])      # +x
             + rect([B, 0, h], [0, 0, top - h], [0, L, 0])    # -x
             + rect([0, 0, h], [0, 0, top - h], [B, 0, 0])    # +y
             + rect([0, L, h], [B, 0, 0], [0, 0, top - h])    # -y
             + rect([B, 0, h], [0, L, 0], [flange, 0, 0]))    # flange beyond x = B, -z
    platen = rect([0, 0, 0], [0, L, 0], [B, 0, 0])            # -z
    write_stl(f"{HERE}/{prefix}_lower.stl", "lower", lower)
    write_stl(f"{HERE}/{prefix}_upper.stl", "upper", upper)
    write_stl(f"{HERE}/{prefix}_platen.stl", "platen", platen)


# The paper's contact parameters, and those calibrate.py fitted on the mini clump cases
# (cases/calibration/results/clumps_mini_2026-12-25.json: E* = 352.7 MPa, mu = 0.362).
PAPER = {"emod": 318e6, "friction": 0.32}
CALIBRATED = {"emod": 352.7e6, "friction": 0.362}


def materials(emod, friction):
    source = ("paper, from the triaxial calibration" if emod == PAPER["emod"]
              else "cases/calibration/REPORT.md, fitted to E = 120 MPa")
    note = ("paper: gives phi_peak ~ 53 deg, phi_res ~ 36 deg" if friction == PAPER["friction"]
            else "cases/calibration/REPORT.md, fitted to phi_peak = 53 deg (mini)")
    return f"""[[materials]]
name = "limestone"
density = 2650.0        # kg/m^3 (not given in the paper; MODELS.md g.2)
emod = {emod / 1e6:g}e6            # Pa, E* ({source})
kratio = 1.5            # kn/ks (paper)
friction = {friction:g}         # {note}
local_damping = 0.7     # PFC default local damping, quasi-static

[[materials]]
name = "box"
wall = true
emod = {emod / 1e6:g}e6
kratio = 1.5
friction = 0.0          # smooth box walls and platen
"""


TEMPLATE = """[[templates]]
name = "limestone"
source = "angular"      # the seeded crushed-limestone particle (docs/SHAPES.md)
distance = 120.0        # 19 pebbles for this particle: the cost of the runs (docs/SHAPES.md)
ratio = 0.3
"""


def servo_stage(name, comment, stresses, boxes, area, L, extra, max_time, stop_ratio=None,
                max_velocity=0.2, replace=False, friction=None):
    out = [f"[[stages]]\nname = \"{name}\"{comment}\nmax_time = {max_time}"]
    if stop_ratio:
        out.append(f"stop_ratio = {stop_ratio}\nmin_steps = 2000\ncheck_interval = 50")
    out.extend(extra)
    if replace:
        out.append('replace_spheres = { template = "limestone", match = "volume" }')
    if friction is not None:
        out.append(f"[stages.materials.limestone]\nfriction = {friction}")
    for k, sigma in zip(boxes, stresses):
        out.append(f"[stages.walls.platen_{k}.servo]\nstress_kPa = {sigma}\nmax_velocity = {max_velocity}\n"
                   f"area = {area:.9g}\npush_direction = [0.0, 0.0, -1.0]\n"
                   f"shrink_with = \"lower_{k}\"\nshrink_length = {L}")
    return "\n".join(out) + "\n"


# m/s, the shipped shear velocity (the laboratory: 0.1 mm/s). REPORT.md "Shear rate": at full
# size halving it changes the peaks by < 5 % at 0.0125 m/s for spheres and at 0.025 m/s for
# clumps; the mini regression case shears at 0.1 m/s, which its checks allow.
SHIPPED_VELOCITY = {("mini", False): 0.1, ("mini", True): 0.1,
                    ("full", False): 0.0125, ("full", True): 0.025}
# The full-size rate checks (REPORT.md), the same run up to the shear: full_<kind>_0p025.toml ...
RATE_CHECKS = {False: [0.025, 0.00625], True: [0.0125]}


def velocity_suffix(velocity):
    """0.00625 -> "_0p00625": the name of a rate check's config."""
    return "_" + f"{velocity:g}".replace(".", "p")


def config(kind, clumps, velocity=None, contact=PAPER):
    """velocity: the shear velocity (m/s) of a rate check; None: the shipped one. contact: the
    contact parameters (PAPER, or CALIBRATED: the config's name ends in _calibrated)."""
    mini = kind == "mini"
    scale = 0.5 if mini else 1.0
    B = L = 0.3048 * scale
    H = 0.1309 * scale
    top = 0.30 * scale + 0.02
    flange = 0.06 * scale
    gap = 0.15 * scale        # between the boxes along y
    count = 342 if mini else 2740
    shear_mm = 20.0 if mini else 40.0
    shipped = SHIPPED_VELOCITY[(kind, clumps)]
    suffix = "" if velocity is None or velocity == shipped else velocity_suffix(velocity)
    velocity = shipped if velocity is None else velocity
    ramp = 0.002 / velocity   # 1 mm of slide
    prefix = "mini" if mini else "full"
    box_meshes(prefix, B, L, H, top, flange)
    if contact is not PAPER:
        suffix += "_calibrated"
    stem = f"{kind}_{'clumps' if clumps else 'spheres'}{suffix}"
    name = f"direct_shear_{stem}"
    boxes = [int(s) for s in STRESSES_KPA]
    text = [f"""# Direct shear test ({kind}, {'clumps' if clumps else 'spheres'}): the paper's section 2.2 (Figs 5-8, Table 1). Written by
# make_case.py (edit that, not this file). Three specimens side by side, one per normal stress
# {', '.join(f'{s:g}' for s in STRESSES_KPA)} kPa, each in a split box {B*1e3:.1f} x {L*1e3:.1f} x {H*1e3:.2f} mm of {count} particles of 17 mm (d50
# 5.67 mm x scale factor 3). Stages:
#  1. pour:         spheres placed at random without overlap fall into the boxes, frictionless
#                   (local damping off: it would cancel most of gravity; normal dashpots instead);
#                   the platens come down under servo control.
#  2. consolidate:  local damping on, the platens hold the normal stresses (frictionless).
#  3. settle_spheres: friction on, cycled to equilibrium (unbalanced-force ratio 1e-5, paper).""" +
            ("""
#  4. replace:      every sphere becomes a crushed-limestone clump of its (mass) volume, random
#                   orientation. Its pebbles fill 0.82 of that volume, so the bed loses almost
#                   all its contacts and falls some 10 % of its height: frictionless for 0.2 s,
#                   so that it lands dense and isotropic (with friction it lands loose, with
#                   vertical contact normals, and does not peak: REPORT.md).
#  5. settle:       friction on, cycled to equilibrium.""" if clumps else "") + f"""
#  {'6' if clumps else '4'}. shear:        the lower halves slide along +x, the velocity ramped smoothly from 0 to
#                   {velocity*1e3:g} mm/s over {ramp} s, to {shear_mm:g} mm; the platens keep sigma_n on L (B - d).
# summary.json: normal_stress_kPa, peak_shear_stress_kPa, residual_shear_stress_kPa, phi_peak_deg,
# phi_residual_deg, fabric (docs/CONFIG.md [report] direct_shear); cases/direct_shear/REPORT.md.
[case]
name = "{name}"
seed = 5

[numerics]
dt = "auto"
dt_safety = 0.5
skin = 0.001
gravity = [0.0, 0.0, -9.81]

""", materials(**contact)]
    if clumps:
        text.append("\n" + TEMPLATE)
    for k, y0 in zip(boxes, [i * (L + gap) for i in range(len(boxes))]):
        for part, z0 in (("lower", 0.0), ("upper", 0.0), ("platen", top)):
            text.append(f"""
[[walls]]
name = "{part}_{k}"
type = "mesh"
material = "box"
file = "{prefix}_{part}.stl"
one_sided = true
translate = [0.0, {y0:.9g}, {z0:.9g}]
""")
    for k, y0 in zip(boxes, [i * (L + gap) for i in range(len(boxes))]):
        text.append(f"""
[[bodies]]
name = "soil_{k}"
type = "random"
material = "limestone"
region = {{ lo = [0.0005, {y0 + 0.0005:.9g}, 0.0005], hi = [{B - 0.0005:.9g}, {y0 + L - 0.0005:.9g}, {top - 0.02:.9g}] }}
radius = 0.0085
count = {count}
seed = {k}
""")
    area = L * B
    stages = [servo_stage("pour", "           # a free fall into the boxes", STRESSES_KPA, boxes, area, L,
                          ["local_damping = 0.0", "[stages.materials.limestone]\nfriction = 0.0\ndamp_normal = 0.5"],
                          0.35 if mini else 0.7, max_velocity=1.0),
              servo_stage("consolidate", "    # frictionless: dense; it creeps on, so bounded in time",
                          STRESSES_KPA, boxes, area, L, [], 0.2 if mini else 0.5, friction=0.0),
              servo_stage("settle_spheres", " # friction on: equilibrium",
                          STRESSES_KPA, boxes, area, L, [], 1.0, stop_ratio="1e-4" if mini else "1e-5")]
    if clumps:
        stages.append(servo_stage("replace", "        # spheres -> clumps, frictionless",
                                  STRESSES_KPA, boxes, area, L, [], 0.2, replace=True, friction=0.0))
        stages.append(servo_stage("settle", "         # friction on: equilibrium",
                                  STRESSES_KPA, boxes, area, L, [], 1.0, stop_ratio="1e-4" if mini else "1e-5"))
    # The ramp loses half its duration; 0.2 mm more so that the last fabric moment is reached.
    shear_time = (shear_mm + 0.2) * 1e-3 / velocity + ramp / 2.0
    shear = servo_stage("shear", "          # the lower halves slide", STRESSES_KPA, boxes, area, L, [],
                        f"{shear_time:.9g}")
    for k in boxes:
        shear += f"[stages.walls.lower_{k}]\nvelocity = [{velocity}, 0.0, 0.0]\nramp_time = {ramp}\n"
    stages.append(shear)
    text.append("\n" + "\n".join(stages))
    fab_box = boxes[-1]
    y0 = (len(boxes) - 1) * (L + gap)
    text.append(f"""
[report]
kind = "direct_shear"
shear_stage = "shear"
length = {L:.9g}            # L, across the slide
width = {B:.9g}             # B, along the slide (x)
residual_from_mm = {shear_mm - 5.0:g}   # residual: mean over the last 5 mm
boxes = [
{chr(10).join(f'  {{ lower = "lower_{k}", upper = "upper_{k}", platen = "platen_{k}" }},' for k in boxes)}
]
# Contact fabric (paper Fig 8, Table 1) in the {fab_box} kPa box: a zone around the shear plane, away
# from the walls, at these shear displacements.
fabric_box = "lower_{fab_box}"
fabric_region = {{ lo = [{0.25 * B:.9g}, {y0 + 0.2 * L:.9g}, {H / 2 - 0.25 * H:.9g}], hi = [{0.75 * B:.9g}, {y0 + 0.8 * L:.9g}, {H / 2 + 0.25 * H:.9g}] }}
fabric_at_mm = [0.0, 5.0, {shear_mm:g}]

[output]
series_interval = {100 if not mini else 50}
snapshot_interval = 0
progress_seconds = 20
""")
    with open(f"{HERE}/{stem}.toml", "w") as f:
        f.write("".join(text))


if __name__ == "__main__":
    for kind in ("mini", "full"):
        for clumps in (False, True):
            config(kind, clumps)
    for clumps, velocities in RATE_CHECKS.items():
        for velocity in velocities:
            config("full", clumps, velocity)
    config("full", True, contact=CALIBRATED)  # the mini calibration at full size and rate
