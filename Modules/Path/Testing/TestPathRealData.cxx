// The path on real data: VMTK's aorta surface against VMTK's own centrelines (skips when the
// shared data is absent). The target: a mean distance <= 1.0 mm over the common span with
// every sample inside (the adaptive centroids reach about 0.82 mm).
#include "lumenMeshIO.h"
#include "lumenPath.h"
#include "lumenTestSupport.h"

#include <vtkPolyData.h>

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
  EXPECT_LE(e.MeanDistance, 1.0);
  EXPECT_LT(e.MaxDistance, 4.0);
}
