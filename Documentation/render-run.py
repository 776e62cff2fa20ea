"""Renders what `lumen run phantom` wrote: the lumen surface (translucent), the walk-through path
(green) and the phantom's true centreline (yellow), offscreen, to a PNG.

    xvfb-run -a python3 Documentation/render-run.py lumen-out Documentation/run-phantom.png

Needs VTK's Python bindings (Debian: python3-vtk9). Until the viewer exists, this is how the
README's picture of a run is made.
"""
import sys

import vtk


def read(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetOutput().GetNumberOfPoints() == 0:
        sys.exit(f"render-run: error: '{path}' is missing or empty")
    return reader.GetOutput()


def main(folder, output):
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0.12, 0.13, 0.16)
    surface = vtk.vtkPolyDataMapper()
    surface.SetInputData(read(f"{folder}/surface.vtp"))
    surface.ScalarVisibilityOff()
    actor = vtk.vtkActor()
    actor.SetMapper(surface)
    actor.GetProperty().SetColor(0.9, 0.6, 0.55)
    actor.GetProperty().SetOpacity(0.35)
    renderer.AddActor(actor)
    for name, colour in (("path.vtp", (0.2, 0.9, 0.3)), ("truth-centerline.vtp", (1.0, 1.0, 0.2))):
        tube = vtk.vtkTubeFilter()
        tube.SetInputData(read(f"{folder}/{name}"))
        tube.SetRadius(1.2)
        tube.SetNumberOfSides(10)
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputConnection(tube.GetOutputPort())
        mapper.ScalarVisibilityOff()
        line = vtk.vtkActor()
        line.SetMapper(mapper)
        line.GetProperty().SetColor(*colour)
        renderer.AddActor(line)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.AddRenderer(renderer)
    window.SetSize(700, 900)
    camera = renderer.GetActiveCamera()
    camera.SetPosition(0, -1, 0)  # anterior view: LPS -y is anterior
    camera.SetFocalPoint(0, 0, 0)
    camera.SetViewUp(0, 0, 1)
    renderer.ResetCamera()
    camera.Zoom(1.3)
    window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(output)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: render-run.py RUN_FOLDER OUTPUT.png")
    main(sys.argv[1], sys.argv[2])
