"""Checks that ParaView itself reads a pebble snapshot series written by io::SnapshotWriter.

Opens <dir>/<basename>.xdmf with ParaView's XDMF reader, updates the pipeline at every time
step and checks, at each one, the number of points, that every point is a vertex cell (so the
pebbles show in the Points representation) and the range of the radius array. Exits 0 when all
hold, 1 with a message naming the step when one does not, 2 when the series cannot be opened.

    pvpython tests/mpi/read_snapshots_paraview.py OUT_DIR --points 10 \
        --radius-min 0.002 --radius-max 0.004 [--times 2] [--basename pebbles]

No display is needed (nothing is rendered). XDMFReader is the default because in ParaView 5.11
the Xdmf3 readers (Xdmf3ReaderS/T) read the points and arrays of a Polyvertex topology without
connectivity but make no cells, so --reader Xdmf3ReaderS fails the vertex-cell check.
"""

import argparse
import math
import os
import sys


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", help="folder holding <basename>.xdmf and its .h5 files")
    parser.add_argument("--basename", default="pebbles")
    parser.add_argument("--points", type=int, required=True, help="points expected at every step")
    parser.add_argument("--radius-min", type=float, required=True)
    parser.add_argument("--radius-max", type=float, required=True)
    parser.add_argument("--times", type=int, help="number of time steps expected")
    parser.add_argument("--reader", default="XDMFReader",
                        choices=["XDMFReader", "Xdmf3ReaderS", "Xdmf3ReaderT"])
    parser.add_argument("--rel-tol", type=float, default=1e-12,
                        help="relative tolerance on the radius range")
    return parser.parse_args()


def open_series(reader_name, xdmf):
    from paraview import simple

    # An absolute path: the Xdmf3 readers abort on a bare file name without a folder.
    if reader_name == "XDMFReader":
        return simple.XDMFReader(FileNames=[xdmf])
    return getattr(simple, reader_name)(FileName=[xdmf])


def first_dataset(data):
    """The reader's output, or its first leaf when the reader returns a multiblock."""
    while data is not None and data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0) if data.GetNumberOfBlocks() > 0 else None
    return data


def check_step(data, time, args):
    """Returns the problems found in the dataset of one time step (empty list: all good)."""
    if data is None:
        return ["t=%r: the reader returned no dataset" % time]
    problems = []
    points = data.GetNumberOfPoints()
    if points != args.points:
        problems.append("t=%r: %d points, expected %d" % (time, points, args.points))
    cells = data.GetNumberOfCells()
    if cells != points:
        problems.append("t=%r: %d cells for %d points, expected one vertex cell per point"
                        % (time, cells, points))
    radius = data.GetPointData().GetArray("radius")
    if radius is None:
        return problems + ["t=%r: no point array 'radius'" % time]
    low, high = radius.GetRange()
    for label, got, want in (("min", low, args.radius_min), ("max", high, args.radius_max)):
        if not math.isclose(got, want, rel_tol=args.rel_tol, abs_tol=0.0):
            problems.append("t=%r: radius %s %r, expected %r" % (time, label, got, want))
    return problems


def main():
    args = parse_arguments()
    xdmf = os.path.abspath(os.path.join(args.out_dir, args.basename + ".xdmf"))
    if not os.path.isfile(xdmf):
        print("read_snapshots_paraview: no series index %s" % xdmf, file=sys.stderr)
        return 2

    from paraview import servermanager

    reader = open_series(args.reader, xdmf)
    reader.UpdatePipelineInformation()
    values = reader.TimestepValues  # a bare number when the series has one step
    times = list(values) if hasattr(values, "__len__") else [values]
    if not times:
        print("read_snapshots_paraview: %s has no time steps for %s" % (xdmf, args.reader),
              file=sys.stderr)
        return 2
    problems = []
    if args.times is not None and len(times) != args.times:
        problems.append("%d time steps, expected %d" % (len(times), args.times))
    for time in times:
        reader.UpdatePipeline(time)
        problems += check_step(first_dataset(servermanager.Fetch(reader)), time, args)

    if problems:
        print("read_snapshots_paraview: %s read with %s:" % (xdmf, args.reader), file=sys.stderr)
        for problem in problems:
            print("  " + problem, file=sys.stderr)
        return 1
    print("read_snapshots_paraview: %s read with %s: %d time steps, %d points each, radius in "
          "[%r, %r]" % (xdmf, args.reader, len(times), args.points, args.radius_min,
                        args.radius_max))
    return 0


if __name__ == "__main__":
    sys.exit(main())
