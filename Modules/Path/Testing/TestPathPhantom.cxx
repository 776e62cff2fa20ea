// The walk-through on the small phantom (the surface of its truth mask): the adaptive path from
// the esophagus to the duodenum stays inside and follows the truth centreline; the report's axis
// planes leave the lumen in the stomach, where one plane cuts it two or three times.
#include "lumenCentroids.h"
#include "lumenDigest.h"
#include "lumenPathMesh.h"
#include "lumenPhantomPath.h"
#include "lumenSlicing.h"
#include "lumenTestSupport.h"

#include <iostream>

namespace
{
const lumen::test::PhantomSurface& Small()
{
  static const lumen::test::PhantomSurface p = lumen::test::MakePhantomSurface("small");
  return p;
}
} // namespace

TEST(PathPhantom, SmallAdaptivePathStaysInsideAndFollowsTheTruth)
{
  const auto e = lumen::test::MeasurePhantomPath(Small(), "adaptive", 5.0);
  EXPECT_EQ(e.InsideFraction, 1.0);
  EXPECT_EQ(e.AnalyticInsideFraction, 1.0); // the phantom's exact lumen
  EXPECT_LT(e.MeanDistance, 1.0);
  EXPECT_LE(e.MaxDistance, 4.0);
  EXPECT_GT(e.Coverage, 0.95);
}

TEST(PathPhantom, SmallAdaptivePathAtTwoMillimetrePlanesDoesNotDrift)
{
  // Planes near the triangle size: the march once drifted out in the funnel into the pylorus,
  // where a plane tilted by the lagging direction grazed the wall.
  const auto e = lumen::test::MeasurePhantomPath(Small(), "adaptive", 2.0);
  EXPECT_EQ(e.InsideFraction, 1.0);
  EXPECT_EQ(e.AnalyticInsideFraction, 1.0); // the phantom's exact lumen
  EXPECT_LT(e.MeanDistance, 1.0);
  EXPECT_LE(e.MaxDistance, 4.0);
  EXPECT_GT(e.Coverage, 0.95);
}

TEST(PathPhantom, SmallAxisPlanesLeaveTheLumenInTheStomach)
{
  const auto e = lumen::test::MeasurePhantomPath(Small(), "axis", 5.0, true);
  EXPECT_LT(e.InsideFraction, 0.9);
  EXPECT_LT(e.AnalyticInsideFraction, 0.9);
  EXPECT_GT(e.MeanDistance, 5.0);
  // The spline through them, refined as far as it helps, is the report's path: written (with
  // AllowOutside) and outside in the stomach too.
  const auto path = lumen::test::MeasurePhantomPath(Small(), "axis", 5.0);
  EXPECT_GT(path.Samples, 400);
  EXPECT_LT(path.InsideFraction, 0.9);
  EXPECT_GT(path.MeanDistance, 5.0);
}

TEST(PathPhantom, TracedAndCutMarchesGiveTheSameCentroids)
{
  // Each plane's contour traced from the last one through edge neighbours, or cut through the
  // box hierarchy: the same loops, so the same centroids, through the stomach and the junctions.
  std::vector<double> points;
  std::vector<std::array<int, 3>> triangles;
  size_t degenerate = 0;
  size_t other = 0;
  lumen::path::ExtractTriangles(Small().Surface, points, triangles, degenerate, other);
  const lumen::path::MeshSliceIndex cutIndex(points, triangles);
  lumen::path::MeshSliceIndex tracedIndex(points, triangles);
  tracedIndex.BuildAdjacency();
  lumen::path::CentroidOptions options;
  options.Spacing = 5.0;
  options.Start = Eigen::Vector3d(Small().Start.data());
  options.End = Eigen::Vector3d(Small().End.data());
  Eigen::Vector3d direction;
  ASSERT_TRUE(lumen::path::InitialDirection(cutIndex, *options.Start, options.End, direction));
  lumen::path::CentroidReport cutReport;
  const auto cut =
    lumen::path::AdaptiveCentroids(cutIndex, *options.Start, direction, true, options, cutReport);
  lumen::path::CentroidReport report;
  const auto traced =
    lumen::path::AdaptiveCentroids(tracedIndex, *options.Start, direction, true, options, report);
  EXPECT_TRUE(report.ReachedEnd);
  EXPECT_EQ(cutReport.TracedPlanes, 0);
  EXPECT_GT(report.TracedPlanes, report.Planes / 2);
  std::cout << report.TracedPlanes << " of " << report.Planes << " planes traced, "
            << cutReport.Planes << " cut" << std::endl;
  ASSERT_EQ(traced.size(), cut.size());
  for (size_t i = 0; i < cut.size(); ++i)
  {
    EXPECT_LT((traced[i].Point - cut[i].Point).norm(), 1e-6) << i;
    EXPECT_NEAR(traced[i].Area, cut[i].Area, 1e-6 * cut[i].Area) << i;
  }
}

namespace
{
/// Digests of the centroids and of the path (with its refinement report) between the small
/// phantom's start and end, recorded from the code as it is (see TestPathDigest.cxx).
void ExpectPhantomPathDigest(const std::string& planes, std::uint64_t centroids, std::uint64_t path)
{
  lumen::path::PathParameters parameters;
  parameters.Start = Small().Start;
  parameters.End = Small().End;
  parameters.Planes = planes;
  parameters.AllowOutside = true;
  const lumen::path::PathResult result = lumen::path::ComputePath(Small().Surface, parameters);
  lumen::test::Fnv1a c;
  lumen::test::AddPolyData(c, result.Centroids);
  lumen::test::Fnv1a p;
  lumen::test::AddPolyData(p, result.Path);
  p.AddString(result.Report);
  std::cout << planes << " digest: centroids " << lumen::test::Hex(c.Get()) << " path "
            << lumen::test::Hex(p.Get()) << " (" << result.Report << ")" << std::endl;
  EXPECT_EQ(lumen::test::Hex(c.Get()), lumen::test::Hex(centroids));
  EXPECT_EQ(lumen::test::Hex(p.Get()), lumen::test::Hex(path));
}
} // namespace

TEST(PathPhantom, SmallAdaptivePathDigest)
{
  ExpectPhantomPathDigest("adaptive", 0xdfc4f957cc4ae496ULL, 0x98d751f5dbfaf54fULL);
}

TEST(PathPhantom, SmallAxisPathDigest)
{
  // The axis path leaves the lumen in the stomach: the refinement runs its rounds, raises
  // weights and keeps its best round.
  ExpectPhantomPathDigest("axis", 0xa97d769265a33a20ULL, 0xe2ba020484b48decULL);
}
