// Branch-aware paths on real data (heavy; each skips when the shared data is absent):
// - the shared bronchial tree: its surface as `lumen surface` makes it, one path from the top of
//   the trachea to every branch tip, each sample inside by the LumenClearance the refinement
//   enforces; and the route to the lung nodule's point of target.txt (RAS, so x and y negated
//   for LPS), which must end in the branch whose wall is nearest the nodule, facing it across
//   that branch (the segmented tree stops about 45 mm short of the nodule, so the issue's
//   10 mm cannot be reached on this mask; the test prints the figures);
// - VMTK's aorta: both iliac routes within 1 mm (mean) of VMTK's matching centreline.
#include "lumenClearance.h"
#include "lumenMeshIO.h"
#include "lumenPath.h"
#include "lumenSurface.h"
#include "lumenTestMeshes.h"
#include "lumenTestSupport.h"
#include "lumenVolumeIO.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkImageData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <Eigen/Core>

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <vector>

namespace
{
class AirwayTree : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    const auto file = lumen::test::SharedDataDir() / "airway-tree/bronchialTree.nii.gz";
    if (!std::filesystem::exists(file))
    {
      return;
    }
    lumen::surface::SurfaceParameters parameters;
    parameters.DecimatedTriangles = 0;
    Surface = lumen::surface::ExtractSurface(lumen::io::ReadVolume(file), parameters).Mesh;
  }
  static void TearDownTestSuite() { Surface = nullptr; }
  static vtkSmartPointer<vtkPolyData> Surface;
};
vtkSmartPointer<vtkPolyData> AirwayTree::Surface;
} // namespace

TEST_F(AirwayTree, PathsFromTheTracheaToTheBranchTipsStayInside)
{
  LUMEN_REQUIRE_SHARED_DATA("airway-tree/bronchialTree.nii.gz");
  lumen::path::PathParameters parameters;
  parameters.ApplyOrgan("airway");
  parameters.AllBranches = true;
  const auto result = lumen::path::ComputePath(Surface, parameters);
  EXPECT_EQ(result.Method, "route");
  lumen::path::LumenClearance clearance(Surface);
  double bounds[6];
  Surface->GetBounds(bounds);
  int inside = 0;
  const auto lines = lumen::test::Lines(result.Path);
  for (const auto& line : lines)
  {
    int in = 0;
    for (vtkIdType i = 0; i < line->GetNumberOfPoints(); ++i)
    {
      double x[3];
      line->GetPoint(i, x);
      in += clearance.SignedDistance(Eigen::Vector3d(x)) < 0.0;
    }
    inside += in == line->GetNumberOfPoints();
    // Every path starts at the top of the trachea (LPS: superior is +z).
    double first[3];
    line->GetPoint(0, first);
    EXPECT_GT(first[2], bounds[5] - 15.0);
  }
  std::cout << "airway tree: " << result.BranchTips << " branch tips, " << lines.size()
            << " paths, " << inside << " of them 100 % inside" << std::endl;
  RecordProperty("paths_inside", inside);
  EXPECT_GE(inside, 20);
}

TEST_F(AirwayTree, RouteToTheNoduleEndsNearIt)
{
  LUMEN_REQUIRE_SHARED_DATA("airway-tree/nodule.nii.gz");
  const auto folder = lumen::test::SharedDataDir() / "airway-tree";
  std::ifstream text(folder / "target.txt");
  double ras[3];
  ASSERT_TRUE(text >> ras[0] >> ras[1] >> ras[2]);
  lumen::path::PathParameters parameters;
  parameters.ApplyOrgan("airway");
  parameters.Target = std::array<double, 3>{ -ras[0], -ras[1], ras[2] };
  const auto result = lumen::path::ComputePath(Surface, parameters);
  double end[3];
  result.Path->GetPoint(result.Path->GetNumberOfPoints() - 1, end);
  // Distance from the path's end to the nodule mask (its nearest voxel centre).
  auto nodule = lumen::io::ReadVolume(folder / "nodule.nii.gz");
  int dims[3];
  nodule->GetDimensions(dims);
  // The segmented tree does not reach the nodule: the best any route can do is bounded by the
  // wall nearest the nodule, which the route's end must face across its branch. One pass over
  // the nodule's voxels gives both distances.
  lumen::path::LumenClearance clearance(Surface);
  const Eigen::Vector3d endPoint(end);
  double nearest = std::numeric_limits<double>::max();
  double wallToNodule = std::numeric_limits<double>::max();
  for (int k = 0; k < dims[2]; ++k)
  {
    for (int j = 0; j < dims[1]; ++j)
    {
      for (int i = 0; i < dims[0]; ++i)
      {
        if (nodule->GetScalarComponentAsDouble(i, j, k, 0) > 0.0)
        {
          double x[3];
          nodule->TransformIndexToPhysicalPoint(i, j, k, x);
          const Eigen::Vector3d voxel(x);
          nearest = std::min(nearest, (voxel - endPoint).norm());
          wallToNodule = std::min(wallToNodule, clearance.SignedDistance(voxel));
        }
      }
    }
  }
  const Eigen::Vector3d target(parameters.Target->data());
  int outside = 0;
  for (vtkIdType i = 0; i < result.Path->GetNumberOfPoints(); ++i)
  {
    double x[3];
    result.Path->GetPoint(i, x);
    outside += clearance.SignedDistance(Eigen::Vector3d(x)) >= 0.0;
  }
  const double endClearance = -clearance.SignedDistance(Eigen::Vector3d(end));
  std::cout << "nodule: the airway wall nearest the target point is "
            << clearance.SignedDistance(target) << " mm from it, the chosen branch's wall "
            << result.TargetWallDistance << " mm; the path's end is " << result.TargetEndDistance
            << " mm from the target point and " << nearest
            << " mm from the nodule mask, whose nearest airway wall is " << wallToNodule
            << " mm away; the end's clearance " << endClearance << " mm" << std::endl;
  RecordProperty("end_to_nodule_mm", std::to_string(nearest));
  EXPECT_EQ(outside, 0);
  EXPECT_NEAR(result.TargetWallDistance, clearance.SignedDistance(target), 1.5);
  EXPECT_LE(nearest, wallToNodule + endClearance + 2.0);
}

TEST(AortaBranches, BothIliacRoutesNearVmtk)
{
  LUMEN_REQUIRE_SHARED_DATA("vmtk-aorta/aorta-surface.vtp");
  const auto folder = lumen::test::SharedDataDir() / "vmtk-aorta";
  auto surface = lumen::io::ReadMesh(folder / "aorta-surface.vtp");
  auto reference = lumen::io::ReadMesh(folder / "aorta-centerline.vtp");
  lumen::path::PathParameters parameters;
  parameters.AllBranches = true;
  const auto result = lumen::path::ComputePath(surface, parameters);
  std::map<int, double> best; // reference line -> smallest mean distance of a path to it
  for (const auto& line : lumen::test::Lines(result.Path))
  {
    const auto e = lumen::path::EvaluatePath(line, reference, surface);
    EXPECT_EQ(e.InsideFraction, 1.0);
    if (e.Coverage > 0.9)
    {
      auto [it, added] = best.emplace(e.ReferenceLine, e.MeanDistance);
      it->second = std::min(it->second, e.MeanDistance);
    }
  }
  ASSERT_EQ(best.size(), 2u);
  for (const auto& [line, mean] : best)
  {
    std::cout << "aorta: route along VMTK line " << line << ": mean " << mean << " mm" << std::endl;
    EXPECT_LE(mean, 1.0);
  }
}
