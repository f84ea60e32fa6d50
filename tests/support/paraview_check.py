"""ParaView (pvpython) as a client of what `hymesh solve` and `hymesh convert` write. Opens
solution.vtu, solution.cgns, solution.xdmf and mesh.xdmf of one solve's output folder, and the
CGNS file of a triangle and quad mesh, and checks each against the expectations that the calling
test computed from the .h5 files and report.json with h5py: the cell count, the number of cells of
3, 4 and more nodes and their VTK types, and the Mach and pressure cell arrays' ranges. Then renders Mach of the CGNS file to a PNG, reads the PNG back and checks
that it is a picture of the field: most pixels are colours of Mach's colour map, those colours span
the map from its low end to its high end (so the map's range is the data's), and there are many
of them. Run as: pvpython paraview_check.py RUN_DIR TRI_QUAD.cgns EXPECTED.json OUT.png
(EXPECTED.json: {"run": {cells, triangles, quads, polygons, mach: [min, max], p: [min, max]},
"tri_quad": {cells, triangles, quads, polygons}})
Exits non-zero with a message on the first failed check."""
import json
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction, MergeBlocks,
                             OpenDataFile, Render, SaveScreenshot, Show)
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

VTK_TRIANGLE, VTK_POLYGON, VTK_QUAD = 5, 7, 9
run_dir, tri_quad_path, expected_path, png_path = sys.argv[1:5]
expectations = json.load(open(expected_path))


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def open_merged(path):
    """The file as one unstructured grid (the CGNS reader gives a multiblock of base/zone)."""
    reader = OpenDataFile(path)
    if reader is None:
        fail(f"ParaView has no reader for {path}")
    if hasattr(reader, "CellArrayStatus"):
        reader.CellArrayStatus = list(reader.CellArrayStatus.Available)
    merged = MergeBlocks(Input=reader)
    merged.UpdatePipeline()
    grid = servermanager.Fetch(merged)
    return reader, merged, grid


def check_grid(label, grid, expected, mach_name, pressure_name, all_polygons=False):
    """Cell count, cells of 3, 4 and more nodes, and their VTK types: triangle, quad and polygon,
    or every cell a VTK polygon (all_polygons: the CGNS file of a mesh with polygons, whose cells
    are all NGON_n)."""
    n = grid.GetNumberOfCells()
    if n != expected["cells"]:
        fail(f"{label}: {n} cells, expected {expected['cells']} (report.json, the .h5)")
    types = vtk_to_numpy(grid.GetCellTypesArray())
    sizes = np.array([grid.GetCellSize(c) for c in range(n)])
    counts = {"triangles": int(np.sum(sizes == 3)), "quads": int(np.sum(sizes == 4)),
              "polygons": int(np.sum(sizes > 4))}
    for kind, count in counts.items():
        if count != expected[kind]:
            fail(f"{label}: {count} {kind}, the .h5 has {expected[kind]}")
    want = np.full(n, VTK_POLYGON) if all_polygons else np.where(sizes == 3, VTK_TRIANGLE,
                                                                  np.where(sizes == 4, VTK_QUAD, VTK_POLYGON))
    if not np.array_equal(types, want):
        bad = int(np.argmax(types != want))
        fail(f"{label}: cell {bad} of {sizes[bad]} nodes has VTK type {types[bad]}, expected {want[bad]}")
    if mach_name is None:
        print(f"{label}: {n} cells ({counts['triangles']} triangles, {counts['quads']} quads, "
              f"{counts['polygons']} polygons)")
        return
    cd = dsa.WrapDataObject(grid).CellData
    for name, key in ((mach_name, "mach"), (pressure_name, "p")):
        if name not in cd.keys():
            fail(f"{label}: no cell array {name} (arrays: {list(cd.keys())})")
        values = np.asarray(cd[name])
        lo, hi = float(values.min()), float(values.max())
        want = expected[key]
        if lo != want[0] or hi != want[1]:
            fail(f"{label}: {name} spans [{lo!r}, {hi!r}], solution.h5's {key} [{want[0]!r}, {want[1]!r}]")
    print(f"{label}: {n} cells ({counts['triangles']} triangles, {counts['quads']} quads, "
          f"{counts['polygons']} polygons), {mach_name} and {pressure_name} ranges as in solution.h5")


expected = expectations["run"]
for name, mach, pressure in (("solution.vtu", "mach", "p"), ("solution.xdmf", "mach", "p"),
                             ("mesh.xdmf", None, None)):
    _, _, grid = open_merged(f"{run_dir}/{name}")
    check_grid(name, grid, expected, mach, pressure)
_, _, grid = open_merged(tri_quad_path)
check_grid(tri_quad_path, grid, expectations["tri_quad"], None, None)
_, cgns, grid = open_merged(f"{run_dir}/solution.cgns")
check_grid("solution.cgns", grid, expected, "Mach", "Pressure", all_polygons=True)

# The picture: flat colours (no lighting), so that each pixel of the mesh is a colour of the map.
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [900, 420]
view.OrientationAxesVisibility = 0
view.Background = [1.0, 1.0, 1.0]
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
display = Show(cgns, view)
ColorBy(display, ("CELLS", "Mach"))
display.RescaleTransferFunctionToDataRange(False, True)
display.Ambient, display.Diffuse, display.Specular = 1.0, 0.0, 0.0
lut = GetColorTransferFunction("Mach")
lo, hi = lut.RGBPoints[0], lut.RGBPoints[-4]
if (lo, hi) != tuple(expected["mach"]):
    fail(f"the colour map spans [{lo}, {hi}], Mach [{expected['mach'][0]}, {expected['mach'][1]}]")
# The domain fills the picture: a parallel camera whose half height covers the data's bounds
# (set after a first render, which resets the camera).
Render(view)
x0, x1, y0, y1 = grid.GetBounds()[:4]
view.CameraParallelProjection = 1
view.InteractionMode = "2D"
view.CameraFocalPoint = [(x0 + x1) / 2, (y0 + y1) / 2, 0.0]
view.CameraPosition = [(x0 + x1) / 2, (y0 + y1) / 2, 10.0 * max(x1 - x0, y1 - y0)]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.CameraParallelScale = 1.02 * max((y1 - y0) / 2, (x1 - x0) / 2 * 420 / 900)
Render(view)
SaveScreenshot(png_path, view, ImageResolution=[900, 420])

png = vtkPNGReader()
png.SetFileName(png_path)
png.Update()
image = png.GetOutput()
w, h, _ = image.GetDimensions()
pixels = vtk_to_numpy(image.GetPointData().GetScalars())[:, :3].astype(float)
# The map sampled finely; each pixel gets the position along the map of its nearest sample.
ctf = lut.GetClientSideObject()
samples = 512
positions = np.linspace(0.0, 1.0, samples)


def map_colour(value):
    rgb = [0.0, 0.0, 0.0]
    ctf.GetColor(value, rgb)
    return rgb


colours = np.array([map_colour(lo + t * (hi - lo)) for t in positions]) * 255.0
nearest = np.empty(len(pixels), dtype=int)
distance = np.empty(len(pixels))
for start in range(0, len(pixels), 20000):
    block = pixels[start:start + 20000]
    d = np.linalg.norm(block[:, None, :] - colours[None, :, :], axis=2)
    nearest[start:start + 20000] = d.argmin(axis=1)
    distance[start:start + 20000] = d.min(axis=1)
on_map = distance <= 6.0
white = np.all(pixels >= 250.0, axis=1)
fraction = float(on_map.mean())
t = positions[nearest[on_map]]
distinct = len(np.unique(nearest[on_map]))
print(f"{png_path}: {w}x{h}, {100 * fraction:.1f}% of the pixels on the Mach map, {100 * white.mean():.1f}% "
      f"background, map positions {t.min():.3f} to {t.max():.3f}, {distinct} distinct map colours")
if fraction < 0.5:
    fail(f"only {100 * fraction:.1f}% of the picture is coloured by Mach")
if t.min() > 0.05 or t.max() < 0.95:
    fail(f"the picture's colours span only {t.min():.3f} to {t.max():.3f} of the map")
if distinct < 100:
    fail(f"only {distinct} distinct Mach colours in the picture")
print("ok")
