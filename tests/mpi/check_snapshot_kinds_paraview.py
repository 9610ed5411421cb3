"""Checks every kind of a snapshot series (pebbles, contacts, bonds, walls) in ParaView's reader.

The oracle is the snapshot files themselves, read with the HDF5 tools (h5ls, h5dump): for each
kind, the index must exist exactly when some file holds records of the kind (the pebble index
always), list exactly the times of the files that hold some, and at each of them ParaView's XDMF
reader must give nodes x records points, one cell of the kind's type per record, and every array
of the file with one tuple per record (point data for pebbles, cell data for the others). With
--summary, the last snapshot must also hold summary.json's final contacts (pairs + wall touches)
and its bonds (intact + broken, and the broken ones by the broken array). Exits 0 when all hold,
1 listing what does not, 2 when the folder holds no snapshot.

    pvpython tests/mpi/check_snapshot_kinds_paraview.py OUT_DIR [--basename pebbles]
        [--require contacts bonds walls] [--summary OUT_DIR/summary.json]

No display is needed (nothing is rendered).
"""

import argparse
import glob
import json
import os
import re
import subprocess
import sys

# name: (HDF5 group, nodes per record, geometry dataset, VTK cell types accepted)
KINDS = {
    "pebbles": ("", 1, "position", {1, 2}),       # VTK_VERTEX, VTK_POLY_VERTEX
    "contacts": ("contacts", 2, "ends", {3, 4}),  # VTK_LINE, VTK_POLY_LINE
    "bonds": ("bonds", 2, "ends", {3, 4}),
    "walls": ("walls", 3, "corners", {5}),        # VTK_TRIANGLE
}


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("--basename", default="pebbles")
    parser.add_argument("--require", nargs="*", default=[], choices=sorted(KINDS),
                        help="kinds that must have records in at least one snapshot")
    parser.add_argument("--summary", help="summary.json of the run, checked against the last step")
    return parser.parse_args()


def run_tool(arguments):
    return subprocess.run(arguments, check=True, capture_output=True, text=True).stdout


def read_file(path):
    """step, time and {dataset path: (rows, width)} of one snapshot file, by the HDF5 tools."""
    shapes = {}
    for line in run_tool(["h5ls", "-r", path]).splitlines():
        match = re.match(r"^/(\S+)\s+Dataset \{(\d+)(?:, (\d+))?\}", line)
        if match:
            shapes[match.group(1)] = (int(match.group(2)), int(match.group(3) or 1))
    attributes = {}
    for name in ("step", "time"):
        text = run_tool(["h5dump", "-m", "%.17g", "-a", name, path])
        attributes[name] = float(re.search(r"\(0\): (\S+)", text).group(1))
    return {"step": int(attributes["step"]), "time": attributes["time"], "shapes": shapes}


def kind_arrays(kind, shapes):
    """records of the kind in a file (0 if its group is absent) and {array: (rows, width)}."""
    group, nodes, geometry, _ = KINDS[kind]
    prefix = group + "/" if group else ""
    arrays = {name[len(prefix):]: shape for name, shape in shapes.items()
              if name.startswith(prefix) and "/" not in name[len(prefix):]}
    if geometry not in arrays:
        return 0, {}
    records = arrays.pop(geometry)[0] // nodes
    return records, arrays


def index_path(out_dir, basename, kind):
    if kind == "pebbles":
        name = basename
    else:
        name = kind if basename == "pebbles" else basename + "_" + kind
    return os.path.abspath(os.path.join(out_dir, name + ".xdmf"))


def time_values(reader):
    reader.UpdatePipelineInformation()
    values = reader.TimestepValues  # a bare number when the series has one step
    return list(values) if hasattr(values, "__len__") else [values]


def leaf(data):
    while data is not None and data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0) if data.GetNumberOfBlocks() > 0 else None
    return data


def check_step(kind, data, expected, where):
    """Problems of one dataset read by ParaView against the file's counts (empty: all good)."""
    records, arrays = expected
    _, nodes, _, cell_types = KINDS[kind]
    if data is None:
        return [where + ": the reader returned no dataset"]
    problems = []
    if data.GetNumberOfPoints() != nodes * records:
        problems.append("%s: %d points, expected %d" % (where, data.GetNumberOfPoints(),
                                                        nodes * records))
    if data.GetNumberOfCells() != records:
        problems.append("%s: %d cells, expected %d" % (where, data.GetNumberOfCells(), records))
    types = {data.GetCellType(c) for c in range(data.GetNumberOfCells())}
    if not types <= cell_types:
        problems.append("%s: cell types %s, expected %s" % (where, sorted(types),
                                                             sorted(cell_types)))
    attributes = data.GetPointData() if nodes == 1 else data.GetCellData()
    for name, (rows, width) in sorted(arrays.items()):
        array = attributes.GetArray(name)
        if array is None:
            problems.append("%s: no array '%s'" % (where, name))
        elif (array.GetNumberOfTuples(), array.GetNumberOfComponents()) != (rows, width):
            problems.append("%s: array '%s' is %dx%d, the file's %dx%d" % (
                where, name, array.GetNumberOfTuples(), array.GetNumberOfComponents(), rows,
                width))
    return problems


def check_kind(kind, files, args):
    """Problems of one kind's index; also returns the last dataset read (or None)."""
    from paraview import servermanager, simple

    xdmf = index_path(args.out_dir, args.basename, kind)
    expected = {f["time"]: kind_arrays(kind, f["shapes"]) for f in files}
    with_records = sorted(t for t, (records, _) in expected.items() if records > 0)
    if not with_records and kind != "pebbles":
        if kind in args.require:
            return ["%s: no snapshot holds any (required)" % kind], None
        return (["%s: %s exists but no snapshot holds any" % (kind, xdmf)]
                if os.path.exists(xdmf) else []), None
    if not os.path.isfile(xdmf):
        return ["%s: no index %s" % (kind, xdmf)], None
    reader = simple.XDMFReader(FileNames=[xdmf])
    times = time_values(reader) if with_records else []
    if times != with_records:
        return ["%s: index times %r, the files with records %r" % (kind, times, with_records)], None
    problems, data = [], None
    for time in times:
        reader.UpdatePipeline(time)
        data = leaf(servermanager.Fetch(reader))
        problems += check_step(kind, data, expected[time], "%s t=%r" % (kind, time))
    print("check_snapshot_kinds_paraview: %s: %d time steps, records %s" % (
        kind, len(times), [expected[t][0] for t in times]))
    return problems, data if times and times[-1] == max(expected) else None


def broken_count(data):
    array = data.GetCellData().GetArray("broken")
    return sum(int(array.GetValue(c)) for c in range(array.GetNumberOfTuples()))


def check_summary(path, last_file, last_data):
    """The last snapshot against the run's own counts in summary.json."""
    with open(path) as stream:
        summary = json.load(stream)
    problems = []
    contacts = summary["final"]["contacts"] + summary["final"]["wall_contacts"]
    got = kind_arrays("contacts", last_file["shapes"])[0]
    if got != contacts:
        problems.append("last snapshot: %d contacts, summary.json final %d" % (got, contacts))
    bonds = summary.get("bonds")
    if bonds:
        broken = bonds["broken_tension"] + bonds["broken_shear"]
        got = kind_arrays("bonds", last_file["shapes"])[0]
        if got != bonds["intact"] + broken:
            problems.append("last snapshot: %d bonds, summary.json %d" % (
                got, bonds["intact"] + broken))
        if last_data.get("bonds") is not None and broken_count(last_data["bonds"]) != broken:
            problems.append("last snapshot: %d broken bonds read by ParaView, summary.json %d" % (
                broken_count(last_data["bonds"]), broken))
    return problems


def main():
    args = parse_arguments()
    names = sorted(glob.glob(os.path.join(args.out_dir, args.basename + "_[0-9]*.h5")))
    if not names:
        print("check_snapshot_kinds_paraview: no %s_*.h5 in %s" % (args.basename, args.out_dir),
              file=sys.stderr)
        return 2
    files = sorted((read_file(name) for name in names), key=lambda f: f["step"])
    problems, last_data = [], {}
    for kind in KINDS:
        found, last_data[kind] = check_kind(kind, files, args)
        problems += found
    if args.summary:
        problems += check_summary(args.summary, files[-1], last_data)
    if problems:
        print("check_snapshot_kinds_paraview: %s:" % args.out_dir, file=sys.stderr)
        for problem in problems:
            print("  " + problem, file=sys.stderr)
        return 1
    print("check_snapshot_kinds_paraview: %s: %d snapshot files, every kind as written" % (
        args.out_dir, len(files)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
