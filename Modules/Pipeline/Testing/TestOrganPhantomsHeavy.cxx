// The airway phantom's segmentation with the airway preset against the truth mask (minutes).
#include "lumenOrganPhantomTesting.h"
#include "lumenPipeline.h"

#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>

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

namespace
{
/// The point `fraction` along the named part of the colon phantom's true centreline.
Eigen::Vector3d ColonPoint(const lumen::pipeline::RunResult& result, int segment, double fraction)
{
  const auto& part = result.Truth->Seeds["segments"][segment];
  const double at = part["begin"].get<double>() +
    fraction * (part["end"].get<double>() - part["begin"].get<double>());
  vtkPolyData* line = result.Truth->Centerline;
  vtkDataArray* arc = line->GetPointData()->GetArray("ArcLength");
  vtkIdType nearest = 0;
  for (vtkIdType i = 0; i < line->GetNumberOfPoints(); ++i)
  {
    if (std::abs(arc->GetTuple1(i) - at) < std::abs(arc->GetTuple1(nearest) - at))
    {
      nearest = i;
    }
  }
  double c[3];
  line->GetPoint(nearest, c);
  return Eigen::Vector3d(c);
}

/// `lumen run phantom --organ colon --collapsed --no-texture`.
lumen::pipeline::RunParameters CollapsedColonRun()
{
  lumen::pipeline::RunParameters parameters;
  parameters.Phantom.Organ = "colon";
  parameters.Phantom.Collapsed = true;
  parameters.Texture.Enabled = false;
  lumen::pipeline::ApplyOrgan(parameters, "colon");
  return parameters;
}
} // namespace

TEST(OrganPhantomSegmentationHeavy, CollapsedColonRunJoinsItsPiecesAndTheWalkThroughStaysInside)
{
  // The colon preset's front does not cross the sigmoid's collapsed stretch (a 3 mm channel of
  // 2.5 mm voxels) and crosses the descending colon's as a channel a voxel or two thick; the
  // joining of the pieces the seeds lie in (join_gap_mm 20) runs a second front across both.
  lumen::pipeline::RunParameters parameters = CollapsedColonRun();
  auto result = lumen::pipeline::LoadSource(parameters);
  lumen::pipeline::RunStages(parameters, result);
  const auto& joins = result.Segmentation.Statistics.Joins;
  std::cout << "collapsed colon run: " << result.Segmentation.Statistics.ToJson()["joins"].dump()
            << ", " << result.Evaluation.dump() << std::endl;
  ASSERT_EQ(joins.size(), 2u);
  // Each join lies at its stretch: 40 % along the sigmoid colon and 25 mm into the descending
  // colon (measured 4.4 and 1.5 mm from their centres on the axis).
  const auto& descending = result.Truth->Seeds["segments"][2];
  const double into = 25.0 / (descending["end"].get<double>() - descending["begin"].get<double>());
  const double sigmoidOff =
    (Eigen::Vector3d(joins[0].Point.data()) - ColonPoint(result, 1, 0.4)).norm();
  const double descendingOff =
    (Eigen::Vector3d(joins[1].Point.data()) - ColonPoint(result, 2, into)).norm();
  std::cout << "joins " << sigmoidOff << " and " << descendingOff
            << " mm from the stretches' centres" << std::endl;
  EXPECT_LE(sigmoidOff, 6.0);
  EXPECT_LE(descendingOff, 6.0);
  // Measured: Dice 0.957; the walk-through mean 0.35 mm and max 1.09 mm from the true
  // centreline, all of it inside the lumen.
  const auto& segmentation = result.Evaluation["segmentation"];
  const auto& path = result.Evaluation["path"];
  EXPECT_GE(segmentation["dice"].get<double>(), 0.957 - 0.01);
  EXPECT_LE(path["mean_distance"].get<double>(), 0.35 * 1.25);
  EXPECT_LE(path["max_distance"].get<double>(), 1.09 * 1.25);
  EXPECT_EQ(path["inside_fraction"].get<double>(), 1.0);
  EXPECT_GE(path["coverage"].get<double>(), 0.99);
}

TEST(OrganPhantomSegmentationHeavy, CollapsedColonRunWithoutJoiningNamesTheStretchThatCutsItInTwo)
{
  // With the joining off, the mask is in two pieces, the surface keeps the start's, and the path
  // must say so and where, not that the cecum's end point is outside the lumen.
  lumen::pipeline::RunParameters parameters = CollapsedColonRun();
  parameters.Segmentation.JoinGapMm = 0.0;
  auto result = lumen::pipeline::LoadSource(parameters);
  lumen::pipeline::RunSegmentationStage(parameters, result);
  lumen::pipeline::RunSurfaceStage(parameters, result);
  std::string message;
  try
  {
    lumen::pipeline::RunPathStage(parameters, result);
  }
  catch (const lumen::Error& error)
  {
    message = error.what();
  }
  std::cout << "collapsed colon run: " << message << std::endl;
  ASSERT_NE(message.find("the segmented lumen is in 2 pieces"), std::string::npos) << message;
  EXPECT_NE(message.find("--seed"), std::string::npos) << message;
  double x = 0.0, y = 0.0, z = 0.0;
  const size_t near = message.find("near (");
  ASSERT_NE(near, std::string::npos) << message;
  ASSERT_EQ(std::sscanf(message.c_str() + near, "near (%lf, %lf, %lf)", &x, &y, &z), 3);
  // The sigmoid's collapsed stretch is centred 40 % along the sigmoid colon.
  const double distance = (Eigen::Vector3d(x, y, z) - ColonPoint(result, 1, 0.4)).norm();
  std::cout << "named point " << distance << " mm from the stretch's centre" << std::endl;
  // Measured: 4.4 mm (the pieces' nearest voxels, 13.5 mm apart, are 8 mm apart along the axis).
  EXPECT_LE(distance, 6.0);
}
