"""Renders one snapshot of a dem run folder to a PNG with ParaView: pebbles, walls, contacts, bonds.

Pebbles are spheres of their radius, coloured by speed (|velocity|), body id or height; walls are
semi-transparent grey surfaces; contacts are tubes between the pebble centres (or a pebble centre
and its wall contact point), thicker and brighter with their normal force; bonds (with --bonds)
are lines, intact ones dark and broken ones red. Contacts lie inside the spheres: --cut AXIS
leaves out the pebbles below the middle of the bed along AXIS (x, y, z; or -x, -y, -z for those
above), so the contact network shows there, and --pebble-opacity makes them see-through. A kind
whose index is missing, or has no grid at the chosen time (ParaView would show its nearest step
instead), is not drawn.

    xvfb-run -a pvpython docs/tools/render_snapshot.py OUT_DIR PNG [--step first|last|N]
        [--colour speed|body|height] [--no-contacts] [--bonds] [--no-walls] [--cut AXIS]
        [--pebble-opacity 1] [--view iso|top|side|front] [--zoom 1.0] [--size 1600 1000]
        [--levels N]

--levels posterises each colour channel to N levels (0 and 255 kept), which makes the PNG much
smaller. docs/images/settling_bed.png is the end of cases/settling_bed/mini.toml:
    render_snapshot.py OUT settling_bed.png --cut y --colour height --size 960 720 --zoom 1.2 \
        --levels 24

OUT_DIR holds pebbles.xdmf and, where the run had any, contacts.xdmf, bonds.xdmf and walls.xdmf
(docs/OUTPUTS.md). Tested by tests/verification (verification_snapshot_render_np2).
"""

import argparse
import os
import sys

VIEWS = {  # camera direction (from the focal point) and view up
    "iso": ([1.0, -1.6, 1.1], [0.0, 0.0, 1.0]),
    "top": ([0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
    "side": ([0.0, -1.0, 0.0], [0.0, 0.0, 1.0]),
    "front": ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
}


def parse_arguments():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out_dir")
    p.add_argument("png")
    p.add_argument("--step", default="last", help="first, last, or a step number")
    p.add_argument("--colour", default="speed", choices=["speed", "body", "height"])
    p.add_argument("--no-contacts", action="store_true")
    p.add_argument("--no-walls", action="store_true")
    p.add_argument("--bonds", action="store_true")
    p.add_argument("--cut", choices=["x", "y", "z", "-x", "-y", "-z"],
                   help="leave out the pebbles on the low (-: high) side of the bed's middle")
    p.add_argument("--pebble-opacity", type=float, default=1.0)
    p.add_argument("--view", default="iso", choices=sorted(VIEWS))
    p.add_argument("--zoom", type=float, default=1.0, help="> 1 comes closer")
    p.add_argument("--size", type=int, nargs=2, default=[1600, 1000])
    p.add_argument("--levels", type=int, help="posterise to this many levels per channel (2-255)")
    return p.parse_args()


def open_index(out_dir, name):
    """The reader of <name>.xdmf and its times, or (None, []) when there is no such index."""
    from paraview import simple

    path = os.path.abspath(os.path.join(out_dir, name + ".xdmf"))
    if not os.path.isfile(path):
        return None, []
    reader = simple.XDMFReader(FileNames=[path])
    reader.UpdatePipelineInformation()
    values = reader.TimestepValues  # a bare number when the series has one step
    times = [float(v) for v in values] if hasattr(values, "__len__") else [float(values)]
    return reader, times


def pick_time(times, step, out_dir):
    if step == "first":
        return times[0]
    if step == "last":
        return times[-1]
    import re
    path = os.path.join(out_dir, "pebbles.xdmf")
    text = open(path).read()
    grids = re.findall(r'Name="step_(\d+)"[^>]*>\s*<Time Value="([^"]+)"', text)
    for grid_step, value in grids:
        if int(grid_step) == int(step):
            return float(value)
    sys.exit("render_snapshot: step %s is not in %s" % (step, path))


def colour_map(display, view, array, data_range, preset, title, position):
    """Colours the display by array = (association, name[, "Magnitude"]) over data_range."""
    from paraview import simple

    simple.ColorBy(display, array)
    lut = simple.GetColorTransferFunction(array[1])
    lut.ApplyPreset(preset, True)
    if len(array) > 2:
        lut.VectorMode = array[2]
    low, high = data_range
    # Colour maps are shared by array name (bonds have a normal_force too): keep this range.
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(low, high if high > low else low + 1.0)
    display.SetScalarBarVisibility(view, True)
    bar = simple.GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    bar.TitleFontSize = bar.LabelFontSize = 14
    bar.WindowLocation = "Any Location"
    bar.Position = position


def cut_away(source, bounds, axis):
    """The pebbles on the far side of the plane through the middle of their bounds."""
    from paraview import simple

    normal = [0.0, 0.0, 0.0]
    normal["xyz".index(axis[-1])] = -1.0 if axis.startswith("-") else 1.0
    clip = simple.Clip(Input=source, ClipType="Plane", Crinkleclip=1)
    clip.ClipType.Origin = [0.5 * (bounds[2 * i] + bounds[2 * i + 1]) for i in range(3)]
    clip.ClipType.Normal = normal
    clip.Invert = 0  # keep the side the normal points to
    return clip


def show_pebbles(reader, view, a):
    from paraview import simple

    bounds = reader.GetDataInformation().GetBounds()
    source = simple.Calculator(Input=reader, ResultArrayName="height", Function="coordsZ")
    if a.cut:
        source = cut_away(source, bounds, a.cut)
    glyph = simple.Glyph(Input=source, GlyphType="Sphere")
    glyph.ScaleArray = ["POINTS", "radius"]
    glyph.ScaleFactor = 2.0  # the unit sphere source has diameter 1
    glyph.GlyphMode = "All Points"
    glyph.GlyphType.ThetaResolution = 20
    glyph.GlyphType.PhiResolution = 14
    display = simple.Show(glyph, view)
    display.Opacity = a.pebble_opacity
    if a.colour == "speed":
        colour_map(display, view, ("POINTS", "velocity", "Magnitude"),
                   reader.PointData["velocity"].GetRange(-1), "Cool to Warm", "speed [m/s]",
                   [0.87, 0.55])
    elif a.colour == "body":
        colour_map(display, view, ("POINTS", "body_gid"), reader.PointData["body_gid"].GetRange(),
                   "Rainbow Uniform", "body id", [0.87, 0.55])
    else:
        colour_map(display, view, ("POINTS", "height"), (bounds[4], bounds[5]), "Cool to Warm",
                   "height z [m]", [0.87, 0.55])


def show_walls(reader, view, _):
    from paraview import simple

    display = simple.Show(reader, view)
    simple.ColorBy(display, None)
    display.DiffuseColor = [0.55, 0.6, 0.65]
    display.Opacity = 0.2


def show_contacts(reader, view, radius):
    """Tubes from radius / 20 (no force) to radius / 2.5 (the largest force)."""
    from paraview import simple

    points = simple.CellDatatoPointData(Input=reader)  # a contact's two ends are its own
    points.PassCellData = 1
    tube = simple.Tube(Input=simple.ExtractSurface(Input=points))  # Tube takes polygonal data
    tube.Scalars = ["POINTS", "normal_force"]
    tube.VaryRadius = "By Scalar"
    tube.Radius = radius / 20.0
    tube.RadiusFactor = 8.0
    tube.NumberofSides = 10
    display = simple.Show(tube, view)
    colour_map(display, view, ("POINTS", "normal_force"),
               reader.CellData["normal_force"].GetRange(), "Viridis (matplotlib)",
               "contact normal force [N]", [0.87, 0.08])


def show_bonds(reader, view, _):
    from paraview import simple

    display = simple.Show(reader, view)
    display.LineWidth = 2.0
    display.RenderLinesAsTubes = 1
    simple.ColorBy(display, ("CELLS", "broken"))
    lut = simple.GetColorTransferFunction("broken")
    lut.InterpretValuesAsCategories = 1
    lut.Annotations = ["0", "intact", "1", "broken"]
    lut.IndexedColors = [0.15, 0.15, 0.15, 0.9, 0.1, 0.1]
    display.SetScalarBarVisibility(view, False)


def place_camera(view, direction, up, zoom):
    camera = view.GetActiveCamera()
    camera.SetFocalPoint(0.0, 0.0, 0.0)
    camera.SetPosition(*direction)
    camera.SetViewUp(*up)
    view.ResetCamera()
    camera.Dolly(zoom)


def posterise(png, levels):
    """Rewrites the PNG with each channel rounded to `levels` evenly spaced values."""
    import numpy
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter

    reader = vtkPNGReader()
    reader.SetFileName(png)
    reader.Update()
    image = reader.GetOutput()
    pixels = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())
    step = 255.0 / (levels - 1)
    pixels[:] = numpy.rint(numpy.rint(pixels / step) * step).astype(pixels.dtype)
    image.GetPointData().GetScalars().Modified()
    writer = vtkPNGWriter()
    writer.SetCompressionLevel(9)
    writer.SetFileName(png)
    writer.SetInputData(image)
    writer.Write()


def main():
    a = parse_arguments()
    from paraview import simple

    pebbles, times = open_index(a.out_dir, "pebbles")
    if pebbles is None or not times:
        sys.exit("render_snapshot: no pebble series in %s" % a.out_dir)
    t = pick_time(times, a.step, a.out_dir)
    view = simple.GetActiveViewOrCreate("RenderView")
    view.ViewSize = a.size
    view.ViewTime = t
    if hasattr(view, "UseColorPaletteForBackground"):  # ParaView >= 5.10
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    view.OrientationAxesVisibility = 1
    pebbles.UpdatePipeline(t)  # ranges and bounds below are those of time t
    show_pebbles(pebbles, view, a)
    radius = pebbles.PointData["radius"].GetRange()[0]
    for name, show, wanted in [("walls", show_walls, not a.no_walls),
                               ("contacts", show_contacts, not a.no_contacts),
                               ("bonds", show_bonds, a.bonds)]:
        reader, kind_times = open_index(a.out_dir, name) if wanted else (None, [])
        if reader is not None and t in kind_times:
            reader.UpdatePipeline(t)
            show(reader, view, radius)
    direction, up = VIEWS[a.view]
    place_camera(view, direction, up, a.zoom)
    simple.Render(view)
    simple.SaveScreenshot(a.png, view, ImageResolution=a.size)
    if a.levels:
        posterise(a.png, max(2, min(a.levels, 255)))
    print("render_snapshot: %s at t = %r s -> %s" % (a.out_dir, t, a.png))


if __name__ == "__main__":
    main()
