#!/usr/bin/env python3
"""The bed's porosity profile and coordination numbers, from a checkpoint (MODELS.md e: "report
the per-layer porosity profile and the coordination number").

    bed_profile.py CHECKPOINT [--layers N] [--json OUT.json] [--png OUT.png] [--label TEXT]

- Soil bodies: every clump, and spheres larger than the geogrid's (radius > 3 mm); the 4 mm
  geogrid spheres are left out of the soil and their level is marked.
- Solid volume: each soil body's mass volume (template volume x scale^3: the clump's particle
  volume, which its pebbles underfill), shared among horizontal slabs in proportion to the
  volume of its pebbles in each (exact sphere-slab intersections; overlapping pebbles weigh by
  their own volumes).
- Also by the pebbles' own volume (porosity_pebbles): the union of a template's pebbles
  (counted on a 128^3 grid) over its mass volume scales each body's share;
  overlaps between touching bodies are left in (they are small).
- Slabs: N equal slabs from the floor (z = 0) to the bed's mean surface, the mean over 50 mm
  columns of the highest pebble top in each (--layers N, 1 by default). The top slab
  holds the surface's roughness, so it reads looser than the bed.
- Coordination: soil-soil contacts touching in the checkpoint (distinct body pairs, so two
  clumps touching by several pebbles count once): Z = 2C/N, and the mechanical coordination
  number Z_m = (2C - N1)/(N - N0 - N1) without the bodies of 0 or 1 contacts (rattlers;
  Thornton 2000). Per slab, bodies count in the slab of their centre.
"""
import argparse
import json
import math
import sys

import h5py
import numpy as np

GEOGRID_RADIUS = 0.003  # m: spheres at most this size are geogrid particles, not soil


def quat_rotate(q, p):
    """Rotates the points p (n, k, 3) by unit quaternions q (n, 4) = (w, x, y, z)."""
    w = q[:, 0][:, None, None]
    u = q[:, 1:][:, None, :]
    t = 2.0 * np.cross(u, p)
    return p + w * t + np.cross(u, t)


def sphere_slab_volume(zc, r, lo, hi):
    """Volume of spheres (centres zc, radii r) between the planes z = lo and z = hi."""
    def below(z):  # volume of the sphere below height z
        h = np.clip(z - (zc - r), 0.0, 2.0 * r)
        return math.pi * h * h * (3.0 * r - h) / 3.0
    return below(hi) - below(lo)


def slab_solid_volumes(zc, r, body, body_volume, edges):
    """Solid volume per slab: each body's volume split by its pebbles' shares of each slab."""
    pebble_volume = 4.0 / 3.0 * math.pi * r**3
    total = np.bincount(body, weights=pebble_volume, minlength=len(body_volume))
    weight = body_volume[body] / total[body]
    return np.array([np.sum(weight * sphere_slab_volume(zc, r, lo, hi))
                     for lo, hi in zip(edges[:-1], edges[1:])])


def union_volume(pos, rad, cells=128):
    """Volume of the union of a template's pebbles: the midpoints of a cells^3 grid over their
    bounding box that fall inside a pebble (about 0.05% from the exact value at 128^3)."""
    if len(rad) == 1:
        return 4.0 / 3.0 * math.pi * rad[0] ** 3
    lo, hi = (pos - rad[:, None]).min(0), (pos + rad[:, None]).max(0)
    axes = [lo[d] + (np.arange(cells) + 0.5) * (hi[d] - lo[d]) / cells for d in range(3)]
    inside = 0
    for gx in axes[0]:  # a plane of the grid at a time
        gy, gz = np.meshgrid(axes[1], axes[2], indexing="ij")
        hit = np.zeros(gy.shape, bool)
        for c, r in zip(pos, rad):
            hit |= (gx - c[0]) ** 2 + (gy - c[1]) ** 2 + (gz - c[2]) ** 2 < r * r
        inside += int(hit.sum())
    return float(inside / cells**3 * np.prod(hi - lo))


def mean_surface(x, y, top, plan, column=0.05):
    """Mean over columns of the plan of the highest pebble top in each (empty columns skipped)."""
    (x0, x1), (y0, y1) = plan
    nx, ny = max(1, round((x1 - x0) / column)), max(1, round((y1 - y0) / column))
    ix = np.clip(((x - x0) / (x1 - x0) * nx).astype(int), 0, nx - 1)
    iy = np.clip(((y - y0) / (y1 - y0) * ny).astype(int), 0, ny - 1)
    highest = np.full(nx * ny, -np.inf)
    np.maximum.at(highest, ix * ny + iy, top)
    return float(np.mean(highest[np.isfinite(highest)]))


def coordination(degree):
    """Z = the mean contact count, the mechanical Z_m = (2C - N1)/(N - N0 - N1) without the
    bodies of 0 or 1 contacts (None where undefined), and the rattler count N0 + N1."""
    n, n0, n1 = len(degree), int(np.sum(degree == 0)), int(np.sum(degree == 1))
    z = float(np.mean(degree)) if n else None
    zm = float((np.sum(degree) - n1) / (n - n0 - n1)) if n - n0 - n1 > 0 else None
    return z, zm, n0 + n1


def profile(path, layers=1):
    with h5py.File(path, "r") as f:
        b = f["bodies"]
        gid, x, q = b["gid"][:], b["x"][:], b["q"][:]
        tmpl, scale = b["template"][:], b["scale"][:]
        t = f["templates"]
        first, ppos, prad = t["pebble_first"][:], t["pebble_pos"][:], t["pebble_radius"][:]
        tvol = t["volume"][:]
        walls = f["walls"]
        names = walls.attrs["names"].decode().split("\n")
        origin = walls["origin"][:]
        c = f["contacts"]
        key1, key2, flags = c["key1"][:], c["key2"][:], c["flags"][:]
    wall = {n: origin[k] for k, n in enumerate(names)}
    plan = ((wall["x0"][0], wall["x1"][0]), (wall["y0"][1], wall["y1"][1]))
    area = (plan[0][1] - plan[0][0]) * (plan[1][1] - plan[1][0])
    soil = (tmpl > 0) | (scale > GEOGRID_RADIUS)
    grid = ~soil

    # Pebbles of the soil bodies, in world coordinates.
    zc, r, owner, px, py = [], [], [], [], []
    soil_index = np.flatnonzero(soil)
    for k in np.unique(tmpl[soil]):
        sel = soil_index[tmpl[soil_index] == k]
        p = ppos[first[k]:first[k + 1]]
        world = x[sel][:, None, :] + quat_rotate(q[sel], scale[sel][:, None, None] * p[None, :, :])
        zc.append(world[:, :, 2].ravel())
        px.append(world[:, :, 0].ravel())
        py.append(world[:, :, 1].ravel())
        r.append((scale[sel][:, None] * prad[first[k]:first[k + 1]][None, :]).ravel())
        owner.append(np.repeat(np.searchsorted(soil_index, sel), len(p)))
    zc, r, owner = np.concatenate(zc), np.concatenate(r), np.concatenate(owner)
    px, py = np.concatenate(px), np.concatenate(py)
    volume = tvol[tmpl[soil]] * scale[soil] ** 3
    # The pebbles' own volume (their union; a clump's pebbles underfill its particle).
    fill = np.array([union_volume(ppos[first[k]:first[k + 1]], prad[first[k]:first[k + 1]]) / tvol[k]
                     for k in range(len(tvol))])
    pebble_volume = volume * fill[tmpl[soil]]

    surface = mean_surface(px, py, zc + r, plan)
    n_layers = layers
    edges = np.linspace(0.0, surface, n_layers + 1)
    solid = slab_solid_volumes(zc, r, owner, volume, edges)
    porosity = 1.0 - solid / (area * np.diff(edges))
    solid_pebbles = slab_solid_volumes(zc, r, owner, pebble_volume, edges)
    porosity_pebbles = 1.0 - solid_pebbles / (area * np.diff(edges))

    # Distinct touching soil-soil body pairs.
    g1, g2 = key1 >> 16, key2 >> 16
    soil_gid = gid[soil]
    order = np.argsort(soil_gid)
    def index_of(g):
        i = np.searchsorted(soil_gid[order], g)
        i = np.clip(i, 0, len(order) - 1)
        ok = soil_gid[order][i] == g
        return np.where(ok, order[i], -1)
    i1, i2 = index_of(g1), index_of(g2)
    keep = ((flags & 1) == 1) & (i1 >= 0) & (i2 >= 0) & (i1 != i2)
    pairs = np.unique(np.sort(np.stack([i1[keep], i2[keep]], axis=1), axis=1), axis=0)
    degree = np.bincount(pairs.ravel(), minlength=len(soil_gid)) if len(pairs) else np.zeros(len(soil_gid), int)
    z, zm, rattlers = coordination(degree)
    centre_z = x[soil][:, 2]
    slab_of = np.clip(np.searchsorted(edges, centre_z, side="right") - 1, 0, n_layers - 1)
    slabs = []
    for s in range(n_layers):
        members = slab_of == s
        sz, szm, sr = coordination(degree[members])
        slabs.append({
            "z_lo": float(edges[s]), "z_hi": float(edges[s + 1]), "porosity": float(porosity[s]),
            "porosity_pebbles": float(porosity_pebbles[s]),
            "bodies": int(np.sum(members)), "coordination": sz, "mechanical_coordination": szm,
            "rattlers": sr})
    bed_solid = float(np.sum(solid))
    out = {
        "checkpoint": str(path), "soil_bodies": int(soil.sum()), "geogrid_particles": int(grid.sum()),
        "surface_m": surface, "plan_m": [list(map(float, p)) for p in plan],
        "porosity": 1.0 - bed_solid / (area * surface),
        "porosity_pebbles": 1.0 - float(np.sum(solid_pebbles)) / (area * surface),
        "pebble_fill": [float(v) for v in fill], "coordination": z if z is not None else 0.0,
        "mechanical_coordination": zm if zm is not None else 0.0, "rattlers": rattlers, "slabs": slabs,
        "geogrid_mean_z_m": float(np.mean(x[grid][:, 2])) if grid.any() else None,
    }
    return out


def plot(result, png, label):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    s = result["slabs"]
    zmid = [0.5 * (a["z_lo"] + a["z_hi"]) for a in s]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8, 5), sharey=True)
    a1.plot([a["porosity"] for a in s], zmid, "o-", label="particles' mass volume")
    a1.plot([a["porosity_pebbles"] for a in s], zmid, "s--", label="pebbles' volume")
    a1.set_xlabel("porosity")
    a1.legend()
    a1.set_ylabel("height of the slab's middle (m)")
    a2.plot([a["coordination"] for a in s], zmid, "o-", label="Z")
    a2.plot([a["mechanical_coordination"] for a in s], zmid, "s--", label="Z_m (no rattlers)")
    a2.set_xlabel("coordination number (soil-soil)")
    a2.legend()
    for ax in (a1, a2):
        ax.axhline(result["surface_m"], color="k", lw=0.8)
        if result["geogrid_mean_z_m"] is not None:
            ax.axhline(result["geogrid_mean_z_m"], color="g", ls=":", label="geogrid")
        ax.grid(alpha=0.3)
    fig.suptitle(f"{label}: porosity {result['porosity']:.3f}, Z {result['coordination']:.2f}, "
                 f"Z_m {result['mechanical_coordination']:.2f}")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--layers", type=int, default=1, help="number of slabs (default 1: the whole bed)")
    ap.add_argument("--json")
    ap.add_argument("--png")
    ap.add_argument("--label", default="")
    a = ap.parse_args()
    try:
        result = profile(a.checkpoint, a.layers)
    except (OSError, KeyError) as e:
        sys.exit(f"bed_profile.py: {a.checkpoint}: not a readable checkpoint ({e})")
    for s in result["slabs"]:
        zc = s["coordination"]
        print(f"{s['z_lo']:.3f}-{s['z_hi']:.3f} m: porosity {s['porosity']:.3f} "
              f"(pebbles {s['porosity_pebbles']:.3f}), {s['bodies']} bodies, "
              f"Z {zc if zc is None else round(zc, 2)}, rattlers {s['rattlers']}")
    print(f"bed: surface {result['surface_m']:.4f} m, porosity {result['porosity']:.3f} "
          f"(pebbles {result['porosity_pebbles']:.3f}), "
          f"Z {result['coordination']:.2f}, Z_m {result['mechanical_coordination']:.2f}, "
          f"{result['soil_bodies']} soil bodies, {result['rattlers']} rattlers")
    if a.json:
        json.dump(result, open(a.json, "w"), indent=1)
    if a.png:
        plot(result, a.png, a.label or a.checkpoint)


if __name__ == "__main__":
    main()
