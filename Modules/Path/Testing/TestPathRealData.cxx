// The path on real data: VMTK's aorta surface against VMTK's own centrelines (skips when the
// shared data is absent, fails in CI). The README's figures: mean 0.65 mm, max 1.7 mm over the
// common span, every sample inside (LumenClearance, what the spline refinement enforces), held
// within a quarter.
#include "lumenMeshIO.h"
#include "lumenPath.h"
#include "lumenTestSupport.h"

#include <vtkMath.h>
#include <vtkPolyData.h>

#include <cmath>
#include <iostream>

TEST(PathRealData, AortaInletDownOneIliacStaysInsideAndNearVmtk)
{
  LUMEN_REQUIRE_SHARED_DATA("vmtk-aorta/aorta-surface.vtp");
  const auto folder = lumen::test::SharedDataDir() / "vmtk-aorta";
  auto surface = lumen::io::ReadMesh(folder / "aorta-surface.vtp");
  auto reference = lumen::io::ReadMesh(folder / "aorta-centerline.vtp");
  lumen::path::PathParameters parameters; // ends found automatically
  const auto result = lumen::path::ComputePath(surface, parameters);
  const auto e = lumen::path::EvaluatePath(result.Path, reference, surface);
  RecordProperty("mean_distance", std::to_string(e.MeanDistance));
  std::cout << "aorta: " << e.ToJson().dump() << std::endl;
  EXPECT_EQ(e.InsideFraction, 1.0);
  EXPECT_GT(e.MinimumClearance, 0.0);
  EXPECT_GT(e.Coverage, 0.95);
  EXPECT_LE(e.MeanDistance, 0.65 * 1.25);
  EXPECT_LE(e.MaxDistance, 1.7 * 1.25);
}

TEST(PathRealData, AortaSurfaceWrittenAsStlGivesTheSamePath)
{
  LUMEN_REQUIRE_SHARED_DATA("vmtk-aorta/aorta-surface.vtp");
  lumen::test::ScratchFolder scratch;
  auto surface = lumen::io::ReadMesh(lumen::test::SharedDataDir() / "vmtk-aorta/aorta-surface.vtp");
  lumen::io::WriteMesh(surface, scratch / "aorta.stl");
  auto stl = lumen::io::ReadMesh(scratch / "aorta.stl");
  lumen::path::PathParameters parameters;
  const auto a = lumen::path::ComputePath(surface, parameters);
  const auto b = lumen::path::ComputePath(stl, parameters);
  ASSERT_EQ(a.Path->GetNumberOfPoints(), b.Path->GetNumberOfPoints());
  double worst = 0.0;
  for (vtkIdType i = 0; i < a.Path->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    a.Path->GetPoint(i, p);
    b.Path->GetPoint(i, q);
    worst = std::max(worst, std::sqrt(vtkMath::Distance2BetweenPoints(p, q)));
  }
  std::cout << "aorta STL vs VTP path: largest difference " << worst << " mm" << std::endl;
  EXPECT_LE(worst, 1e-6);
}
