"""Lumen's VTK classes for VTK's Python (python3-vtk9).

The filters take and give VTK's own Python objects, so they connect to any vtkmodules algorithm:

    import lumen
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    reader = vtkXMLPolyDataReader()
    reader.SetFileName("surface.vtp")
    centroids = lumen.vtkLumenSliceCentroids()
    centroids.SetInputConnection(reader.GetOutputPort())

Parameters cross as the JSON of run.json: the stage algorithms (vtkLumenPhantomSource,
vtkLumenSegmentation, vtkLumenSurface, vtkLumenLappedTexture, vtkLumenRun) have SetParametersJSON
(a whole run.json or the stage's own section) and GetParametersJSON; configure_path_filters does
the same for the two path filters.
"""

import json

# VTK's modules the wrapped classes derive from, imported first so their types are known.
from vtkmodules import vtkCommonCore, vtkCommonDataModel, vtkCommonExecutionModel  # noqa: F401
from vtkmodules import vtkRenderingCore, vtkInteractionStyle  # noqa: F401

from .vtkLumenFilters import *  # noqa: F401,F403
from .vtkLumenRendering import *  # noqa: F401,F403

_PATH_KEYS = {"planes", "plane_spacing", "degree", "control_points", "step", "clearance",
              "refinements", "allow_outside", "start", "end", "strict", "seed", "target",
              "all_branches"}


def configure_path_filters(centroids, spline, parameters):
    """Sets a vtkLumenSliceCentroids and a vtkLumenBSplinePath from the "path" section of
    run.json (`parameters`: its text, or the parsed dict of a whole run.json or of the section),
    as `lumen path --config` does. Raises ValueError naming an unknown key or a bad "planes"."""
    if isinstance(parameters, str):
        parameters = json.loads(parameters)
    if "source" in parameters and "path" in parameters:
        parameters = parameters["path"]
    unknown = sorted(set(parameters) - _PATH_KEYS)
    if unknown:
        raise ValueError("path." + unknown[0] + ": unknown parameter")
    # The two filters march along one tube; routes through branches are lumen path's (and
    # vtkLumenRun's). The first segmentation seed ("seed") only picks a tree's start.
    if "target" in parameters or parameters.get("all_branches", False):
        key = "target" if "target" in parameters else "all_branches"
        raise ValueError("path." + key + ": routes through branches need lumen path or "
                         "vtkLumenRun, not the slice-centroid and B-spline filters")
    planes = parameters.get("planes", "adaptive")
    if planes == "route":
        raise ValueError("path.planes: 'route' planes follow the distance map's route, which "
                         "needs lumen path or vtkLumenRun, not the slice-centroid and B-spline "
                         "filters")
    if planes not in ("adaptive", "axis"):
        raise ValueError("path.planes: must be adaptive or axis, not " + repr(planes))
    centroids.SetMode(centroids.AXIS if planes == "axis" else centroids.ADAPTIVE)
    centroids.SetPlaneSpacing(parameters.get("plane_spacing", 5.0))
    centroids.SetUseStartPoint("start" in parameters)
    if "start" in parameters:
        centroids.SetStartPoint(parameters["start"])
    centroids.SetUseEndPoint("end" in parameters)
    if "end" in parameters:
        centroids.SetEndPoint(parameters["end"])
    spline.SetDegree(parameters.get("degree", 3))
    spline.SetNumberOfControlPoints(parameters.get("control_points", 0))
    spline.SetStep(parameters.get("step", 1.0))
    spline.SetMinimumClearanceRatio(parameters.get("clearance", 0.3))
    spline.SetMaximumNumberOfRefinements(parameters.get("refinements", 20))
    spline.SetAllowOutside(bool(parameters.get("allow_outside", False)))
    spline.SetStrict(bool(parameters.get("strict", False)))
