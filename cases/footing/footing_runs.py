"""What the footing plot scripts read from a run (plot_footing.py, plot_sections.py): the
snapshots written as loading began and at the end, the geogrid sheets, the clumps' rotations.

Snapshots are pebbles_<step>.h5 (docs/OUTPUTS.md); their rows are sorted here by body gid (a
stable sort keeps each clump's pebbles in the same order in every snapshot).
"""
import glob
import re

import h5py
import numpy as np

GRID_RADIUS = 0.002  # the geogrid particles (cases/footing/make_case.py)


def load_start_step(summary):
    """The step at which loading began, the snapshot written then: the stage `load` of a driven
    run, or the first held load (`load_<P>kPa`, make_case.py ladder_stages) of a maintained-load
    run."""
    steps = 0
    for st in summary["stages"]:
        if st["name"] == "load" or re.fullmatch(r"load_\d+kPa", st["name"]):
            return steps
        steps += st["steps"]
    raise SystemExit(f"{summary['case']}: no stage named 'load' or 'load_<P>kPa'")


def last_step(folder):
    files = sorted(glob.glob(f"{folder}/pebbles_*.h5"))
    if not files:
        raise SystemExit(f"{folder}: no pebbles_*.h5 snapshots")
    return int(files[-1][-12:-3])


def read_snapshot(folder, step):
    """Pebble fields sorted by body gid, and the contact and bond groups as written."""
    with h5py.File(f"{folder}/pebbles_{step:09d}.h5", "r") as f:
        gid = f["body_gid"][:]
        order = np.argsort(gid, kind="stable")
        snap = {k: f[k][:][order] for k in ("body_gid", "position", "radius")}
        for group in ("contacts", "bonds"):
            if group in f:
                snap[group] = {k: v[:] for k, v in f[group].items()}
    return snap


def load_snapshots(folder, summary):
    """(snapshot as loading began, last snapshot); they must hold the same pebbles."""
    start, end = read_snapshot(folder, load_start_step(summary)), read_snapshot(folder, last_step(folder))
    if not np.array_equal(start["body_gid"], end["body_gid"]):
        raise SystemExit(f"{folder}: the first and last snapshots of loading hold other pebbles")
    return start, end


def sheet_index(z, gap=0.02):
    """Sheet of each geogrid particle from its height, top sheet 0: a new sheet below a gap."""
    order = np.argsort(-z)
    sheet = np.zeros(len(z), dtype=int)
    k = 0
    for a, b in zip(order, order[1:]):
        if z[a] - z[b] > gap:
            k += 1
        sheet[b] = k
    return sheet


def is_grid(snap):
    return np.abs(snap["radius"] - GRID_RADIUS) < 1e-9


def clump_rotations_deg(start, end):
    """Rotation of each clump between two snapshots: gids, centres at the end and the angle (deg)
    of the best rigid rotation of its pebble centres (Kabsch, exact for a rigid body). Bodies of
    fewer than 3 pebbles (spheres, the geogrid) have no measurable turn and are left out."""
    gid = start["body_gid"]
    first = np.flatnonzero(np.r_[True, gid[1:] != gid[:-1]])
    counts = np.diff(np.r_[first, len(gid)])
    clumps = counts >= 3
    first, counts = first[clumps], counts[clumps]
    angles, centres = np.empty(len(first)), np.empty((len(first), 3))
    for n in np.unique(counts):  # one batched SVD per pebble count
        sel = counts == n
        idx = first[sel][:, None] + np.arange(n)[None, :]
        p0, p1 = start["position"][idx], end["position"][idx]
        c1 = p1.mean(axis=1)
        h = np.einsum("bki,bkj->bij", p0 - p0.mean(axis=1, keepdims=True), p1 - c1[:, None, :])
        u, _, vt = np.linalg.svd(h)
        d = np.sign(np.linalg.det(np.einsum("bji,bkj->bik", vt, u)))
        vt[:, 2, :] *= d[:, None]
        r = np.einsum("bji,bkj->bik", vt, u)  # R = V diag(1, 1, d) U^T
        cos = np.clip((np.trace(r, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
        angles[sel], centres[sel] = np.degrees(np.arccos(cos)), c1
    return gid[first], centres, angles


def family(summary):
    """The run's series for the plots: particles and resolution ("clumps d45"), from the case name."""
    m = re.search(r"_d(\d+)$", summary["case"])
    return summary["particles"] + (f" d{m.group(1)}" if m else "")
