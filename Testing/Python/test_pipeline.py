"""The whole pipeline driven from Python gives what `lumen run` gives for the same parameters."""

import json
import os
import shutil
import subprocess
import time
from pathlib import Path

import pytest

import lumen
from conftest import Messages
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonTransforms import vtkTransform
from vtkmodules.vtkFiltersGeneral import vtkTransformPolyDataFilter
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

TOLERANCE = 1e-9


def read_polydata(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    return reader.GetOutput()


def assert_close(actual, expected, what):
    assert abs(actual - expected) <= TOLERANCE, f"{what}: {actual!r} vs the CLI's {expected!r}"


def test_filters_take_vtk_python_objects(cli_run):
    out, _ = cli_run
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(out / "surface.vtp"))
    centroids = lumen.vtkLumenSliceCentroids()
    centroids.SetInputConnection(reader.GetOutputPort())
    centroids.Update()
    assert centroids.GetOutput().GetNumberOfPoints() > 10
    assert centroids.GetOutput().GetPointData().GetArray("EquivalentRadius") is not None


def test_python_pipeline_matches_the_cli(cli_run, python_pipeline):
    out, _ = cli_run
    evaluation = json.loads((out / "evaluation.json").read_text())
    p = python_pipeline
    phantom = p["phantom"]
    assessor = lumen.vtkLumenEvaluation()
    masks = json.loads(assessor.CompareMasks(p["segmentation"].GetOutput(),
                                             phantom.GetTruthMaskOutput()))
    for key in ("dice", "jaccard", "volume_ml", "mean_surface_distance_mm", "hausdorff95_mm"):
        assert_close(masks[key], evaluation["segmentation"][key], "segmentation " + key)
    assert 0.98 < masks["dice"] < 1.0

    surface = p["surface"].GetOutput()
    path = p["spline"].GetOutput()
    error = json.loads(assessor.EvaluatePath(path, phantom.GetCenterlineOutput(), surface))
    for key in ("mean_distance", "p95_distance", "max_distance", "coverage", "inside_fraction",
                "minimum_clearance", "path_length"):
        assert_close(error[key], evaluation["path"][key], "path " + key)
    assert error["samples"] == evaluation["path"]["samples"]

    texture = p["texture"]
    t = evaluation["texture"]
    assert_close(texture.GetCoverage(), t["coverage"], "texture coverage")
    assert texture.GetNumberOfPatches() == t["patches"]
    assert texture.GetNumberOfFlippedTriangles() == t["flipped_triangles"]
    assert_close(texture.GetAreaDistortionMean(), t["area_distortion_mean"], "area distortion")
    assert_close(texture.GetAngleDistortionP95(), t["angle_distortion_p95"], "angle distortion")

    # The path itself, sample by sample, against the CLI's path.vtp.
    cli_path = read_polydata(out / "path.vtp")
    assert path.GetNumberOfPoints() == cli_path.GetNumberOfPoints()
    for i in range(0, path.GetNumberOfPoints(), 7):
        for a, b in zip(path.GetPoint(i), cli_path.GetPoint(i)):
            assert_close(a, b, f"path point {i}")


def test_parameters_round_trip_as_run_json(cli_run, python_pipeline):
    _, run_json = cli_run
    saved = json.loads(run_json)
    for name in ("phantom", "segmentation", "surface", "texture"):
        assert json.loads(python_pipeline[name].GetParametersJSON()) == saved[name], name


def test_segmentation_reports_progress(python_pipeline):
    progress = python_pipeline["progress"]
    assert len(progress) >= 10
    assert progress == sorted(progress)
    assert progress[-1] == 1.0


def test_whole_run_matches_the_cli(cli_run):
    out, run_json = cli_run
    run = lumen.vtkLumenRun()
    assert run.SetParametersJSON(run_json)
    stages = []
    run.AddObserver(vtkCommand.ProgressEvent,
                    lambda caller, event: stages.append(caller.GetProgressText()))
    run.Update()
    evaluation = json.loads((out / "evaluation.json").read_text())
    ours = json.loads(run.GetEvaluationJSON())
    for section in ("segmentation", "path", "texture"):
        for key, value in evaluation[section].items():
            assert_close(ours[section][key], value, section + " " + key)
    assert json.loads(run.GetParametersJSON()) == json.loads(run_json)
    assert run.GetPolyDataOutput(run.PATH).GetNumberOfPoints() == evaluation["path"]["samples"]
    assert run.GetOutput(run.MASK).GetDimensions() == (96, 96, 128)
    assert {"source", "segment", "surface", "texture", "path"} <= set(stages)


def test_whole_run_on_a_volume_file_feeds_image_filters(cli_run, python_pipeline):
    # A user's volume is read when the pipeline asks for information, so an image filter
    # downstream gets the whole grid.
    from vtkmodules.vtkImagingCore import vtkImageCast
    out, run_json = cli_run
    parameters = json.loads(run_json)
    parameters["source"] = str(out / "volume.nrrd")
    del parameters["phantom"]
    parameters["texture"]["enabled"] = False
    run = lumen.vtkLumenRun()
    assert run.SetParametersJSON(json.dumps(parameters))
    cast = vtkImageCast()
    cast.SetInputConnection(run.GetOutputPort(run.MASK))
    cast.SetOutputScalarTypeToFloat()
    cast.Update()
    assert cast.GetOutput().GetDimensions() == (96, 96, 128)
    masks = json.loads(lumen.vtkLumenEvaluation().CompareMasks(
        run.GetOutput(run.MASK), python_pipeline["segmentation"].GetOutput()))
    assert masks["dice"] == 1.0
    assert run.GetEvaluationJSON() == "null"
    assert run.GetPolyDataOutput(run.TEXTURED_SURFACE).GetNumberOfPoints() == 0


def test_abort_from_a_progress_observer_stops_the_segmentation(python_pipeline):
    segmentation = lumen.vtkLumenSegmentation()
    segmentation.SetParametersJSON(python_pipeline["segmentation"].GetParametersJSON())
    segmentation.SetInputData(python_pipeline["phantom"].GetOutput())
    aborted = []

    def abort(caller, event):
        if caller.GetProgress() > 0.2 and not aborted:
            aborted.append(time.monotonic())
            caller.SetAbortExecute(1)

    segmentation.AddObserver(vtkCommand.ProgressEvent, abort)
    segmentation.Update()
    returned = time.monotonic()
    assert aborted, "no progress past 0.2 was reported"
    assert segmentation.GetOutput().GetNumberOfPoints() == 0
    assert segmentation.GetLevelSetOutput().GetNumberOfPoints() == 0
    assert returned - aborted[0] < 0.5  # the pipeline layer's promise: stopped within 0.5 s
    # The next update starts afresh (the executive clears the flag) and completes.
    segmentation.RemoveAllObservers()
    segmentation.Modified()
    segmentation.Update()
    assert segmentation.GetOutput().GetNumberOfPoints() == 96 * 96 * 128


@pytest.mark.parametrize("json_text, key", [
    ('{"iterations": "many"}', "iterations"),
    ('{"curvature": 0.2, "balloon": 1}', "balloon"),
    ('{"propagation": 1.0', "not valid JSON"),
])
def test_bad_segmentation_parameters_are_an_error_naming_them(json_text, key):
    segmentation = lumen.vtkLumenSegmentation()
    before = segmentation.GetParametersJSON()
    messages = Messages(segmentation)
    assert not segmentation.SetParametersJSON(json_text)
    assert len(messages.errors) == 1 and key in messages.errors[0], messages.errors
    assert segmentation.GetParametersJSON() == before


def test_join_gap_is_a_run_json_key(python_pipeline):
    segmentation = lumen.vtkLumenSegmentation()
    assert segmentation.GetJoinGapMm() == 0.0
    segmentation.SetJoinGapMm(20.0)
    assert json.loads(segmentation.GetParametersJSON())["join_gap_mm"] == 20.0
    assert segmentation.SetParametersJSON(json.dumps({"join_gap_mm": 12.5}))
    assert segmentation.GetJoinGapMm() == 12.5
    # Out of range: the update fails naming the key, and nothing is produced.
    segmentation.SetJoinGapMm(-1.0)
    segmentation.SetSeedsJSON(python_pipeline["phantom"].GetSeedsJSON())
    segmentation.SetInputData(python_pipeline["phantom"].GetOutput())
    messages = Messages(segmentation)
    segmentation.Update()
    assert any("join_gap_mm" in m for m in messages.errors), messages.errors
    assert segmentation.GetOutput().GetNumberOfPoints() == 0


def test_a_seed_outside_the_volume_fails_the_update(python_pipeline):
    segmentation = lumen.vtkLumenSegmentation()
    segmentation.SetInputData(python_pipeline["phantom"].GetOutput())
    segmentation.AddSeed(1e4, 0.0, 0.0, 3.0)
    messages = Messages(segmentation)
    segmentation.Update()
    assert any("seed" in m for m in messages.errors), messages.errors
    assert segmentation.GetOutput().GetNumberOfPoints() == 0


def test_seeds_json_sets_the_phantoms_seeds(cli_run, python_pipeline):
    _, run_json = cli_run
    segmentation = lumen.vtkLumenSegmentation()
    assert segmentation.SetSeedsJSON(python_pipeline["phantom"].GetSeedsJSON())
    saved = json.loads(run_json)["segmentation"]["seeds"]
    assert json.loads(segmentation.GetParametersJSON())["seeds"] == saved
    messages = Messages(segmentation)
    assert not segmentation.SetSeedsJSON('{"seeds": [{"radius": 3}]}')
    assert len(messages.errors) == 1 and "seeds[0]" in messages.errors[0], messages.errors
    assert segmentation.GetNumberOfSeeds() == len(saved)


def test_speed_image_is_a_run_json_key_and_a_bad_one_fails_the_update(python_pipeline, tmp_path):
    segmentation = lumen.vtkLumenSegmentation()
    segmentation.SetInputData(python_pipeline["phantom"].GetOutput())
    missing = str(tmp_path / "missing.nrrd")
    assert segmentation.SetParametersJSON(json.dumps({"speed_image": missing}))
    assert segmentation.GetSpeedImage() == missing
    segmentation.SetSpeedImage("")
    assert json.loads(segmentation.GetParametersJSON())["speed_image"] == ""
    segmentation.SetSpeedImage(missing)
    assert json.loads(segmentation.GetParametersJSON())["speed_image"] == missing
    assert segmentation.SetSeedsJSON(python_pipeline["phantom"].GetSeedsJSON())
    messages = Messages(segmentation)
    segmentation.Update()
    assert len(messages.errors) == 1 and missing in messages.errors[0], messages.errors
    assert segmentation.GetOutput().GetNumberOfPoints() == 0


def edge_neighbors(polydata):
    array = polydata.GetCellData().GetArray("EdgeNeighbors")
    return [[int(array.GetComponent(t, k)) for k in range(3)]
            for t in range(array.GetNumberOfTuples())]


def test_dual_graph_of_the_closed_surface(python_pipeline):
    graph = lumen.vtkLumenDualGraph()
    graph.SetInputConnection(python_pipeline["surface"].GetOutputPort())
    graph.Update()
    mesh = graph.GetOutput()
    neighbors = edge_neighbors(mesh)
    assert len(neighbors) == mesh.GetNumberOfPolys() > 1000
    assert graph.GetNumberOfBoundaryEdges() == graph.GetNumberOfNonManifoldEdges() == 0
    polys = mesh.GetPolys().GetData()
    corners = [tuple(int(polys.GetValue(4 * t + 1 + k)) for k in range(3))
               for t in range(len(neighbors))]
    for t, across in enumerate(neighbors):
        for k, u in enumerate(across):
            # Edge k of t (corners k, k + 1) is an edge of u, and t is u's neighbour across it.
            edge = {corners[t][k], corners[t][(k + 1) % 3]}
            assert edge <= set(corners[u]), (t, k, u)
            assert neighbors[u].count(t) == 1, (t, u)


def test_dual_graph_of_an_open_surface_marks_its_boundary(python_pipeline):
    from vtkmodules.vtkCommonDataModel import vtkPlane
    from vtkmodules.vtkFiltersCore import vtkClipPolyData
    plane = vtkPlane()
    plane.SetOrigin(python_pipeline["surface"].GetOutput().GetCenter())
    plane.SetNormal(0.0, 0.0, 1.0)
    clip = vtkClipPolyData()
    clip.SetClipFunction(plane)
    clip.SetInputConnection(python_pipeline["surface"].GetOutputPort())
    graph = lumen.vtkLumenDualGraph()
    graph.SetInputConnection(clip.GetOutputPort())
    graph.Update()
    marks = sum(row.count(-1) for row in edge_neighbors(graph.GetOutput()))
    assert graph.GetNumberOfBoundaryEdges() > 10
    assert marks == graph.GetNumberOfBoundaryEdges()


def compare_json(actual, expected, where):
    """Numbers within TOLERANCE, everything else equal, key by key."""
    if isinstance(expected, dict):
        assert set(actual) == set(expected), where
        for key in expected:
            compare_json(actual[key], expected[key], where + "." + key)
    elif isinstance(expected, (int, float)) and not isinstance(expected, bool):
        assert_close(actual, expected, where)
    else:
        assert actual == expected, where


def test_coverage_matches_the_cli(cli_run, python_pipeline):
    out, _ = cli_run
    coverage = lumen.vtkLumenCoverage()
    coverage.SetInputConnection(python_pipeline["surface"].GetOutputPort())
    coverage.SetPathConnection(python_pipeline["spline"].GetOutputPort())
    coverage.Update()
    compare_json(json.loads(coverage.GetStudyJSON()),
                 json.loads((out / "coverage.json").read_text()), "coverage")
    seen = coverage.GetOutput().GetCellData().GetArray("Seen")
    assert seen.GetNumberOfTuples() == coverage.GetOutput().GetNumberOfCells()
    study = json.loads(coverage.GetStudyJSON())
    assert sum(seen.GetValue(i) for i in range(seen.GetNumberOfTuples())) == \
        study["after_visits"]["seen_triangles"]


def test_unfolded_view_matches_the_cli(cli_run, python_pipeline, tmp_path):
    """The unfolded view from the Python pipeline's path, on the run's textured surface, is the
    picture `lumen render --view unfolded` writes, texel for texel."""
    out, _ = cli_run
    picture = tmp_path / "unfolded.png"
    subprocess.run([os.environ["LUMEN_EXECUTABLE"], "render", "--run", str(out), "--view",
                    "unfolded", "--out", str(picture)], check=True, stdout=subprocess.DEVNULL)
    texture = vtkPNGReader()
    texture.SetFileName(str(out / "surface-texture.png"))
    unfolded = lumen.vtkLumenUnfoldedView()
    unfolded.SetInputData(read_polydata(out / "surface-textured.vtp"))
    unfolded.SetPathConnection(python_pipeline["spline"].GetOutputPort())
    unfolded.SetTextureConnection(texture.GetOutputPort())
    unfolded.Update()
    image = unfolded.GetOutput()
    samples = python_pipeline["spline"].GetOutput().GetNumberOfPoints()
    assert image.GetDimensions() == (360, samples, 1)
    assert image.GetPointData().GetArray("CellId") is not None
    reader = vtkPNGReader()
    reader.SetFileName(str(picture))
    reader.Update()
    assert reader.GetOutput().GetDimensions() == image.GetDimensions()
    mine, theirs = image.GetPointData().GetScalars(), reader.GetOutput().GetPointData().GetScalars()
    differing = sum(1 for i in range(mine.GetNumberOfTuples())
                    if mine.GetTuple3(i) != theirs.GetTuple3(i))
    assert differing == 0, f"{differing} texels differ from the CLI's picture"


def test_unfolded_view_of_a_path_outside_is_an_error(python_pipeline):
    far = vtkTransform()
    far.Translate(500.0, 0.0, 0.0)
    moved = vtkTransformPolyDataFilter()
    moved.SetTransform(far)
    moved.SetInputConnection(python_pipeline["spline"].GetOutputPort())
    unfolded = lumen.vtkLumenUnfoldedView()
    unfolded.SetInputConnection(python_pipeline["surface"].GetOutputPort())
    unfolded.SetPathConnection(moved.GetOutputPort())
    messages = Messages(unfolded)
    unfolded.Update()
    assert len(messages.errors) == 1 and "not inside the surface" in messages.errors[0], \
        messages.errors


def test_a_dicom_file_gdcm_aborts_on_is_an_error_and_python_goes_on(tmp_path):
    # GDCM reads a series in a child process, so its assertion ends that process, not Python's.
    corpus = Path(os.environ["LUMEN_TEST_BASELINE_DIR"]).parents[1] / "Fuzz" / "corpus" / "dicom"
    folder = tmp_path / "dicom"
    folder.mkdir()
    shutil.copy(corpus / "regression-gdcm-bits-stored-above-allocated-contained.dcm",
                folder / "slice.dcm")
    run = lumen.vtkLumenRun()
    assert run.SetParametersJSON(json.dumps({"source": str(folder)}))
    messages = Messages(run)
    run.Update()
    assert len(messages.errors) == 1, messages.errors
    assert "GDCM crashed on it (SIGABRT" in messages.errors[0], messages.errors
    assert str(folder) in messages.errors[0], messages.errors
    assert run.GetOutput(run.MASK).GetNumberOfPoints() == 0
