"""Lumen's VTK classes for VTK's Python (python3-vtk9).

The filters take and give VTK's own Python objects, so they connect to any vtkmodules algorithm:

    import lumen
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    reader = vtkXMLPolyDataReader(file_name="surface.vtp")
    centroids = lumen.vtkLumenSliceCentroids(input_connection=reader.output_port)

Parameters cross as the JSON of run.json: every stage algorithm has SetParametersJSON (a whole
run.json or the stage's own section) and GetParametersJSON.
"""

# VTK's modules the wrapped classes derive from, imported first so their types are known.
from vtkmodules import vtkCommonCore, vtkCommonDataModel, vtkCommonExecutionModel  # noqa: F401
from vtkmodules import vtkRenderingCore, vtkInteractionStyle  # noqa: F401

from .vtkLumenFilters import *  # noqa: F401,F403
from .vtkLumenRendering import *  # noqa: F401,F403
