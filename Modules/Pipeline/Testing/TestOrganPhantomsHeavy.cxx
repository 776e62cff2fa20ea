// The airway phantom's segmentation with the airway preset against the truth mask (minutes).
#include "lumenOrganPhantomTesting.h"
#include "lumenPipeline.h"

#include <gtest/gtest.h>

TEST(OrganPhantomSegmentationHeavy, AirwayPresetSegmentsTheTreeWithoutLeaking)
{
  lumen::pipeline::RunParameters parameters;
  parameters.Phantom.Organ = "airway";
  lumen::pipeline::ApplyOrgan(parameters, "airway");
  auto result = lumen::pipeline::LoadSource(parameters);
  lumen::pipeline::RunSegmentationStage(parameters, result);
  const auto& statistics = result.Segmentation.Statistics;
  EXPECT_FALSE(statistics.LeakFound);
  const auto masks =
    lumen::segmentation::CompareMasks(result.Segmentation.Mask, result.Truth->Mask);
  std::cout << "airway phantom, --organ airway: " << masks.ToJson().dump() << ", "
            << statistics.Iterations << " iterations" << std::endl;
  // No voxel of parenchyma: the mask stays within the truth lumen (plus partial volume).
  EXPECT_LT(masks.VolumeMl, masks.TruthVolumeMl);
  // Measured 0.966 on the small phantom (1 mm voxels; 71.4 mL of 75.9 mL). The band ends at
  // -930 HU, which with the 0.7 mm pre-smoothing leaves the converged front 0.6 to 0.9 mm inside
  // the wall; the partial-volume step then puts the edge at the value half-way between air and
  // the wall next to it. With the preset's curvature at 0.5 the front stalled half-way along the
  // eight thinnest fourth-generation branches (3.1 to 3.55 mm radius; Dice 0.946). What is left:
  // the distal third of the thinnest branch, and a shell of 0.1 to 0.3 mm on the walls thinner
  // than a voxel (1/6 of the radius), whose peak is below +40 HU, so that the half-way value
  // there lies on the air's side of the true edge.
  EXPECT_NEAR(masks.Dice, 0.966, 0.01);
}
