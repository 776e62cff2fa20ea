"""Fixtures of Lumen's Python tests: the `lumen run` of the small phantom (the reference), and the
same pipeline built from Python, stage by stage, with the parameters that run saved."""

import json
import os
import subprocess

import pytest

import lumen
from vtkmodules.vtkCommonCore import vtkCommand


class Messages:
    """Collects the VTK errors an algorithm reports (an observer on ErrorEvent), so a test can
    assert the ones it expects and fail on the ones it does not."""

    def __init__(self, algorithm):
        self.errors = []
        algorithm.AddObserver(vtkCommand.ErrorEvent, self._error)

    def _error(self, caller, event, calldata=None):
        self.errors.append(str(calldata))

    # The call data of ErrorEvent is the message (a char*).
    _error.CallDataType = "string0"


@pytest.fixture(scope="session")
def cli_run(tmp_path_factory):
    """`lumen run phantom --size small`: its folder and its run.json, as text."""
    out = tmp_path_factory.mktemp("cli") / "run"
    subprocess.run([os.environ["LUMEN_EXECUTABLE"], "run", "phantom", "--size", "small",
                    "--out", str(out)], check=True, stdout=subprocess.DEVNULL)
    return out, (out / "run.json").read_text()


@pytest.fixture(scope="session")
def python_pipeline(cli_run):
    """The run's stages as VTK algorithms connected in Python, each given run.json."""
    _, run_json = cli_run
    parameters = json.loads(run_json)
    stages = {}
    stages["phantom"] = phantom = lumen.vtkLumenPhantomSource()
    assert phantom.SetParametersJSON(run_json)
    stages["segmentation"] = segmentation = lumen.vtkLumenSegmentation()
    assert segmentation.SetParametersJSON(run_json)
    segmentation.SetInputConnection(phantom.GetOutputPort(0))
    stages["surface"] = surface = lumen.vtkLumenSurface()
    assert surface.SetParametersJSON(run_json)
    surface.SetInputConnection(segmentation.GetOutputPort(1))  # run.json: input "levelset"
    stages["texture"] = texture = lumen.vtkLumenLappedTexture()
    assert texture.SetParametersJSON(run_json)
    texture.SetInputConnection(surface.GetOutputPort(0))
    stages["centroids"] = centroids = lumen.vtkLumenSliceCentroids()
    stages["spline"] = spline = lumen.vtkLumenBSplinePath()
    lumen.configure_path_filters(centroids, spline, run_json)
    centroids.SetInputConnection(surface.GetOutputPort(0))
    spline.SetInputConnection(centroids.GetOutputPort())
    spline.SetSurfaceConnection(surface.GetOutputPort(0))
    stages["progress"] = progress = []
    segmentation.AddObserver(vtkCommand.ProgressEvent,
                             lambda caller, event: progress.append(caller.GetProgress()))
    texture.Update()
    spline.Update()
    stages["parameters"] = parameters
    return stages
