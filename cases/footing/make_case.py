#!/usr/bin/python3
"""Writes the footing case (paper section 4, Fig 13): the footing meshes and the configs.

usage: make_case.py            (rewrites the files next to this script)

A rigid box with frictionless walls, filled layer by layer by the undercompaction method
(MODELS.md e; Jiang et al. 2003): each layer's spheres are generated at random above the last
layer, a platen of its own compresses them to the layer's undercompacted height h_i, the spheres
become clumps (clump runs), and the layer is cycled with gravity and friction off and the
each step started from rest (quench) while the replacement's overlaps relax, so they push apart
without setting the bed in motion. At each geogrid level a sheet is generated between two
temporary walls, which are removed as the next layer is poured. The surface is then compacted by
a servo platen on the frictionless particles until the bed's collapse has slowed (rms speed
compact_speed), friction is switched on and the box cycled to equilibrium (ratio stop_ratio or
the bed at rest, rms speed settle_speed: 1% of the load rate); the platen goes and a rough square footing is pushed down at a constant rate until
its pressure passes 6 MPa ([report] kind = "footing").

Quarter models (the paper's Fig 13) put the footing at the corner x = y = 0, where the walls are
the symmetry planes; the full box puts it at the centre.
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
from meshes import rect, write_stl  # noqa: E402

GRID_RADIUS = 0.002        # geogrid particles (paper: 4 mm), docs/GEOGRID.md
GRID_APERTURE = 0.035      # Tensar SS20 layout of the cases (docs/GEOGRID.md)


def undercompacted_heights(H, n, porosity, u1, power):
    """Platen height of each layer i = 1..n (MODELS.md e.1, void-ratio form):
    h_i = (i H / n) (1 + e_i) / (1 + e_f), e_i = e_f (1 + U_i), U_i = U_1 ((n - i)/(n - 1))^p."""
    e_f = porosity / (1.0 - porosity)
    out = []
    for i in range(1, n + 1):
        u = u1 * ((n - i) / (n - 1)) ** power if n > 1 else 0.0
        e_i = e_f * (1.0 + u)
        out.append(i * H / n * (1.0 + e_i) / (1.0 + e_f))
    return out


def fmt(v):
    return "[" + ", ".join(f"{x:.9g}" for x in v) + "]"


def plane(name, point, normal, material="box", active=True):
    s = (f'[[walls]]\nname = "{name}"\ntype = "plane"\nmaterial = "{material}"\n'
         f"point = {fmt(point)}\nnormal = {fmt(normal)}\n")
    return s + ("" if active else "active = false\n") + "\n"


def load_stage(p, a):
    return f"""[[stages]]
name = "load"            # the footing at {p["velocity"]:g} m/s until its pressure passes 6 MPa
max_time = {p["max_settlement"] / p["velocity"]:.6g}
stop_wall_stress = {{ wall = "footing", stress_kPa = 6100.0, area = {a * a:.9g} }}
[stages.walls.footing]
velocity = [0.0, 0.0, {-p["velocity"]:g}]
ramp_time = {0.002 / p["velocity"]:.6g}
"""


def hold_stage(p, a):
    """The footing held at a constant pressure by a servo: does the bed under it come to rest?"""
    return f"""[[stages]]
name = "load"            # the footing held at {p["hold_kPa"]:g} kPa by a servo (creep check)
max_time = {p["hold_time"]:g}
[stages.walls.footing.servo]
stress_kPa = {p["hold_kPa"]:g}
max_velocity = {p["velocity"]:g}
area = {a * a:.9g}
push_direction = [0.0, 0.0, -1.0]
"""


def ladder_stages(p, a):
    """A maintained-load test (ASTM D1194; the paper's "small load increments"): the footing is
    held by a servo at each load in turn until it comes to rest or hold_time passes (the load is
    then held creeping). At rest: the footing moved less than hold_rest = (D, T), D in a window
    of T seconds, as a plate load test judges it; without hold_rest, the bed's rms speed below
    hold_speed (a large bed dilutes that measure of the zone under the footing). The run ends
    at the first load under which the footing passes its travel limit, plunge B (B its width):
    within that load's hold, or, with limit_total, since the first load (the s/B failure
    criterion of plate load tests, 10%), which also bounds a bed that creeps without plunging.
    [report] gives each load's end point and the bracket of the capacity."""
    width = 2 * a if p["quarter"] else a     # B of the plate the model stands for
    out = []
    if "hold_rest" in p:
        rest = 'stop_wall_rest = {{ wall = "footing", distance = {:g}, time = {:g} }}'.format(*p["hold_rest"])
        what = "footing"
    else:
        rest, what = f"stop_speed = {p['hold_speed']:g}", "bed"
    first = ladder_name(p["ladder_kPa"][0])
    since = f', since = "{first}"' if p.get("limit_total") else ""
    for k, kpa in enumerate(p["ladder_kPa"]):
        out.append(f"""[[stages]]
name = "{ladder_name(kpa)}"    # load {k + 1} of {len(p["ladder_kPa"])}: the footing held at {kpa:g} kPa until the {what} is at rest
max_time = {p["hold_time"]:g}
{rest}
min_steps = {p["hold_min_steps"]}
stop_wall_travel = {{ wall = "footing", distance = {p["plunge"] * width:.6g}{since} }}
end_run_on = ["stop_wall_travel"]
[stages.walls.footing.servo]
stress_kPa = {kpa:g}
max_velocity = {p["velocity"]:g}
area = {a * a:.9g}
push_direction = [0.0, 0.0, -1.0]
""")
    return "\n".join(out)


def ladder_name(kpa):
    return f"load_{kpa:g}kPa".replace(".", "p")


def loading(p, a):
    """The load stage(s): driven at a rate, held at one load, or a ladder of held loads."""
    if "ladder_kPa" in p:
        return ladder_stages(p, a)
    return hold_stage(p, a) if "hold_kPa" in p else load_stage(p, a)


def loading_words(p):
    if "ladder_kPa" in p:
        return f"held at {len(p['ladder_kPa'])} loads of {p['ladder_kPa'][0]:g}-{p['ladder_kPa'][-1]:g} kPa in turn"
    if "hold_kPa" in p:
        return f"held at {p['hold_kPa']:g} kPa for {p['hold_time']:g} s"
    return f"at {p['velocity']:g} m/s to 6 MPa"


def make_config(p):
    """p: dict of the case parameters (see CASES)."""
    Lx, Ly, H, r = p["Lx"], p["Ly"], p["H"], p["radius"]
    n = round(H / p["layer"])
    quarter = p["quarter"]
    a = p["footing"]                          # footing side in the model
    grids = p["grids"]                        # geogrid layers N
    clumps = p["particles"] == "clumps"
    heights = undercompacted_heights(H, n, p["porosity"], p["u1"], p["power"])
    v_sphere = 4.0 / 3.0 * math.pi * r ** 3
    per_layer = round(Lx * Ly * (H / n) * (1.0 - p["porosity"]) / v_sphere)
    # Geogrid sheets: the k-th (k = 1 top) at 50 mm k below the surface, i.e. on top of layer
    # n - k (layers of 50 mm), placed at the platen height of that layer.
    grid_after = {n - round(0.05 * k / (H / n)): k for k in range(1, grids + 1)}
    lines = [f"""# Footing on geogrid-reinforced crushed limestone (Gao & Meguid 2018, section 4, Fig 13):
# {"quarter model" if quarter else "full box"} {Lx:g} x {Ly:g} m, fill {H:g} m in {n} layers of
# {per_layer} {2e3 * r:.2f} mm spheres{" replaced by clumps" if clumps else ""}, N = {grids} geogrid
# layer(s), footing {1e3 * a:.0f} x {1e3 * a:.0f} mm {loading_words(p)}.
# Written by make_case.py (which explains the stages); cases/footing/REPORT.md.
[case]
name = "{p["name"]}"
seed = {p.get("seed", 7)}

[numerics]
dt = "auto"
dt_safety = 0.5
skin = {p["skin"]:g}
gravity = [0.0, 0.0, -9.81]

[[materials]]
name = "limestone"
density = 2650.0         # kg/m^3 (not in the paper; MODELS.md g.2)
emod = 318e6             # Pa, E* (paper, calibrated)
kratio = 1.5             # paper
friction = {p["friction"]:g}           # {"paper (clumps)" if p["friction"] == 0.32 else "fitted on our clumps (cases/calibration/REPORT.md)"}
local_damping = 0.7

[[materials]]
name = "pp"              # geogrid particles, Table 2 (docs/GEOGRID.md)
density = 900.0
mass_scale = {p["grid_mass_scale"]:g}       # density scaling of the sheet's inertia (quasi-static; REPORT.md)
emod = 0.1e6
kratio = 1.5
friction = 0.5
normal_force = "incremental"
local_damping = 0.7

[[materials]]
name = "box"             # frictionless box, symmetry and temporary walls (paper)
wall = true
emod = 318e6
kratio = 1.5
friction = 0.0

[[materials]]
name = "footing"         # a rough plate (paper: fine limestone cemented to its base)
wall = true
emod = 318e6
kratio = 1.5
friction = 0.5

[[contact_pairs]]
materials = ["limestone", "pp"]   # soil on the geogrid: the soil's law
emod = 318e6
kratio = 1.5
friction = {p["friction"]:g}

[[bond_models]]
name = "pp_bond"         # Table 2 but kratio (docs/GEOGRID.md)
emod = 900e6
kratio = 1000
tensile_strength = 100e6
cohesion = 100e6
friction_angle = 0.0
radius_multiplier = 1.0
"""]
    if clumps:
        lines.append("""[[templates]]
name = "limestone"
source = "angular"       # the seeded crushed-limestone particle (docs/SHAPES.md)
distance = 120.0         # 19 pebbles (docs/SHAPES.md)
ratio = 0.3
""")
    # Walls: the box, a platen per layer, two temporary walls per sheet, the surface platen and
    # the footing.
    lines.append(plane("floor", [0, 0, 0], [0, 0, 1]))
    lines.append(plane("x0", [0, 0, 0], [1, 0, 0]))
    lines.append(plane("x1", [Lx, 0, 0], [-1, 0, 0]))
    lines.append(plane("y0", [0, 0, 0], [0, 1, 0]))
    lines.append(plane("y1", [0, Ly, 0], [0, -1, 0]))
    base = 0.0                                 # top of what is in the box so far
    stages, groups = [], []
    loose_fraction = 0.25                      # solid fraction of the random generation
    sheets = []                                # (k, z) of the geogrid sheets
    for i in range(1, n + 1):
        lo = base + 0.002
        thick = per_layer * v_sphere / ((Lx - 2 * r) * (Ly - 2 * r) * loose_fraction) + 2 * r
        hi = lo + thick
        start = hi + 0.001
        lines.append(plane(f"platen_{i}", [0, 0, start], [0, 0, -1], active=False))
        target = heights[i - 1] + 2 * GRID_RADIUS * len(sheets)
        groups.append(f"""[[bodies]]
name = "layer_{i}"
type = "random"
material = "limestone"
region = {{ lo = {fmt([0, 0, lo])}, hi = {fmt([Lx, Ly, hi])} }}
radius = {r:g}
count = {per_layer}
insert_at_stage = "fill_{i}"
""")
        off = [f"platen_{i - 1}"] if i > 1 else []
        stage = f"""[[stages]]
name = "fill_{i}"        # pour layer {i} and press it to h = {target:.4f} m (undercompaction)
max_time = {(start - target) / p["press_velocity"]:.6g}
local_damping = 0.0
[stages.materials.limestone]
friction = 0.0
damp_normal = 0.5
[stages.walls.platen_{i}]
active = true
velocity = [0.0, 0.0, {-p["press_velocity"]:g}]
"""
        for w in off:
            stage += f"[stages.walls.{w}]\nactive = false\n"
        stages.append(stage)
        stage = f"""[[stages]]
name = "relax_{i}"       # {"spheres -> clumps, " if clumps else ""}no gravity, no friction, velocities zeroed: the overlaps relax
max_time = {p["relax_time"]:g}
stop_ratio = 1e-3
min_steps = 200
gravity = [0.0, 0.0, 0.0]
quench = true
[stages.materials.limestone]
friction = 0.0
"""
        if clumps:
            stage = stage.replace("min_steps = 200\n", f'min_steps = 200\nreplace_spheres = {{ template = "limestone", of = ["layer_{i}"] }}\n')
        stages.append(stage)
        base = target
        if i in grid_after:
            k = grid_after[i]
            z = base + GRID_RADIUS + 0.0005
            sheets.append((k, z, i))
            groups.append(f"""[[bodies]]
name = "grid_{k}"
type = "geogrid"
material = "pp"
bond_model = "pp_bond"
region = {{ lo = {fmt([0, 0, 0])}, hi = {fmt([Lx, Ly, 1])} }}
height = {z:.6g}
md_axis = "x"
aperture_md = {GRID_APERTURE}
aperture_xmd = {GRID_APERTURE}
insert_at_stage = "grid_{k}"
""")
            stages.append(f"""[[stages]]
name = "grid_{k}"        # geogrid {k} (from the top) made just above the pressed layer
max_time = {p["grid_time"]:g}
[stages.walls.platen_{i}]
active = false
""")
            base = z + 2 * GRID_RADIUS
    # The last platen held the soil below `base`: the surface platen and the footing start just
    # above it.
    top = base
    lines.append(plane("top", [0, 0, top + 0.001], [0, 0, -1], active=False))
    # Footing: a square plate, at the corner (quarter) or the centre (full box).
    corner = [0.0, 0.0] if quarter else [Lx / 2 - a / 2, Ly / 2 - a / 2]
    mesh = f"footing_{round(a * 1e3)}mm.stl"
    write_stl(os.path.join(HERE, mesh), "footing", rect([0, 0, 0], [0, a, 0], [a, 0, 0]))
    lines.append(f"""[[walls]]
name = "footing"
type = "mesh"
material = "footing"
file = "{mesh}"
translate = {fmt([corner[0], corner[1], top + 0.002])}
active = false

""")
    last_off = [f"platen_{n}"]
    off_text = "".join(f"[stages.walls.{w}]\nactive = false\n" for w in last_off)
    area = Lx * Ly
    stages.append(f"""[[stages]]
name = "compact"         # surface pressure by a servo platen on the frictionless particles, until the bed's collapse has slowed
max_time = {p["compact_time"]:g}
stop_speed = {p["compact_speed"]:g}
min_steps = 500
min_time = {p["compact_time"] / 5:g}    # a bed at rest must not end it before the platen has set it moving
[stages.materials.limestone]
friction = 0.0
[stages.walls.top]
active = true
[stages.walls.top.servo]
stress_kPa = {p["surface_kPa"]:g}
max_velocity = 0.5
area = {area:.9g}
{off_text}
[[stages]]
name = "friction_on"     # friction on, cycled to equilibrium under the surface pressure: forces balanced or the bed at rest
max_time = {p["settle_time"]:g}
stop_ratio = {p["stop_ratio"]:g}
stop_speed = {p["settle_speed"]:g}
min_steps = 500
[stages.walls.top.servo]
stress_kPa = {p["surface_kPa"]:g}
max_velocity = 0.5
area = {area:.9g}

[[stages]]
name = "approach"        # platen off; the footing, set down 1 mm above the bed, comes down to it
max_time = {(0.001 + 4 * r) / p["velocity"]:.6g}
stop_wall_stress = {{ wall = "footing", stress_kPa = 2.0, area = {a * a:.9g} }}
check_interval = 1
[stages.walls.top]
active = false
[stages.walls.footing]
active = true
place_above = 0.001
velocity = [0.0, 0.0, {-p["velocity"]:g}]

""" + loading(p, a))
    # Selections: the soil near the footing (Fig 15), each geogrid sheet (Figs 16-17).
    near = p.get("near", 4 * a)
    if quarter:
        box = ([0, 0], [near, near])
    else:
        box = ([Lx / 2 - near, Ly / 2 - near], [Lx / 2 + near, Ly / 2 + near])
    soil = [f"layer_{i}" for i in range(1, n + 1)]
    sel = [f"""[[selections]]
name = "near_footing"    # soil within {near:g} m of the footing centre in plan (rotations, Fig 15)
of = [{", ".join(f'"{g}"' for g in soil)}]
region = {{ lo = {fmt([box[0][0], box[0][1], -1])}, hi = {fmt([box[1][0], box[1][1], 10])} }}
"""]
    for k in range(1, grids + 1):
        sel.append(f'[[selections]]\nname = "sheet_{k}"\nof = ["grid_{k}"]\n')
    report = f"""[report]
kind = "footing"
footing = "footing"
area = {a * a:.9g}
load_stage = "{ladder_name(p["ladder_kPa"][0]) if "ladder_kPa" in p else "load"}"
soil = "near_footing"
geogrid_layers = [{", ".join(f'"sheet_{k}"' for k in range(1, grids + 1))}]

[output]
series_interval = {p["series_interval"]}
progress_seconds = 30
checkpoint_seconds = 600
"""
    text = "\n".join(lines) + "\n".join(groups) + "\n" + "\n".join(sel) + "\n" + "\n".join(stages) + "\n" + report
    with open(os.path.join(HERE, p["name"].removeprefix("footing_") + ".toml"), "w") as f:
        f.write(text)


COMMON = dict(porosity=0.40, u1=0.10, power=1.0, friction=0.32, grid_mass_scale=100.0,
              press_velocity=1.0, relax_time=0.03, grid_time=0.02, compact_time=1.0,
              compact_speed=0.01, settle_time=0.3, stop_ratio=1e-4, settle_speed=5e-4, surface_kPa=20.0, skin=0.002,
              max_settlement=0.1, series_interval=200)

# Maintained loads: 10 kPa apart to 300 kPa; a load is held until the rms speed of the bed is
# below hold_speed (0.1 mm/s), after at least hold_min_steps, or for hold_time at most.
LADDER = dict(ladder_kPa=[10.0 * k for k in range(1, 31)], hold_speed=1e-4, hold_time=0.5,
              hold_min_steps=2000, plunge=0.1)

CASES = [
    # The README's default job: a small quarter box of coarse clumps, N = 1 (minutes on 2 cores).
    dict(COMMON, name="footing_default", quarter=True, Lx=0.25, Ly=0.25, H=0.2, layer=0.05,
         radius=0.015, footing=0.076, grids=1, particles="clumps", velocity=0.1,
         compact_time=0.5, max_settlement=0.06),
    # Its unreinforced twin (N = 0): the bearing capacity ratio of the default, and a bed without
    # the density-scaled sheet for the quasi-static checks.
    dict(COMMON, name="footing_default_n0", quarter=True, Lx=0.25, Ly=0.25, H=0.2, layer=0.05,
         radius=0.015, footing=0.076, grids=0, particles="clumps", velocity=0.1,
         compact_time=0.5, max_settlement=0.06),
    # The same bed (same seed and stages), the footing held at 150 kPa for 0.6 s instead of driven.
    dict(COMMON, name="footing_default_n0_hold", quarter=True, Lx=0.25, Ly=0.25, H=0.2, layer=0.05,
         radius=0.015, footing=0.076, grids=0, particles="clumps", velocity=0.1,
         compact_time=0.5, max_settlement=0.06, hold_kPa=150.0, hold_time=0.6),
    # The same beds loaded as the experiment was (maintained loads, not a rate): held at loads
    # 10 kPa apart until the bed is at rest, up to the first load it cannot hold.
    dict(COMMON, name="footing_default_ml", quarter=True, Lx=0.25, Ly=0.25, H=0.2, layer=0.05,
         radius=0.015, footing=0.076, grids=1, particles="clumps", velocity=0.1,
         compact_time=0.5, **LADDER),
    dict(COMMON, name="footing_default_n0_ml", quarter=True, Lx=0.25, Ly=0.25, H=0.2, layer=0.05,
         radius=0.015, footing=0.076, grids=0, particles="clumps", velocity=0.1,
         compact_time=0.5, **LADDER),
    # CI regression: thinner still.
    dict(COMMON, name="footing_mini", quarter=True, Lx=0.2, Ly=0.2, H=0.15, layer=0.05,
         radius=0.015, footing=0.076, grids=1, particles="clumps", velocity=0.1,
         settle_time=0.1, max_settlement=0.025, relax_time=0.03, compact_time=0.05,
         press_velocity=2.0),
]
# CI check of the maintained-load test's mechanics: a tiny bed of clumps on the floor, which holds
# far more, so its limit is 1.5 mm of settlement since the first load; the footing's rest ends a
# load (tests/regression/check_ladder.py).
CASES.append(dict(COMMON, name="footing_ladder_check", quarter=True, Lx=0.15, Ly=0.15, H=0.1,
                  layer=0.05, radius=0.015, footing=0.076, grids=0, particles="clumps",
                  velocity=0.1, settle_time=0.3, compact_time=0.3, press_velocity=2.0,
                  **dict(LADDER, ladder_kPa=[10.0 * k for k in range(1, 11)], hold_time=0.3,
                         plunge=0.01, hold_rest=(1e-5, 0.02), limit_total=True)))
# Quarter models at the paper's particle size (22.65 mm), N = 0..3, spheres and clumps.
for _grids in range(4):
    for _particles in ("clumps", "spheres"):
        CASES.append(dict(COMMON, name=f"footing_quarter_n{_grids}_{_particles}", quarter=True,
                          Lx=0.75, Ly=0.455, H=0.9, layer=0.05, radius=0.011325, footing=0.076,
                          grids=_grids, particles=_particles, velocity=0.05, near=0.3))
        CASES.append(dict(COMMON, name=f"footing_full_n{_grids}_{_particles}", quarter=False,
                          Lx=1.5, Ly=0.91, H=0.9, layer=0.05, radius=0.011325, footing=0.152,
                          grids=_grids, particles=_particles, velocity=0.05, near=0.3))

# Resolution ladder (N = 1, clumps): particles 1.5 and 2 times the paper's, the same box; at twice
# the size (45 mm, 8 times fewer bodies) the whole N = 0..3 x spheres/clumps set, which runs here.
for _factor, _sets in ((1.5, [(1, "clumps")]),
                       (2.0, [(g, pt) for g in range(4) for pt in ("clumps", "spheres")])):
    for _grids, _particles in _sets:
        CASES.append(dict(COMMON, name=f"footing_quarter_n{_grids}_{_particles}_d{round(22.65 * _factor)}",
                          quarter=True, Lx=0.75, Ly=0.455, H=0.9, layer=0.05,
                          radius=0.011325 * _factor, footing=0.076, grids=_grids,
                          particles=_particles, velocity=0.05, near=0.3))

# The d45 and d34 quarter beds (N = 0 and 1, clumps) loaded as the experiment was: held loads
# 20 kPa apart to 600 kPa, each until the footing rests (less than 10 um in 0.1 s: 0.1 mm/s),
# until the settlement passes B/10 (15.2 mm). The d34 N = 0 bed is the N = 1 bed without the sheet.
CASES.append(dict(next(c for c in CASES if c["name"] == "footing_quarter_n1_clumps_d34"),
                  name="footing_quarter_n0_clumps_d34", grids=0))
# The rest of the d45 set (N = 2, 3 with clumps, N = 0..3 with spheres) loaded the same way.
for _size, _sets in (("d45", [(g, pt) for g in range(4) for pt in ("clumps", "spheres")]),
                     ("d34", [(0, "clumps"), (1, "clumps")])):
    for _grids, _particles in _sets:
        CASES.append(dict(next(c for c in CASES if c["name"] == f"footing_quarter_n{_grids}_{_particles}_{_size}"),
                          name=f"footing_quarter_n{_grids}_{_particles}_{_size}_ml",
                          **dict(LADDER, ladder_kPa=[20.0 * k for k in range(1, 31)],
                                 hold_rest=(1e-5, 0.1), limit_total=True)))

# The d45 ladders with the friction fitted on our clumps to the paper's phi_peak = 53 deg (mini
# direct shear, cases/calibration/REPORT.md: mu = 0.488 against the paper's 0.32; E* kept, as it
# sets the stiffness and time step, not the strength): is the soil's strength what keeps the d45
# footing below the paper's capacity? N = 0..3, the set of Fig 14 with clumps.
for _grids in range(4):
    CASES.append(dict(next(c for c in CASES if c["name"] == f"footing_quarter_n{_grids}_clumps_d45_ml"),
                      name=f"footing_quarter_n{_grids}_clumps_d45_ml_mu049", friction=0.488))

if __name__ == "__main__":
    for case in CASES:
        make_config(case)
