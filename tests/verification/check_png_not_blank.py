"""Checks that a rendered PNG exists, has the expected size and is not blank.

Not blank: at least --min-fraction of the pixels differ from the most common colour (the
background) and the image has at least --min-colours distinct colours (shaded spheres and colour
maps give hundreds; an empty scene or a scene of one flat colour gives a few). Exits 0 when all
hold, 1 naming what does not.

    pvpython tests/verification/check_png_not_blank.py IMAGE.png [--size W H]
        [--min-fraction 0.05] [--min-colours 100]
"""

import argparse
import os
import sys


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("png")
    p.add_argument("--size", type=int, nargs=2)
    p.add_argument("--min-fraction", type=float, default=0.05)
    p.add_argument("--min-colours", type=int, default=100)
    a = p.parse_args()
    if not os.path.isfile(a.png) or os.path.getsize(a.png) == 0:
        print("check_png_not_blank: no image %s" % a.png, file=sys.stderr)
        return 1

    import numpy
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOImage import vtkPNGReader

    reader = vtkPNGReader()
    reader.SetFileName(a.png)
    reader.Update()
    image = reader.GetOutput()
    width, height, _ = image.GetDimensions()
    pixels = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())[:, :3]
    colours, counts = numpy.unique(pixels, axis=0, return_counts=True)
    drawn = 1.0 - counts.max() / float(len(pixels))
    problems = []
    if a.size and [width, height] != a.size:
        problems.append("%dx%d pixels, expected %dx%d" % (width, height, a.size[0], a.size[1]))
    if drawn < a.min_fraction:
        problems.append("%.3f of the pixels differ from the background, expected >= %.3f"
                        % (drawn, a.min_fraction))
    if len(colours) < a.min_colours:
        problems.append("%d distinct colours, expected >= %d" % (len(colours), a.min_colours))
    if problems:
        print("check_png_not_blank: %s: %s" % (a.png, "; ".join(problems)), file=sys.stderr)
        return 1
    print("check_png_not_blank: %s: %dx%d, %.3f drawn, %d colours" % (a.png, width, height, drawn,
                                                                       len(colours)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
