#!/usr/bin/pvbatch
"""Renders a nozzle case the way ParaView users see it (paper's Figs. 11-12): the flow's
axial section coloured by fiberAzz (binned DEM orientation; cells without fibers grey) or by |U|,
the wall as a faint surface, and the fibers of one DEM frame as tubes coloured by p_z p_z, with
labelled colour bars and a title.

Usage: pvbatch postproc/plots/renderNozzle.py CASE OUT.png [--time T|last] [--field fiberAzz|U]
       (Debian's ParaView renders through X: without a display, prefix xvfb-run -a)
Reads CASE/<name>.foam (created if missing) and CASE/dem/fibers.xmf when present.
"""
import argparse
import os
import sys

from paraview.simple import (ColorBy, CreateView, ExtractBlock, ExtractSurface, GetColorTransferFunction, GetScalarBar,
                             MergeBlocks, OpenFOAMReader, Render, SaveScreenshot, Show, Slice, Text, Threshold, Tube,
                             XDMFReader)

BLACK = [0.0, 0.0, 0.0]


def labelBar(view, lut, title):
    """A colour bar with black text (ParaView's default is white: invisible on the white background)."""
    bar = GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = BLACK
    bar.LabelColor = BLACK
    bar.TitleFontSize = 20
    bar.LabelFontSize = 18
    bar.RangeLabelFormat = "%-#.2g"
    bar.ScalarBarLength = 0.3
    return bar


def args():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("case")
    p.add_argument("out")
    p.add_argument("--time", default="last")
    p.add_argument("--field", default="auto")
    p.add_argument("--size", default="900x1400")
    return p.parse_args()


def main():
    a = args()
    case = os.path.abspath(a.case)
    foam = os.path.join(case, os.path.basename(case) + ".foam")
    if not os.path.exists(os.path.join(case, "constant", "polyMesh")):
        sys.exit(f"renderNozzle: error: {case} has no constant/polyMesh (run the case's Allrun first)")
    if not os.path.exists(foam):
        open(foam, "w").close()
    w, h = (int(v) for v in a.size.split("x"))
    view = CreateView("RenderView")
    view.ViewSize = [w, h]
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    view.OrientationAxesVisibility = 0

    flow = OpenFOAMReader(FileName=foam)
    flow.MeshRegions = ["internalMesh"]
    flow.UpdatePipelineInformation()
    times = list(flow.TimestepValues) if flow.TimestepValues else [0.0]
    flowTime = times[-1]
    flow.UpdatePipeline(flowTime)
    cellArrays = list(flow.CellArrays)
    field = a.field if a.field != "auto" else ("fiberAzz" if "fiberAzz" in cellArrays else "U")
    if field not in cellArrays:
        sys.exit(f"renderNozzle: error: field '{field}' not in {foam} (has {', '.join(cellArrays)})")

    section = Slice(Input=flow)
    section.SliceType = "Plane"
    section.SliceType.Origin = [0, 0, 0]
    section.SliceType.Normal = [0, 1, 0]
    sd = Show(section, view)
    coloured, cd = section, sd
    if field == "U":
        ColorBy(sd, ("POINTS", "U", "Magnitude"))
    elif "fiberCount" in cellArrays:
        # Binned fiber fields are undefined where no fiber was counted: those cells stay grey.
        ColorBy(sd, None)
        sd.DiffuseColor = [0.85, 0.85, 0.85]
        coloured = Threshold(Input=section)
        coloured.Scalars = ["CELLS", "fiberCount"]
        coloured.LowerThreshold = 0.5
        coloured.UpperThreshold = 1e30
        cd = Show(coloured, view)
        ColorBy(cd, ("CELLS", field))
    else:
        ColorBy(sd, ("CELLS", field))
    cd.SetScalarBarVisibility(view, True)
    lut = GetColorTransferFunction(field)
    lut.ApplyPreset("Viridis (matplotlib)", True)
    if field == "fiberAzz":
        lut.RescaleTransferFunction(0.0, 1.0)
    titles = {"U": "|U| (m/s)", "fiberAzz": "A_zz of the fibers (DEM, per cell)"}
    labelBar(view, lut, titles.get(field, field))

    wall = ExtractSurface(Input=flow)
    wd = Show(wall, view)
    wd.Opacity = 0.12
    wd.DiffuseColor = [0.5, 0.5, 0.5]
    ColorBy(wd, None)

    xmf = os.path.join(case, "dem", "fibers.xmf")
    if os.path.exists(xmf):
        dem = XDMFReader(FileNames=[xmf])
        dem.UpdatePipelineInformation()
        demTimes = list(dem.TimestepValues) if dem.TimestepValues else [0.0]
        t = demTimes[-1] if a.time == "last" else float(a.time)
        fibers = ExtractBlock(Input=dem)
        fibers.Selectors = ["/Root/fibers"]
        # Polylines of the fiber axes; Tube needs polydata, not the reader's multiblock.
        tubes = Tube(Input=ExtractSurface(Input=MergeBlocks(Input=fibers)))
        tubes.Radius = 3.5e-6
        tubes.NumberofSides = 8
        tubes.UpdatePipeline(t)
        td = Show(tubes, view)
        ColorBy(td, ("CELLS", "pzpz"))
        plut = GetColorTransferFunction("pzpz")
        plut.ApplyPreset("Cool to Warm", True)
        plut.RescaleTransferFunction(0.0, 1.0)
        td.SetScalarBarVisibility(view, True)
        labelBar(view, plut, "fiber p_z p_z")
        view.ViewTime = t
        print(f"renderNozzle: fibers of {xmf} at t = {t:g} s")

    title = Text(Text=f"{os.path.basename(case)}: section y = 0 coloured by {field}" +
                 (f", fibers at t = {view.ViewTime:g} s" if os.path.exists(xmf) else "") + " (flow toward -z)")
    tdisp = Show(title, view)
    tdisp.Color = BLACK
    tdisp.FontSize = 18
    tdisp.WindowLocation = "Upper Center"

    view.CameraPosition = [0, -0.02, 0.0025]
    view.CameraFocalPoint = [0, 0, 0.0025]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    Render(view)
    SaveScreenshot(a.out, view, ImageResolution=[w, h])
    print(f"renderNozzle: flow {foam} (time {flowTime:g}, coloured by {field}) -> {a.out}")


if __name__ == "__main__":
    main()
