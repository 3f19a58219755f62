#!/usr/bin/python3
"""Pictures for the manual: meshed parts, quality histograms, weaving schematics.

usage:
  xvfb-run -a /usr/bin/python3 benchmark/Whisker_weaving/render_pictures.py \\
      --cli build/bin/whisker_weave --out doc/Whisker_weaving/fig

Run from the repository root. Three kinds of PNG are written to --out:

  PART_cutaway.png    the hex mesh that `whisker_weave` makes of a bundled
                      surface, cut by a plane: only the hexes whose centre
                      lies behind the plane are drawn, whole, with their edges,
                      coloured by the scaled Jacobian (VTK's vtkMeshQuality,
                      Verdict's HexScaledJacobian); the removed half is shown
                      faintly. 3/4 view, colour bar, counts in the title.
  PART_sj_hist.png    histogram of the scaled Jacobian of every hex of that
                      mesh (VTK charts), hex count, min and mean in the title.
  op_*.png            schematics of the weaving operations, drawn from tiny
                      meshes built here (a front of unit cells, chord walks on
                      it, a pillow of a small block): dual loops of a quad
                      surface, cross, blind chord, join, pillow.

Every number drawn is computed here from the meshes (never copied from the
program's report; the report's min/mean are only compared with ours and a
difference is printed). The meshes are written to --work (a temporary folder
by default). Deterministic: the program gives the same mesh with any number of
threads, and the pictures depend only on the meshes.

Needs Debian's python3-vtk9 and python3-numpy; Debian's VTK renders off
screen only under an X server, hence xvfb-run (Debian package xvfb).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import vtk
from vtk.util.numpy_support import numpy_to_vtk, vtk_to_numpy

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))

# name: (surface, cut-plane normal, view-up axis)
# The plane goes through the centre of the mesh's bounding box; the hexes with
# their centre on the +normal side are removed; the camera looks from the
# +normal side, raised along view-up and turned a little sideways (3/4 view).
PARTS = {
    "bent_pipe": ("examples/Whisker_weaving/data/bent_pipe.off", (0, 0, 1), (0, 1, 0)),
    "l_bracket": ("test/Whisker_weaving/data/corpus/good/l_bracket.off", (0, 1, 0), (0, 0, 1)),
    "ring": ("test/Whisker_weaving/data/genus/ring.off", (1, 0, 0), (0, 0, 1)),
    "cylinder": ("test/Whisker_weaving/data/corpus/good/cylinder.off", (1, 0, 0), (0, 0, 1)),
    "box_holes": ("test/Whisker_weaving/data/corpus/good/box_holes.off", (0, 1, 0), (0, 0, 1)),
    "box_3x4x5": ("test/Whisker_weaving/data/corpus/good/box_3x4x5.off", (1, 0, 0), (0, 0, 1)),
}
DEFAULT_PARTS = ["bent_pipe", "l_bracket", "ring", "cylinder", "box_3x4x5"]

GREY = (0.88, 0.88, 0.88)
HEX_COLOUR = (0.95, 0.55, 0.15)   # new hexes
FACE_COLOUR = (0.45, 0.70, 0.95)  # front faces an operation attaches to
NEW_COLOUR = (0.55, 0.85, 0.45)   # front faces an operation creates
CURVE_COLOURS = [(0.85, 0.10, 0.10), (0.10, 0.25, 0.85), (0.05, 0.55, 0.15)]


# ----------------------------------------------------------------------------
# small VTK helpers
# ----------------------------------------------------------------------------

def scaled_jacobian_lut():
    """Red at 0 (and below), through yellow and green, to blue at 1."""
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.0, 0.66)
    lut.SetTableRange(0.0, 1.0)
    lut.SetBelowRangeColor(0.5, 0.0, 0.0, 1.0)
    lut.UseBelowRangeColorOn()
    lut.Build()
    return lut


def make_window(width, height):
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(width, height)
    window.SetMultiSamples(0)
    window.SetAlphaBitPlanes(1)
    window.SetNumberOfLayers(2)   # layer 1: the labels, drawn over the scene
    return window


def write_png(window, path):
    window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetCompressionLevel(9)
    writer.SetFileName(path)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    print("  wrote %s (%d KB)" % (os.path.relpath(path), (os.path.getsize(path) + 1023) // 1024))


def text_actor(text, x, y, size=16, bold=False, colour=(0, 0, 0), justify="left"):
    actor = vtk.vtkTextActor()
    actor.SetInput(text)
    prop = actor.GetTextProperty()
    prop.SetFontSize(size)
    prop.SetColor(colour)
    prop.SetBold(bold)
    if justify == "centre":
        prop.SetJustificationToCentered()
    actor.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
    actor.GetPositionCoordinate().SetValue(x, y)
    return actor


def label_3d(text, position, colour=(0, 0, 0), size=18):
    """A text anchored at a 3D point, always facing the camera."""
    actor = vtk.vtkBillboardTextActor3D()
    actor.SetInput(text)
    actor.SetPosition(*position)
    prop = actor.GetTextProperty()
    prop.SetFontSize(size)
    prop.SetColor(colour)
    prop.SetBold(True)
    prop.SetJustificationToCentered()
    prop.SetVerticalJustificationToCentered()
    return actor


def add_label(renderer, text, position, colour=(0, 0, 0), size=18):
    """A label at a 3D point, never hidden by the scene."""
    _LABEL_LAYERS[id(renderer)].AddActor(label_3d(text, position, colour, size))


def polydata_actor(poly, colour, edges=True, opacity=1.0, edge_colour=(0.15, 0.15, 0.15)):
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputData(poly)
    mapper.ScalarVisibilityOff()
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    prop = actor.GetProperty()
    prop.SetColor(colour)
    prop.SetOpacity(opacity)
    prop.SetAmbient(0.3)
    prop.SetDiffuse(0.75)
    if edges:
        prop.EdgeVisibilityOn()
        prop.SetEdgeColor(edge_colour)
        prop.SetLineWidth(1.5)
    return actor


def sphere_actor(centre, radius, colour=(0, 0, 0)):
    src = vtk.vtkSphereSource()
    src.SetCenter(*centre)
    src.SetRadius(radius)
    src.SetThetaResolution(20)
    src.SetPhiResolution(20)
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(src.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(colour)
    return actor


def tube_actor(points, colour, radius=0.035, closed=True):
    pts = vtk.vtkPoints()
    for p in points:
        pts.InsertNextPoint(*p)
    line = vtk.vtkPolyLine()
    n = len(points) + (1 if closed else 0)
    line.GetPointIds().SetNumberOfIds(n)
    for i in range(n):
        line.GetPointIds().SetId(i, i % len(points))
    cells = vtk.vtkCellArray()
    cells.InsertNextCell(line)
    poly = vtk.vtkPolyData()
    poly.SetPoints(pts)
    poly.SetLines(cells)
    tube = vtk.vtkTubeFilter()
    tube.SetInputData(poly)
    tube.SetRadius(radius)
    tube.SetNumberOfSides(12)
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(tube.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(colour)
    return actor


def wire_actor(grid, colour, radius=0.03):
    """The edges of the cells of `grid` as tubes."""
    edges = vtk.vtkExtractEdges()
    edges.SetInputData(grid)
    tube = vtk.vtkTubeFilter()
    tube.SetInputConnection(edges.GetOutputPort())
    tube.SetRadius(radius)
    tube.SetNumberOfSides(10)
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(tube.GetOutputPort())
    mapper.ScalarVisibilityOff()
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(colour)
    return actor


def quads_polydata(points, quads):
    pts = vtk.vtkPoints()
    for p in points:
        pts.InsertNextPoint(*p)
    cells = vtk.vtkCellArray()
    for q in quads:
        cells.InsertNextCell(len(q), list(q))
    poly = vtk.vtkPolyData()
    poly.SetPoints(pts)
    poly.SetPolys(cells)
    return poly


def hex_grid(points, hexes):
    """vtkUnstructuredGrid of hexahedra (VTK node order)."""
    grid = vtk.vtkUnstructuredGrid()
    pts = vtk.vtkPoints()
    for p in points:
        pts.InsertNextPoint(*p)
    grid.SetPoints(pts)
    for h in hexes:
        grid.InsertNextCell(vtk.VTK_HEXAHEDRON, 8, list(h))
    return grid


def surface_of(grid):
    surf = vtk.vtkDataSetSurfaceFilter()
    surf.SetInputData(grid)
    surf.Update()
    return surf.GetOutput()


def set_camera(renderer, focal, direction, up, zoom=1.0):
    camera = renderer.GetActiveCamera()
    d = np.asarray(direction, float)
    d /= np.linalg.norm(d)
    camera.SetFocalPoint(*focal)
    camera.SetPosition(*(np.asarray(focal) + 10.0 * d))
    camera.SetViewUp(*up)
    renderer.ResetCamera()
    camera.Zoom(zoom)


def cell_centres(grid):
    """Centres (mean of the 8 nodes) of the hexes of an unstructured grid."""
    points = vtk_to_numpy(grid.GetPoints().GetData())
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 8)
    return points[conn].mean(axis=1)


def extract_cells(grid, ids):
    idlist = vtk.vtkIdList()
    for i in ids:
        idlist.InsertNextId(int(i))
    extract = vtk.vtkExtractCells()
    extract.SetInputData(grid)
    extract.SetCellList(idlist)
    extract.Update()
    return extract.GetOutput()


def skin_of(grid, ids):
    """The boundary faces of `grid` that belong to the cells `ids`: the outer
    skin of a removed part, without its faces against the kept part (which
    would coincide with those of the kept part's surface)."""
    surf = vtk.vtkDataSetSurfaceFilter()
    surf.SetInputData(grid)
    surf.PassThroughCellIdsOn()
    surf.Update()
    poly = surf.GetOutput()
    owner = vtk_to_numpy(poly.GetCellData().GetArray("vtkOriginalCellIds"))
    faces = np.nonzero(np.isin(owner, np.asarray(list(ids), dtype=owner.dtype)))[0]
    return surface_of(extract_cells(poly, faces))


def scaled_jacobian(grid):
    """Cell array 'Quality' = Verdict's hex scaled Jacobian, and its values."""
    quality = vtk.vtkMeshQuality()
    quality.SetInputData(grid)
    quality.SetHexQualityMeasureToScaledJacobian()
    quality.Update()
    out = quality.GetOutput()
    return out, vtk_to_numpy(out.GetCellData().GetArray("Quality")).copy()


# ----------------------------------------------------------------------------
# (a) cut-away view and (b) histogram of a meshed part
# ----------------------------------------------------------------------------

def mesh_part(cli, name, work, threads, reuse=False):
    surface = os.path.join(ROOT, PARTS[name][0])
    out = os.path.join(work, name + ".vtk")
    report = os.path.join(work, name + ".json")
    if reuse and os.path.exists(out) and os.path.exists(report):
        print("  %s: reusing %s" % (name, out))
        with open(report) as f:
            return out, json.load(f)
    cmd = [cli, surface, "-o", out, "--report", report, "--quiet", "--threads", str(threads)]
    t0 = time.time()
    run = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    seconds = time.time() - t0
    if run.returncode != 0:
        sys.exit("%s failed (exit %d):\n%s" % (" ".join(cmd), run.returncode, run.stdout))
    print("  %s meshed in %.1f s" % (name, seconds))
    with open(report) as f:
        return out, json.load(f)


def render_cutaway(name, grid, sj, normal, up, path, width, height):
    centres = cell_centres(grid)
    b = grid.GetBounds()
    centre = np.array([(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2])
    n = np.asarray(normal, float)
    side = (centres - centre) @ n
    kept = np.nonzero(side <= 0)[0]
    removed = np.nonzero(side > 0)[0]

    lut = scaled_jacobian_lut()
    kept_surface = surface_of(extract_cells(grid, kept))
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputData(kept_surface)
    mapper.SetScalarModeToUseCellFieldData()
    mapper.SelectColorArray("Quality")
    mapper.SetScalarRange(0.0, 1.0)
    mapper.SetLookupTable(lut)
    mapper.SetUseLookupTableScalarRange(1)
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().EdgeVisibilityOn()
    actor.GetProperty().SetEdgeColor(0.1, 0.1, 0.1)

    # three side-by-side renderers: the mesh, the title above it, the colour
    # bar on the right (so that neither covers the mesh)
    renderer = vtk.vtkRenderer()
    renderer.SetViewport(0.0, 0.0, 0.84, 0.86)
    renderer.SetBackground(1, 1, 1)
    renderer.AddActor(actor)
    header = vtk.vtkRenderer()
    header.SetViewport(0.0, 0.86, 1.0, 1.0)
    header.SetBackground(1, 1, 1)
    legend = vtk.vtkRenderer()
    legend.SetViewport(0.84, 0.0, 1.0, 0.86)
    legend.SetBackground(1, 1, 1)
    if len(removed):
        ghost = polydata_actor(skin_of(grid, removed), (0.6, 0.6, 0.65),
                               edges=False, opacity=0.12)
        renderer.AddActor(ghost)
    renderer.SetUseDepthPeeling(1)
    renderer.SetMaximumNumberOfPeels(8)

    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle("scaled Jacobian")
    bar.SetNumberOfLabels(6)
    bar.SetLabelFormat("%.1f")
    bar.SetPosition(0.1, 0.08)
    bar.SetWidth(0.75)
    bar.SetHeight(0.85)
    for prop in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
        prop.SetColor(0, 0, 0)
        prop.ItalicOff()
        prop.ShadowOff()
    bar.GetTitleTextProperty().SetFontSize(14)
    bar.SetUnconstrainedFontSize(True)
    bar.GetLabelTextProperty().SetFontSize(13)
    legend.AddActor2D(bar)

    axis = "xyz"[int(np.argmax(np.abs(n)))]
    header.AddActor2D(text_actor("%s: %d hexes, scaled Jacobian min %.3f, mean %.3f"
                                 % (name, len(sj), sj.min(), sj.mean()), 0.02, 0.55, 17, True))
    header.AddActor2D(text_actor("cut-away: the %d hexes with centre %s > %.3g removed (faint)"
                                   % (len(removed), axis, float(centre @ n) / float(np.linalg.norm(n))),
                                 0.02, 0.18, 14))

    sidedir = np.cross(np.asarray(up, float), n)
    set_camera(renderer, centre, n + 0.6 * sidedir + 0.75 * np.asarray(up, float), up, zoom=1.0)
    renderer.GetActiveCamera().SetViewAngle(25)
    renderer.ResetCameraClippingRange()

    window = make_window(width, height)
    for r in (renderer, header, legend):
        window.AddRenderer(r)
    write_png(window, path)


def render_histogram(name, sj, path, width, height):
    low = min(0.0, np.floor(sj.min() * 20.0) / 20.0)
    edges = np.linspace(low, 1.0, int(round((1.0 - low) * 20)) + 1)
    counts, _ = np.histogram(sj, bins=edges)
    table = vtk.vtkTable()
    x = numpy_to_vtk(0.5 * (edges[:-1] + edges[1:]), deep=1)
    x.SetName("scaled Jacobian")
    y = numpy_to_vtk(counts.astype(np.float64), deep=1)
    y.SetName("hexes")
    table.AddColumn(x)
    table.AddColumn(y)

    view = vtk.vtkContextView()
    view.GetRenderer().SetBackground(1, 1, 1)
    window = view.GetRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(width, height)
    chart = vtk.vtkChartXY()
    view.GetScene().AddItem(chart)
    chart.SetTitle("%s: %d hexes, scaled Jacobian min %.3f, mean %.3f" % (name, len(sj), sj.min(), sj.mean()))
    chart.GetTitleProperties().SetFontSize(17)
    chart.GetTitleProperties().SetBold(True)
    chart.SetBarWidthFraction(0.9)
    bars = chart.AddPlot(vtk.vtkChart.BAR)
    bars.SetInputData(table, 0, 1)
    bars.SetColor(70, 110, 190, 255)
    bottom = chart.GetAxis(vtk.vtkAxis.BOTTOM)
    bottom.SetTitle("scaled Jacobian (bins of 0.05)")
    bottom.SetBehavior(vtk.vtkAxis.FIXED)
    bottom.SetRange(low, 1.0)
    left = chart.GetAxis(vtk.vtkAxis.LEFT)
    left.SetTitle("hexes")
    left.SetBehavior(vtk.vtkAxis.FIXED)
    left.SetRange(0, float(counts.max()) * 1.08)
    for axis in (bottom, left):
        axis.GetTitleProperties().SetFontSize(15)
        axis.GetLabelProperties().SetFontSize(13)
    write_png(window, path)


def do_parts(args):
    work = args.work or tempfile.mkdtemp(prefix="ww_pictures_")
    os.makedirs(work, exist_ok=True)
    try:
        for name in args.parts:
            if name not in PARTS:
                sys.exit("unknown part %s (known: %s)" % (name, ", ".join(sorted(PARTS))))
            mesh, report = mesh_part(args.cli, name, work, args.threads, args.reuse)
            reader = vtk.vtkUnstructuredGridReader()
            reader.SetFileName(mesh)
            reader.Update()
            grid, sj = scaled_jacobian(reader.GetOutput())
            q = report.get("quality", {})
            if "sj_min" in q and abs(q["sj_min"] - sj.min()) > 1e-6:
                print("  note: the report's sj_min %.6f differs from VTK's %.6f" % (q["sj_min"], sj.min()))
            if "sj_mean" in q and abs(q["sj_mean"] - sj.mean()) > 1e-6:
                print("  note: the report's sj_mean %.6f differs from VTK's %.6f" % (q["sj_mean"], sj.mean()))
            print("  %s: %d hexes, scaled Jacobian min %.3f, mean %.3f (VTK)" % (name, len(sj), sj.min(), sj.mean()))
            _, normal, up = PARTS[name]
            render_cutaway(name, grid, sj, normal, up, os.path.join(args.out, name + "_cutaway.png"), 800, 600)
            render_histogram(name, sj, os.path.join(args.out, name + "_sj_hist.png"), 800, 450)
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)


# ----------------------------------------------------------------------------
# (c) schematics: a front made of unit cells, chords on it, the operations
# ----------------------------------------------------------------------------

# Faces of a VTK hexahedron, counter-clockwise seen from outside.
HEX_FACES = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
CUBE = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]


class Grid:
    """Nodes of an integer grid (nx+1) x (ny+1) x (nz+1), ids by position."""

    def __init__(self, nx, ny, nz):
        self.n = (nx, ny, nz)
        self.points = [(i, j, k) for k in range(nz + 1) for j in range(ny + 1) for i in range(nx + 1)]

    def node(self, i, j, k):
        nx, ny, _ = self.n
        return i + (nx + 1) * (j + (ny + 1) * k)

    def hex(self, i, j, k):
        return tuple(self.node(i + a, j + b, k + c) for a, b, c in CUBE)


def front_of(grid, cells):
    """The boundary quads of a set of unit cells, oriented outward.

    This is the front of the weave when `cells` is the volume not yet meshed.
    """
    count = {}
    for c in cells:
        h = grid.hex(*c)
        for f in HEX_FACES:
            quad = tuple(h[i] for i in f)
            key = tuple(sorted(quad))
            count.setdefault(key, []).append(quad)
    return [v[0] for k, v in sorted(count.items()) if len(v) == 1]


def edge_faces(quads):
    faces = {}
    for fi, q in enumerate(quads):
        for i in range(4):
            faces.setdefault(frozenset((q[i], q[(i + 1) % 4])), []).append(fi)
    return faces


def walk_chord(quads, start_face, exit_edge):
    """The loop (chord) through `start_face` that leaves it by `exit_edge`.

    Returns the list of (face, entry edge) it visits, in order: a chord step
    leaves a quad by the edge opposite the one it came in by.
    """
    faces = edge_faces(quads)
    visited = []
    face, edge = start_face, frozenset(exit_edge)
    q = quads[face]
    local = [frozenset((q[i], q[(i + 1) % 4])) for i in range(4)]
    entry = local[(local.index(edge) + 2) % 4]
    while True:
        visited.append((face, entry))
        q = quads[face]
        local = [frozenset((q[i], q[(i + 1) % 4])) for i in range(4)]
        leave = local[(local.index(entry) + 2) % 4]
        nxt = [f for f in faces[leave] if f != face]
        if len(nxt) != 1:
            raise RuntimeError("the front is not a closed manifold at edge %s" % sorted(leave))
        face, entry = nxt[0], leave
        if (face, entry) == visited[0]:
            return visited
        if len(visited) > 4 * len(quads):
            raise RuntimeError("chord walk does not close")


def chord_polyline(points, quads, chord, lift=0.06):
    """Points of a chord: edge midpoints and quad centres, lifted off the front."""
    P = np.asarray(points, float)
    line = []
    for face, entry in chord:
        q = quads[face]
        centre = P[list(q)].mean(axis=0)
        normal = np.cross(P[q[1]] - P[q[0]], P[q[3]] - P[q[0]])
        normal /= np.linalg.norm(normal)
        a, b = sorted(entry)
        # normal at an edge: average of the two quads' normals, approximated
        # by lifting the midpoint along this quad's normal (fine on a cube grid)
        line.append((P[a] + P[b]) / 2 + lift * normal)
        line.append(centre + lift * normal)
    return line


def edges_of(chord):
    return [e for _, e in chord]


def rewalk(points, quads, old_chord, away_from):
    """The same chord on a new front, walked from its edge farthest from
    `away_from` that is still on the front (the operation changed the front
    only near `away_from`)."""
    P = np.asarray(points, float)
    faces = edge_faces(quads)
    best = max((e for e in edges_of(old_chord) if e in faces),
               key=lambda e: np.linalg.norm(P[list(e)].mean(axis=0) - away_from))
    return walk_chord(quads, faces[best][0], best)


_LABEL_LAYERS = {}


def new_renderer(window, viewport, title):
    """A renderer on `viewport`, and over it one for its labels (same camera)."""
    renderer = vtk.vtkRenderer()
    renderer.SetViewport(*viewport)
    renderer.SetBackground(1, 1, 1)
    window.AddRenderer(renderer)
    labels = vtk.vtkRenderer()
    labels.SetLayer(1)
    labels.SetViewport(*viewport)
    labels.SetActiveCamera(renderer.GetActiveCamera())
    labels.InteractiveOff()
    window.AddRenderer(labels)
    _LABEL_LAYERS[id(renderer)] = labels
    renderer.AddActor2D(text_actor(title, 0.5, 0.92, 16, True, justify="centre"))
    return renderer


def draw_front(renderer, points, quads, highlight=(), new=()):
    """The front in grey, `highlight` faces blue, `new` faces green."""
    plain = [q for i, q in enumerate(quads) if i not in highlight and i not in new]
    renderer.AddActor(polydata_actor(quads_polydata(points, plain), GREY))
    if highlight:
        renderer.AddActor(polydata_actor(quads_polydata(points, [quads[i] for i in highlight]), FACE_COLOUR))
    if new:
        renderer.AddActor(polydata_actor(quads_polydata(points, [quads[i] for i in new]), NEW_COLOUR))


def find_quad(quads, nodes):
    key = sorted(nodes)
    for i, q in enumerate(quads):
        if sorted(q) == key:
            return i
    raise KeyError(nodes)


def op_dual_loops(path):
    """A quad surface (a 4 x 3 x 2 box), two of its loops and their points."""
    g = Grid(4, 3, 2)
    cells = [(i, j, k) for i in range(4) for j in range(3) for k in range(2)]
    quads = front_of(g, cells)
    # loop 1 runs around the box in the x-z plane, through the quad (1..2, 0, 0..1)
    f1 = find_quad(quads, [g.node(1, 0, 0), g.node(2, 0, 0), g.node(2, 0, 1), g.node(1, 0, 1)])
    c1 = walk_chord(quads, f1, (g.node(1, 0, 0), g.node(2, 0, 0)))
    # loop 2 runs around the box in the x-y plane, through the same quad
    c2 = walk_chord(quads, f1, (g.node(1, 0, 0), g.node(1, 0, 1)))
    s1 = {f for f, _ in c1}
    s2 = {f for f, _ in c2}
    both = s1 & s2
    window = make_window(800, 600)
    r = new_renderer(window, (0, 0, 1, 1), "Dual loops (chords) of a quad surface")
    plain = [q for i, q in enumerate(quads) if i not in s1 | s2]
    r.AddActor(polydata_actor(quads_polydata(g.points, plain), GREY))
    r.AddActor(polydata_actor(quads_polydata(g.points, [quads[i] for i in sorted(s1 - both)]), (1.0, 0.72, 0.70)))
    r.AddActor(polydata_actor(quads_polydata(g.points, [quads[i] for i in sorted(s2 - both)]), (0.72, 0.80, 1.0)))
    r.AddActor(polydata_actor(quads_polydata(g.points, [quads[i] for i in sorted(both)]), (0.80, 0.55, 0.90)))
    r.AddActor(tube_actor(chord_polyline(g.points, quads, c1), CURVE_COLOURS[0], 0.045))
    r.AddActor(tube_actor(chord_polyline(g.points, quads, c2), CURVE_COLOURS[1], 0.045))
    r.AddActor(sphere_actor((0, 0, 0), 0.09))
    add_label(r, "loop 1: %d quads" % len(c1), (2.6, -0.1, 2.3), CURVE_COLOURS[0])
    add_label(r, "loop 2: %d quads" % len(c2), (4.9, -0.1, 0.5), CURVE_COLOURS[1])
    add_label(r, "point: a quad where\ntwo loops cross", (1.5, -0.2, -0.45), (0.45, 0.1, 0.55))
    add_label(r, "cell: a vertex\n(3 sides here)", (-0.9, -0.1, 0.3))
    r.AddActor2D(text_actor("%d quads; the loops cross at %d points (purple)" % (len(quads), len(both)),
                            0.5, 0.04, 14, justify="centre"))
    r.GetActiveCamera().SetViewAngle(20)
    set_camera(r, (2, 1.5, 0.9), (-0.8, -1.6, 1.2), (0, 0, 1), zoom=0.9)
    write_png(window, path)
    return len(quads), len(c1), len(c2), len(both)


def op_figure(path, title, grid, cells, cell, v, curves, labels_before, labels_after, view, captions):
    """Before/after picture of an operation that attaches one hex on `cell`.

    cells: unit cells of the volume not yet meshed (its boundary is the front);
    cell: the one the new hex fills; v: the front vertex of the operation;
    curves: (face nodes, exit edge nodes) of the chords to draw.
    """
    before = front_of(grid, cells)
    after_cells = [c for c in cells if c != cell]
    after = front_of(grid, after_cells)
    hex_nodes = grid.hex(*cell)
    hex_faces = {tuple(sorted(hex_nodes[i] for i in f)) for f in HEX_FACES}
    attached = [i for i, q in enumerate(before) if tuple(sorted(q)) in hex_faces]
    created = [i for i, q in enumerate(after) if tuple(sorted(q)) in hex_faces]
    centre = np.array(cell, float) + 0.5

    window = make_window(1000, 520)
    r0 = new_renderer(window, (0, 0, 0.5, 1), "before: " + title[0])
    r1 = new_renderer(window, (0.5, 0, 1, 1), "after: " + title[1])
    draw_front(r0, grid.points, before, highlight=attached)
    draw_front(r1, grid.points, after, new=created)
    chords = []
    walked = []
    for k, (face_nodes, exit_edge) in enumerate(curves):
        c = walk_chord(before, find_quad(before, face_nodes), exit_edge)
        c_after = rewalk(grid.points, after, c, centre)
        r0.AddActor(tube_actor(chord_polyline(grid.points, before, c), CURVE_COLOURS[k]))
        r1.AddActor(tube_actor(chord_polyline(grid.points, after, c_after), CURVE_COLOURS[k]))
        chords.append((len(c), len(c_after)))
        walked.append(({f for f, _ in c}, {f for f, _ in c_after}))
    # points (quads) shared by the first two chords, before and after
    counts = {"cd_before": len(walked[0][0] & walked[1][0]), "cd_after": len(walked[0][1] & walked[1][1])}
    # the new hex: its edges (orange tubes), in place, so that the new front
    # faces behind it stay visible
    P = np.asarray(grid.points, float)
    r1.AddActor(wire_actor(hex_grid([P[n] for n in grid.hex(*cell)], [range(8)]), HEX_COLOUR))
    r1.AddActor(sphere_actor(tuple(P[v]), 0.07))
    for text, pos, colour in labels_before:
        add_label(r0, text, pos, colour)
    for text, pos, colour in labels_after:
        add_label(r1, text, pos, colour)
    r0.AddActor(sphere_actor(tuple(P[v]), 0.07))
    for r in (r0, r1):
        set_camera(r, tuple(np.asarray(grid.n, float) / 2), view, (0, 0, 1), zoom=1.0)
    r0.AddActor2D(text_actor(captions[0].format(**counts), 0.5, 0.03, 13, justify="centre"))
    r1.AddActor2D(text_actor(captions[1].format(**counts), 0.5, 0.03, 13, justify="centre"))
    write_png(window, path)
    return len(attached), len(created), chords, counts


def op_cross(path):
    g = Grid(3, 3, 3)
    cells = [(i, j, k) for i in range(3) for j in range(3) for k in range(3)]
    v = g.node(3, 0, 3)   # a corner of the box: valence 3 on the front
    cell = (2, 0, 2)
    curves = [
        # the three chords around v: through the pairs of faces at v
        ([g.node(2, 0, 3), g.node(3, 0, 3), g.node(3, 1, 3), g.node(2, 1, 3)], (g.node(3, 0, 3), g.node(3, 1, 3))),
        ([g.node(3, 0, 2), g.node(3, 0, 3), g.node(3, 1, 3), g.node(3, 1, 2)], (g.node(3, 0, 3), g.node(3, 0, 2))),
        ([g.node(2, 0, 2), g.node(3, 0, 2), g.node(3, 0, 3), g.node(2, 0, 3)], (g.node(3, 0, 3), g.node(2, 0, 3))),
    ]
    black = (0, 0, 0)
    res = op_figure(path, ("v has valence 3 (a 3-sided cell)", "one hex on the 3 faces"), g, cells, cell, v, curves,
                    [("v", (3.2, -0.2, 3.25), black), ("a", (2.25, 0.75, 3.05), black),
                     ("b", (2.25, -0.05, 2.25), black), ("c", (3.05, 0.75, 2.25), black)],
                    [("new hex", (2.5, 0.5, 3.6), HEX_COLOUR), ("v", (3.2, -0.2, 3.25), black)],
                    (1.2, -1.0, 0.9),
                    ("the 3 chords around v bound a triangle: the cell of v",
                     "the hex replaces the 3 blue front faces by 3 (green); v is inside"))
    return res


def op_blind_chord(path):
    g = Grid(3, 3, 3)
    cells = [(i, j, k) for i in range(3) for j in range(3) for k in range(3)]
    v = g.node(3, 1, 3)   # on an edge of the box: valence 4 on the front
    cell = (2, 1, 2)
    curves = [
        # C: through the top face (z), crossing the edges along x
        ([g.node(2, 1, 3), g.node(3, 1, 3), g.node(3, 2, 3), g.node(2, 2, 3)], (g.node(2, 1, 3), g.node(3, 1, 3))),
        # D: through the side face (x), crossing the edges along z
        ([g.node(3, 1, 2), g.node(3, 2, 2), g.node(3, 2, 3), g.node(3, 1, 3)], (g.node(3, 1, 2), g.node(3, 1, 3))),
        # the chord over the box edge: through both faces
        ([g.node(2, 1, 3), g.node(3, 1, 3), g.node(3, 2, 3), g.node(2, 2, 3)], (g.node(3, 1, 3), g.node(3, 2, 3))),
    ]
    black = (0, 0, 0)
    return op_figure(path, ("v has valence 4 (a 4-sided cell)", "one hex on 2 faces at v"), g, cells, cell, v, curves,
                     [("v", (3.2, 0.8, 3.25), black), ("f1", (2.25, 1.75, 3.05), black),
                      ("f2", (3.05, 1.75, 2.25), black)],
                     [("new hex", (2.5, 1.5, 3.6), HEX_COLOUR), ("v", (3.2, 0.8, 3.25), black)],
                     (1.2, -0.55, 0.9),
                     ("C (red) and D (blue) pass by v, on f1 and f2; they cross at {cd_before} quads",
                      "f1, f2 replaced by 4 faces (green): C and D now cross at {cd_after} quads"))


def op_join(path):
    """Two front faces sharing the two edges at a valence-2 vertex v."""
    # hex A below, hex B above; their faces a (top of A) and b (bottom of B)
    # share v, x, z; the fourth corners p (of a) and q (of b) are apart.
    h = 0.5
    base = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
    # top of A: v=(0,0,1), x=(1,0,1), p=(1,1,1-h), z=(0,1,1)
    top_a = [(0, 0, 1), (1, 0, 1), (1, 1, 1 - h), (0, 1, 1)]
    bot_b = [(0, 0, 1), (1, 0, 1), (1, 1, 1 + h), (0, 1, 1)]
    roof = [(0, 0, 2), (1, 0, 2), (1, 1, 2), (0, 1, 2)]
    window = make_window(1000, 480)
    results = []
    for k, (pq_a, pq_b, title) in enumerate([(top_a, bot_b, "before: v has valence 2 (a 2-sided cell)"),
                                            (top_a[:2] + [(1, 1, 1)] + top_a[3:],
                                             bot_b[:2] + [(1, 1, 1)] + bot_b[3:], "after: join, a and b glued")]):
        r = new_renderer(window, (0.5 * k, 0, 0.5 * k + 0.5, 1), title)
        hex_a = hex_grid(base + pq_a, [range(8)])
        hex_b = hex_grid(pq_b + roof, [range(8)])
        sj = [scaled_jacobian(hx)[1][0] for hx in (hex_a, hex_b)]
        results.append(sj)
        r.AddActor(polydata_actor(surface_of(hex_a), (0.85, 0.85, 0.85)))
        r.AddActor(polydata_actor(surface_of(hex_b), (0.85, 0.85, 0.85)))
        # faces a and b (the front faces of the join), drawn slightly off the
        # hexes so that their colour shows in the gap
        if k == 0:
            eps = np.array([0, 0, 0.01])
            r.AddActor(polydata_actor(quads_polydata([np.add(p, eps) for p in pq_a], [(0, 1, 2, 3)]), FACE_COLOUR))
            r.AddActor(polydata_actor(quads_polydata([np.subtract(p, eps) for p in pq_b], [(0, 1, 2, 3)]), NEW_COLOUR))
            for text, pos in [("v", (0.12, 0.12, 1.0)), ("x", (1.15, -0.15, 1.0)), ("z", (-0.15, 1.15, 1.0)),
                              ("p", (1.12, 1.12, 1 - h - 0.05)), ("q", (1.12, 1.12, 1 + h + 0.05)),
                              ("a", (0.75, 0.75, 1.0 - 0.45 * h)), ("b", (0.75, 0.75, 1.0 + 0.45 * h)),
                              ("hex A", (1.05, 0.5, 0.35)), ("hex B", (1.05, 0.5, 1.7))]:
                add_label(r, text, pos)
            r.AddActor2D(text_actor("a = (v,x,p,z) and b = (v,z,q,x) share the edges v-x and v-z",
                                    0.5, 0.03, 13, justify="centre"))
        else:
            r.AddActor(polydata_actor(quads_polydata(pq_a, [(0, 1, 2, 3)]), (0.75, 0.55, 0.85)))
            for text, pos in [("x", (1.15, -0.15, 1.0)), ("z", (-0.15, 1.15, 1.0)),
                              ("p = q", (1.2, 1.2, 1.0)), ("hex A", (1.05, 0.5, 0.35)), ("hex B", (1.05, 0.5, 1.7))]:
                add_label(r, text, pos)
            r.AddActor2D(text_actor("p and q are one node; A and B share a face; v leaves the front",
                                    0.5, 0.03, 13, justify="centre"))
        r.AddActor(sphere_actor((0, 0, 1), 0.05))
        set_camera(r, (0.5, 0.5, 0.95), (1.25, 0.75, 0.2), (0, 0, 1), zoom=0.95)
    write_png(window, path)
    return results


def pillow(points, hexes, shrink_set, inset=0.3):
    """A pillow sheet around the hexes `shrink_set` (schematic version).

    The faces of the set's hexes not shared with another hex of the set
    (faces towards the rest of the mesh and faces on the boundary) form the
    set's boundary. Every node of these faces gets one copy, which replaces it
    in the hexes of the set and moves `inset` of the way towards the centroid
    of the set's hexes around it; one new hex is added on each boundary face,
    between the face and its copy. Returns (points, hexes, new hex indices).
    """
    P = [np.asarray(p, float) for p in points]
    hexes = [list(h) for h in hexes]
    in_set = set(shrink_set)
    count = {}
    for hi in shrink_set:
        for f in HEX_FACES:
            quad = tuple(hexes[hi][i] for i in f)
            count.setdefault(tuple(sorted(quad)), []).append(quad)
    boundary = [v[0] for k, v in sorted(count.items()) if len(v) == 1]
    nodes = sorted({n for q in boundary for n in q})
    copy = {}
    for n in nodes:
        around = [np.mean([P[m] for m in hexes[hi]], axis=0) for hi in sorted(in_set) if n in hexes[hi]]
        copy[n] = len(P)
        P.append(P[n] + inset * (np.mean(around, axis=0) - P[n]))
    for hi in shrink_set:
        hexes[hi] = [copy.get(n, n) for n in hexes[hi]]
    first_new = len(hexes)
    for f in boundary:
        g = [copy[n] for n in f]
        hexes.append([f[0], f[3], f[2], f[1], g[0], g[3], g[2], g[1]])
    return [tuple(p) for p in P], hexes, list(range(first_new, len(hexes)))


def block(nx, ny, nz):
    g = Grid(nx, ny, nz)
    cells = [(i, j, k) for k in range(nz) for j in range(ny) for i in range(nx)]
    return g, cells, [g.hex(*c) for c in cells]


def draw_cut_hexes(renderer, points, hexes, groups, cut_x):
    """Hexes with centre x < cut_x, one colour per group; the others faint."""
    grid = hex_grid(points, hexes)
    centres = cell_centres(grid)
    for ids, colour in groups:
        kept = [i for i in ids if centres[i][0] < cut_x]
        if kept:
            renderer.AddActor(polydata_actor(surface_of(extract_cells(grid, kept)), colour))
    gone = [i for ids, _ in groups for i in ids if centres[i][0] >= cut_x]
    if gone:
        renderer.AddActor(polydata_actor(skin_of(grid, sorted(gone)), (0.6, 0.6, 0.65),
                                         edges=False, opacity=0.1))
    renderer.SetUseDepthPeeling(1)
    return grid


def op_pillow(path):
    window = make_window(1200, 440)
    results = {}
    # 1. a 4 x 4 x 2 block; shrink set: the 2 x 2 hexes of the top layer in the middle
    g, cells, hexes = block(4, 4, 2)
    shrink = [i for i, (a, b, c) in enumerate(cells) if c == 1 and 1 <= a <= 2 and 1 <= b <= 2]
    rest = [i for i in range(len(hexes)) if i not in shrink]
    r = new_renderer(window, (0, 0, 1 / 3, 1), "shrink set: 4 hexes (blue)")
    draw_cut_hexes(r, g.points, hexes, [(rest, GREY), (shrink, FACE_COLOUR)], 2.0)
    r.AddActor2D(text_actor("4 x 4 x 2 block; hexes with centre x > 2 faint", 0.5, 0.03, 13, justify="centre"))
    set_camera(r, (2, 2, 1), (1.6, -1.0, 1.1), (0, 0, 1), zoom=1.0)
    P2, H2, new = pillow(g.points, hexes, shrink, inset=0.4)
    _, sj = scaled_jacobian(hex_grid(P2, H2))
    results["pillow"] = (len(new), len(H2), float(sj.min()))
    r = new_renderer(window, (1 / 3, 0, 2 / 3, 1), "pillow: %d new hexes (orange)" % len(new))
    draw_cut_hexes(r, P2, H2, [(rest, GREY), (shrink, FACE_COLOUR), (new, HEX_COLOUR)], 2.0)
    r.AddActor2D(text_actor("one hex on each face around the set; min sj %.2f" % sj.min(),
                            0.5, 0.03, 13, justify="centre"))
    set_camera(r, (2, 2, 1), (1.6, -1.0, 1.1), (0, 0, 1), zoom=1.0)
    # 2. boundary layer: the whole 3 x 3 x 3 block is the shrink set
    g, cells, hexes = block(3, 3, 3)
    P3, H3, new = pillow(g.points, hexes, list(range(len(hexes))), inset=0.5)
    _, sj = scaled_jacobian(hex_grid(P3, H3))
    results["boundary_layer"] = (len(new), len(H3), float(sj.min()))
    r = new_renderer(window, (2 / 3, 0, 1, 1), "boundary layer: %d new hexes" % len(new))
    draw_cut_hexes(r, P3, H3, [(list(range(27)), FACE_COLOUR), (new, HEX_COLOUR)], 2.0)
    r.AddActor2D(text_actor("shrink set = all 27 hexes of a 3 x 3 x 3 block; min sj %.2f" % sj.min(),
                            0.5, 0.03, 13, justify="centre"))
    set_camera(r, (1.5, 1.5, 1.5), (1.6, -1.0, 1.1), (0, 0, 1), zoom=1.0)
    write_png(window, path)
    return results


def do_schematics(args):
    out = args.out
    n, l1, l2, both = op_dual_loops(os.path.join(out, "op_dual_loops.png"))
    print("  dual loops: %d quads, loops of %d and %d quads crossing at %d points" % (n, l1, l2, both))
    for name, op in (("cross", op_cross), ("blind chord", op_blind_chord)):
        a, c, ch, cd = op(os.path.join(out, "op_%s.png" % name.replace(" ", "_")))
        print("  %s: hex attached on %d front faces, %d new front faces, chord lengths (before, after) %s,"
              " quads on both of the first two chords: %d before, %d after"
              % (name, a, c, ch, cd["cd_before"], cd["cd_after"]))
    sj = op_join(os.path.join(out, "op_join.png"))
    print("  join: scaled Jacobian of hexes A, B before %s, after %s" % (
        ", ".join("%.3f" % s for s in sj[0]), ", ".join("%.3f" % s for s in sj[1])))
    res = op_pillow(os.path.join(out, "op_pillow.png"))
    for k, (new, total, mn) in sorted(res.items()):
        print("  %s: %d new hexes, %d in all, scaled Jacobian min %.3f" % (k, new, total, mn))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                     epilog="Run under xvfb-run -a; see doc/Whisker_weaving/pictures.md.")
    parser.add_argument("--cli", default=os.path.join(ROOT, "build", "bin", "whisker_weave"),
                        help="the whisker_weave program (default: build/bin/whisker_weave)")
    parser.add_argument("--out", default=os.path.join(ROOT, "doc", "Whisker_weaving", "fig"),
                        help="folder of the PNGs (default: doc/Whisker_weaving/fig)")
    parser.add_argument("--work", help="folder for the meshes and reports (default: a temporary one, removed)")
    parser.add_argument("--parts", nargs="*", default=DEFAULT_PARTS,
                        help="parts to mesh and draw (default: %s; known: %s)"
                        % (" ".join(DEFAULT_PARTS), " ".join(sorted(PARTS))))
    parser.add_argument("--reuse", action="store_true",
                        help="use the meshes already in --work instead of meshing again")
    parser.add_argument("--threads", type=int, default=1, help="--threads of whisker_weave (default 1)")
    parser.add_argument("--no-parts", action="store_true", help="only the schematics")
    parser.add_argument("--no-schematics", action="store_true", help="only the meshed parts")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    t0 = time.time()
    if not args.no_schematics:
        print("schematics:")
        do_schematics(args)
    if not args.no_parts:
        if not args.reuse and not os.access(args.cli, os.X_OK):
            sys.exit("no whisker_weave program at %s (give --cli)" % args.cli)
        print("parts:")
        do_parts(args)
    print("done in %.0f s" % (time.time() - t0))


if __name__ == "__main__":
    main()
