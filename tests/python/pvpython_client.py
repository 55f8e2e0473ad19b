"""Open a pddo run with ParaView (run by pvpython, not pytest): the .pvd and the HDF5 series
through its XDMF sidecar, step through every time, then render the last snapshot coloured by
phase. Prints one JSON object for tests/python/test_clients.py to check.

    xvfb-run -a pvpython tests/python/pvpython_client.py RUN_DIR NAME OUT.png
"""

import json
import sys

from paraview import servermanager
from paraview.simple import (
    ColorBy,
    GetColorTransferFunction,
    OpenDataFile,
    SaveScreenshot,
    Show,
    CreateView,
)
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy

run, name, png = sys.argv[1], sys.argv[2], sys.argv[3]


def arrays(data):
    point = data.GetPointData()
    return [point.GetArrayName(i) for i in range(point.GetNumberOfArrays())]


def series(path, with_time_value):
    reader = OpenDataFile(path)
    steps = []
    for t in reader.TimestepValues:
        reader.UpdatePipeline(t)
        data = servermanager.Fetch(reader)
        step = {
            "time": t,
            "points": data.GetNumberOfPoints(),
            "cells": data.GetNumberOfCells(),
            "arrays": arrays(data),
        }
        if with_time_value:
            step["time_value"] = data.GetFieldData().GetArray("TimeValue").GetValue(0)
        steps.append(step)
    return reader, steps


pvd, pvd_steps = series(f"{run}/{name}.pvd", True)
xdmf_reader = OpenDataFile(f"{run}/{name}.xdmf")
_, xdmf_steps = series(f"{run}/{name}.xdmf", False)

# the last snapshot, flat colours by phase (wall -1 grey, 0 blue, 1 red), one square of
# `size` pixels per point, nothing lit
last = pvd.TimestepValues[-1]
pvd.UpdatePipeline(last)
data = servermanager.Fetch(pvd)
x0, x1, y0, y1, _, _ = data.GetBounds()
size = 8
spacing = float(sys.argv[4])
width = int(round((x1 - x0) / spacing + 1)) * size
height = int(round((y1 - y0) / spacing + 1)) * size
view = CreateView("RenderView")
view.ViewSize = [width, height]
view.ViewTime = last
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.0, 0.0, 0.0]
display = Show(pvd, view)
display.SetRepresentationType("Points")
display.PointSize = size
display.Ambient = 1.0
display.Diffuse = 0.0
ColorBy(display, ("POINTS", "phase"))
lut = GetColorTransferFunction("phase")
lut.InterpretValuesAsCategories = 1
lut.Annotations = ["-1", "wall", "0", "0", "1", "1"]
lut.IndexedColors = [0.5, 0.5, 0.5, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0]
display.SetScalarBarVisibility(view, False)
cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
view.CameraPosition = [cx, cy, 1.0]
view.CameraFocalPoint = [cx, cy, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 0.5 * (y1 - y0 + spacing)
SaveScreenshot(png, view, ImageResolution=[width, height])

image = vtkPNGReader()
image.SetFileName(png)
image.Update()
pixels = vtk_to_numpy(image.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
lit = (pixels.sum(axis=1) > 30).sum()
red = ((pixels[:, 0] > 200) & (pixels[:, 1] < 60) & (pixels[:, 2] < 60)).sum()
print(json.dumps({
    "pvd": pvd_steps,
    "xdmf": xdmf_steps,
    "xdmf_reader": xdmf_reader.GetXMLName(),
    "drop_pixels": int(red),
    "lit_pixels": int(lit),
}))
