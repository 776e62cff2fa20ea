"""Renders what `lumen run phantom` wrote, offscreen, to one PNG of two panels: on the left the
lumen surface (translucent) from the front with the walk-through path (green) and the phantom's
true centreline (yellow); on the right the endoscope's view from a point of the path, looking
along its tangent, into the lapped-textured surface (surface-textured.vtp, surface-texture.png).

    xvfb-run -a python3 Documentation/render-run.py lumen-out Documentation/run-phantom.png [0.1]

The optional last argument is where on the path the endoscope is, as a fraction of its length.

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


def endoscope(folder, fraction):
    """A renderer with the textured surface seen from the path at `fraction` of its length."""
    path = read(f"{folder}/path.vtp")
    arc = path.GetPointData().GetArray("ArcLength")
    tangent = path.GetPointData().GetArray("Tangent")
    normal = path.GetPointData().GetArray("Normal")
    if arc is None or tangent is None or normal is None:
        sys.exit(f"render-run: error: '{folder}/path.vtp' has no ArcLength/Tangent/Normal arrays")
    target = fraction * arc.GetValue(path.GetNumberOfPoints() - 1)
    i = min(range(path.GetNumberOfPoints()), key=lambda k: abs(arc.GetValue(k) - target))
    eye = path.GetPoint(i)
    t = tangent.GetTuple3(i)
    n = normal.GetTuple3(i)
    image = vtk.vtkPNGReader()
    image.SetFileName(f"{folder}/surface-texture.png")
    texture = vtk.vtkTexture()
    texture.SetInputConnection(image.GetOutputPort())
    texture.InterpolateOn()
    texture.RepeatOn()
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputData(read(f"{folder}/surface-textured.vtp"))
    mapper.ScalarVisibilityOff()
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.SetTexture(texture)
    actor.GetProperty().SetAmbient(0.15)
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0.0, 0.0, 0.0)
    renderer.AddActor(actor)
    renderer.SetViewport(0.5, 0.0, 1.0, 1.0)
    light = vtk.vtkLight()  # the endoscope's own lamp, at the camera
    light.SetLightTypeToHeadlight()
    renderer.AddLight(light)
    camera = renderer.GetActiveCamera()
    camera.SetPosition(*eye)
    camera.SetFocalPoint(*(eye[k] + 10.0 * t[k] for k in range(3)))
    camera.SetViewUp(*n)
    camera.SetViewAngle(80.0)  # a wide-angle endoscope lens
    camera.SetClippingRange(0.5, 400.0)
    return renderer


def main(folder, output, fraction):
    renderer = vtk.vtkRenderer()
    renderer.SetViewport(0.0, 0.0, 0.5, 1.0)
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
    window.AddRenderer(endoscope(folder, fraction))
    window.SetSize(1400, 900)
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
    if len(sys.argv) not in (3, 4):
        sys.exit("usage: render-run.py RUN_FOLDER OUTPUT.png [PATH_FRACTION]")
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]) if len(sys.argv) == 4 else 0.1)
