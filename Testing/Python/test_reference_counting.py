"""No leak: every Lumen class, alone or connected as in a pipeline, updated or not, is destroyed
(its C++ DeleteEvent fires) once Python drops it, in 1,000 create/drop cycles each."""

import gc

import lumen
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

CYCLES = 1000
CLASSES = ["vtkLumenPhantomSource", "vtkLumenSegmentation", "vtkLumenSurface",
           "vtkLumenLappedTexture", "vtkLumenSliceCentroids", "vtkLumenBSplinePath",
           "vtkLumenDualGraph", "vtkLumenRun", "vtkLumenEvaluation", "vtkLumenWalkThroughCamera",
           "vtkLumenCoverage", "vtkLumenUnfoldedView", "vtkLumenEndoscopeStyle",
           "vtkLumenTrackballStyle"]


def test_every_class_is_destroyed_when_dropped():
    deleted = []
    for name in CLASSES:
        for cycle in range(CYCLES):
            obj = getattr(lumen, name)()
            obj.AddObserver(vtkCommand.DeleteEvent, lambda caller, event, n=name: deleted.append(n))
            del obj
    gc.collect()
    for name in CLASSES:
        assert deleted.count(name) == CYCLES, name


def test_connected_pipelines_and_their_outputs_are_destroyed(cli_run):
    out, _ = cli_run
    deleted = []

    def watch(obj):
        obj.AddObserver(vtkCommand.DeleteEvent, lambda caller, event: deleted.append(1))
        return obj

    watched = 0
    for cycle in range(CYCLES):
        reader = watch(vtkXMLPolyDataReader())
        centroids = watch(lumen.vtkLumenSliceCentroids())
        spline = watch(lumen.vtkLumenBSplinePath())
        segmentation = watch(lumen.vtkLumenSegmentation())
        surface = watch(lumen.vtkLumenSurface())
        surface.SetInputConnection(segmentation.GetOutputPort(1))
        centroids.SetInputConnection(surface.GetOutputPort())
        spline.SetInputConnection(centroids.GetOutputPort())
        spline.SetSurfaceConnection(surface.GetOutputPort())
        watch(spline.GetOutputDataObject(0))
        watch(segmentation.GetLevelSetOutput())
        watched += 7
        if cycle % 100 == 0:
            # An executed pipeline too (the filters' outputs hold data then).
            reader.SetFileName(str(out / "surface.vtp"))
            centroids.SetInputConnection(reader.GetOutputPort())
            spline.SetSurfaceConnection(reader.GetOutputPort())
            spline.Update()
            assert spline.GetOutput().GetNumberOfPoints() > 0
        del reader, centroids, spline, segmentation, surface
    gc.collect()
    assert len(deleted) == watched
