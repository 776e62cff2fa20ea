"""A VTK-style offscreen regression test, written as a user would: the walk-through view of a run
(its lapped-textured surface lit by the endoscope's lamp) at a fixed arc length, compared with a
baseline PNG through vtkTesting with the threshold VTK's own tests use (10).

Regenerate the baseline after a deliberate change of the look, and look at it before committing:
    LUMEN_REGENERATE_BASELINES=1 xvfb-run -a ctest --preset default -R Python.walk_regression
"""

import os
import tempfile

import pytest

import lumen
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL implementations)
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.vtkRenderingCore import (vtkActor, vtkLight, vtkPolyDataMapper, vtkRenderer,
                                         vtkRenderWindow, vtkTexture, vtkWindowToImageFilter)
from vtkmodules.vtkTestingRendering import vtkTesting

BASELINE = os.path.join(os.environ["LUMEN_TEST_BASELINE_DIR"], "Python-walk.png")
ARC_LENGTH = 100.0  # mm along the path: the lower esophagus of the small phantom
THRESHOLD = 10.0


def read(reader_class, path):
    reader = reader_class()
    reader.SetFileName(str(path))
    reader.Update()
    return reader.GetOutput()


def walk_view(run_folder, arc_length):
    """The window showing the run's walk-through view at `arc_length` mm."""
    texture = vtkTexture()
    texture.SetInputData(read(vtkPNGReader, run_folder / "surface-texture.png"))
    texture.RepeatOn()
    texture.InterpolateOn()
    mapper = vtkPolyDataMapper()
    mapper.SetInputData(read(vtkXMLPolyDataReader, run_folder / "surface-textured.vtp"))
    wall = vtkActor()
    wall.SetMapper(mapper)
    wall.SetTexture(texture)
    # A bright lamp at the camera without fall-off: VTK's image comparison ignores per-pixel
    # differences below its own threshold, so a dark view would match almost any other.
    lamp = vtkLight()
    lamp.SetLightTypeToHeadlight()
    lamp.PositionalOn()
    lamp.SetConeAngle(80.0)
    lamp.SetIntensity(1.6)
    renderer = vtkRenderer()
    renderer.AddActor(wall)
    renderer.AddLight(lamp)
    camera = lumen.vtkLumenWalkThroughCamera()
    assert camera.SetPath(read(vtkXMLPolyDataReader, run_folder / "path.vtp"))
    camera.SetArcLength(arc_length)
    camera.Apply(renderer.GetActiveCamera())
    renderer.GetActiveCamera().SetViewAngle(110.0)
    renderer.GetActiveCamera().SetClippingRange(0.2, 1000.0)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(320, 240)
    window.AddRenderer(renderer)
    window.Render()
    return window


def capture(window):
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.ReadFrontBufferOff()
    grab.Update()
    return grab


def compare(window):
    testing = vtkTesting()
    for argument in ("-V", BASELINE, "-T", tempfile.gettempdir()):
        testing.AddArgument(argument)
    return testing.RegressionTest(capture(window), THRESHOLD)


@pytest.fixture(scope="module")
def display():
    if not os.environ.get("DISPLAY"):
        pytest.fail("the walk-through regression test needs an X display (DISPLAY is not set); "
                    "run it under xvfb-run -a")


def test_walk_view_matches_its_baseline(display, cli_run):
    out, _ = cli_run
    window = walk_view(out, ARC_LENGTH)
    if os.environ.get("LUMEN_REGENERATE_BASELINES"):
        grab = capture(window)  # kept: an output port does not keep its algorithm alive
        writer = vtkPNGWriter()
        writer.SetInputConnection(grab.GetOutputPort())
        writer.SetFileName(BASELINE)
        writer.Write()
    assert compare(window) == vtkTesting.PASSED


def test_another_arc_length_does_not_match(display, cli_run):
    # The comparison can fail: 60 mm further down the view differs from the baseline.
    out, _ = cli_run
    assert compare(walk_view(out, ARC_LENGTH + 60.0)) == vtkTesting.FAILED
