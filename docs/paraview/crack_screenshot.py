"""The README's ParaView screenshot: a run's crack over its particles, from `ctdem export`.

Run with ParaView's batch interpreter (Debian: apt-get install paraview python3-paraview
xvfb; Debian's build needs an X display, which xvfb-run gives it; a build with EGL or OSMesa
takes `pvbatch --force-offscreen-rendering` instead):

    ctdem export results/mortar/D30_a000_s0/sim.h5 -o results/mortar/D30_a000_s0/vtk
    xvfb-run -a pvbatch docs/paraview/crack_screenshot.py \
        results/mortar/D30_a000_s0/vtk docs/paraview/d30_crack.png

The particles are Point Gaussian splats of their own radius coloured by their horizontal
displacement (the two halves of the split move apart), the crack (broken bonds) red lines on
top, the force chains black, at the last state of the series.
"""

import sys

from paraview.simple import (
    ColorBy,
    GetActiveViewOrCreate,
    GetColorTransferFunction,
    GetScalarBar,
    PVDReader,
    ResetCamera,
    SaveScreenshot,
    Show,
)

folder, png = sys.argv[1], sys.argv[2]
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [900, 900]
view.OrientationAxesVisibility = 0
view.Background = [1.0, 1.0, 1.0]
try:  # ParaView >= 5.10 picks a palette background unless told not to
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass

particles = PVDReader(FileName=f"{folder}/particles.pvd")
time = particles.TimestepValues[-1]
view.ViewTime = time
shown = Show(particles, view)
shown.SetRepresentationType("Point Gaussian")
shown.ScaleByArray = 1
shown.SetScaleArray = ["POINTS", "radius_m"]
shown.ScaleTransferFunction.Points = [0.0, 0.0, 0.5, 0.0, 1.0, 1.0, 0.5, 0.0]
shown.GaussianRadius = 1.0
shown.ShaderPreset = "Plain circle"
ColorBy(shown, ("POINTS", "displacement_m", "X"))
lut = GetColorTransferFunction("displacement_m")
lut.ApplyPreset("Cool to Warm", True)
low, high = particles.PointData["displacement_m"].GetRange(0)
lut.RescaleTransferFunction(-max(-low, high), max(-low, high))
bar = GetScalarBar(lut, view)
bar.Title = "horizontal displacement ux (m)"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
bar.RangeLabelFormat = "%-#.1e"
shown.SetScalarBarVisibility(view, True)

for name, colour, width in (("force_chains", [0.0, 0.0, 0.0], 2.0),
                            ("crack", [0.85, 0.0, 0.0], 4.0)):
    reader = PVDReader(FileName=f"{folder}/{name}.pvd")
    lines = Show(reader, view)
    lines.ColorArrayName = ["POINTS", ""]
    lines.AmbientColor = lines.DiffuseColor = colour
    lines.LineWidth = width
    lines.RenderLinesAsTubes = 1

view.CameraPosition = [0.0, 0.0, 1.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
ResetCamera(view)
SaveScreenshot(png, view, ImageResolution=[900, 900])
print(f"{png}: {folder} at t = {time:.6g} s")
