#!/usr/bin/python3
"""Cross-section of a hex mesh, coloured by the scaled Jacobian (Verdict, via VTK).

usage: xvfb-run -a /usr/bin/python3 section_view.py MESH.vtk OUT.png AXIS OFFSET [SIZE]

Cuts the hexes of MESH (legacy VTK unstructured grid) by the plane AXIS
(x, y or z) = OFFSET and renders the cut, looking along AXIS, with its cell
edges; colour: red at scaled Jacobian <= 0.1, through yellow and green, to
blue at 1. Debian's VTK renders off screen only under xvfb-run.
"""
import sys
import vtk


def main():
    if len(sys.argv) < 5 or sys.argv[3] not in ("x", "y", "z"):
        sys.exit(__doc__)
    mesh, png, axis, offset = sys.argv[1], sys.argv[2], "xyz".index(sys.argv[3]), float(sys.argv[4])
    size = int(sys.argv[5]) if len(sys.argv) > 5 else 800
    reader = vtk.vtkUnstructuredGridReader()
    reader.SetFileName(mesh)
    quality = vtk.vtkMeshQuality()
    quality.SetInputConnection(reader.GetOutputPort())
    quality.SetHexQualityMeasureToScaledJacobian()
    normal = [0.0, 0.0, 0.0]
    normal[axis] = 1.0
    origin = [0.0, 0.0, 0.0]
    origin[axis] = offset
    plane = vtk.vtkPlane()
    plane.SetOrigin(origin)
    plane.SetNormal(normal)
    cutter = vtk.vtkCutter()
    cutter.SetCutFunction(plane)
    cutter.SetInputConnection(quality.GetOutputPort())
    cutter.Update()
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.0, 0.66)
    lut.Build()
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(cutter.GetOutputPort())
    mapper.SetScalarModeToUseCellFieldData()
    mapper.SelectColorArray("Quality")
    mapper.SetScalarRange(0.1, 1.0)
    mapper.SetLookupTable(lut)
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().EdgeVisibilityOn()
    actor.GetProperty().SetEdgeColor(0, 0, 0)
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle("scaled Jacobian")
    bar.SetNumberOfLabels(4)
    renderer = vtk.vtkRenderer()
    renderer.AddActor(actor)
    renderer.AddActor2D(bar)
    renderer.SetBackground(1, 1, 1)
    camera = renderer.GetActiveCamera()
    eye = list(origin)
    eye[axis] -= 10.0
    camera.SetPosition(eye)
    camera.SetFocalPoint(origin)
    camera.SetViewUp((0, 0, 1) if axis != 2 else (0, 1, 0))
    renderer.ResetCamera()
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.AddRenderer(renderer)
    window.SetSize(size, size)
    window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(png)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()


if __name__ == "__main__":
    main()
