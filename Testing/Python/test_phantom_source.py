"""vtkLumenPhantomSource makes every organ's phantom: Organ and Collapsed are its properties, as
the "organ" and "collapsed" keys of the phantom section of run.json are."""

import json

import lumen
from conftest import Messages


def generate(organ, collapsed=False):
    source = lumen.vtkLumenPhantomSource()
    source.SetOrgan(organ)
    source.SetCollapsed(collapsed)
    messages = Messages(source)
    source.Update()
    assert not messages.errors, messages.errors
    return source


def inside_voxels(image):
    scalars = image.GetPointData().GetScalars()
    return sum(int(scalars.GetValue(i)) for i in range(scalars.GetNumberOfTuples()))


def test_airway_phantom_is_the_bronchial_tree():
    source = generate("airway")
    assert source.GetOrgan() == "airway"
    assert json.loads(source.GetParametersJSON())["organ"] == "airway"
    # 1 mm voxels over the tree's walls with a 12 mm margin (README: small 196 x 138 x 238).
    assert source.GetOutput().GetDimensions() == (196, 138, 238)
    assert source.GetOutput().GetSpacing() == (1.0, 1.0, 1.0)
    centerline = source.GetCenterlineOutput()
    assert centerline.GetNumberOfCells() == 31
    branch = centerline.GetCellData().GetArray("BranchId")
    assert sorted(int(branch.GetTuple1(c)) for c in range(31)) == list(range(31))
    seeds = json.loads(source.GetSeedsJSON())
    assert len(seeds["branches"]) == 31 and seeds["generations"] == 4
    # The lung around the tree is parenchyma (about -850 HU), the lumen air.
    low, high = source.GetOutput().GetScalarRange()
    assert low < -900 and high > 0


def test_collapsed_colon_holds_less_gas_than_the_distended_one():
    distended = generate("colon")
    collapsed = generate("colon", collapsed=True)
    assert collapsed.GetCollapsed() and not distended.GetCollapsed()
    assert json.loads(collapsed.GetParametersJSON())["collapsed"] is True
    assert collapsed.GetCenterlineOutput().GetNumberOfCells() == 1
    full = inside_voxels(distended.GetTruthMaskOutput())
    narrowed = inside_voxels(collapsed.GetTruthMaskOutput())
    # Two 20 mm stretches of a 16 .. 30 mm radius narrowed to a 3 mm channel: some tens of mL of
    # the 1680 mL (voxels of 2.5 mm: 15.6 mm^3 each).
    assert 0.005 * full < full - narrowed < 0.1 * full, (full, narrowed)


def test_collapsed_upper_gi_phantom_is_refused():
    source = lumen.vtkLumenPhantomSource()
    source.SetCollapsed(True)
    messages = Messages(source)
    source.Update()
    assert any("collapsed" in m for m in messages.errors), messages.errors
    assert source.GetOutput().GetNumberOfPoints() == 0
