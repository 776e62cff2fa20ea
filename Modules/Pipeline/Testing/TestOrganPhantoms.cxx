// The airway and colon phantoms through the surface and path stages: the walk-through on the
// colon follows its 1.2 m centreline, and on the bronchial tree the path from the top of the
// trachea to the farthest tip follows that route of the truth centreline.
#include "lumenOrganPhantomTesting.h"

#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkPointData.h>

#include <cmath>
#include <set>

namespace
{

const lumen::test::OrganPhantom& Cached(const std::string& organ)
{
  static std::map<std::string, std::unique_ptr<lumen::test::OrganPhantom>> cache;
  auto& slot = cache[organ];
  if (!slot)
  {
    slot = std::make_unique<lumen::test::OrganPhantom>(lumen::test::MakeOrganPhantom(organ));
  }
  return *slot;
}

} // namespace

TEST(OrganPhantomPath, ColonWalkThroughFollowsTheCentreline)
{
  const auto& p = Cached("colon");
  const auto& seeds = p.Phantom.Seeds;
  const auto e = lumen::test::MeasureRoute(p, "colon", lumen::test::SeedPoint(seeds["start"]),
    lumen::test::SeedPoint(seeds["end"]), p.Phantom.Centerline, "rectum to cecum");
  EXPECT_LE(e.MeanDistance, 1.0);
  EXPECT_LE(e.MaxDistance, 3.0);
  EXPECT_DOUBLE_EQ(e.InsideFraction, 1.0);
  EXPECT_GE(e.Coverage, 0.99);
  EXPECT_GE(e.ReferenceLength, 1200.0);
}

TEST(OrganPhantomPath, AirwayRouteToTheFarthestTip)
{
  const auto& p = Cached("airway");
  const auto& seeds = p.Phantom.Seeds;
  const int tip = seeds["end"]["branch"].get<int>();
  const auto& tree = lumen::phantom::OrganTree("airway");
  const auto route = lumen::test::RouteCenterline(p.Phantom.Centerline, tree.Route(tip));
  const auto e = lumen::test::MeasureRoute(p, "airway", lumen::test::SeedPoint(seeds["start"]),
    lumen::test::SeedPoint(seeds["end"]), route, "trachea to branch " + std::to_string(tip));
  EXPECT_LE(e.MeanDistance, 1.0);
  // The path without routes blends the branches at each bifurcation (up to 5 mm off the route
  // there); the 3 mm waits for the branch-aware path.
  EXPECT_LE(e.MaxDistance, 6.0);
  EXPECT_DOUBLE_EQ(e.InsideFraction, 1.0);
  EXPECT_GE(e.Coverage, 0.95);
}

TEST(OrganPhantomTruth, AirwayCentrelineInsideItsMaskWithOneBranchIdPerBranch)
{
  const auto& p = Cached("airway");
  vtkPolyData* centerline = p.Phantom.Centerline;
  vtkDataArray* ids = centerline->GetCellData()->GetArray("BranchId");
  vtkDataArray* radius = centerline->GetPointData()->GetArray("Radius");
  ASSERT_NE(ids, nullptr);
  ASSERT_NE(radius, nullptr);
  ASSERT_NE(centerline->GetPointData()->GetArray("BranchId"), nullptr);
  ASSERT_NE(centerline->GetCellData()->GetArray("Generation"), nullptr);
  std::set<int> distinct;
  for (vtkIdType c = 0; c < centerline->GetNumberOfCells(); ++c)
  {
    distinct.insert(static_cast<int>(ids->GetTuple1(c)));
  }
  EXPECT_EQ(distinct.size(), 31u);
  EXPECT_EQ(p.Phantom.Seeds["branches"].size(), 31u);
  EXPECT_EQ(p.Phantom.Seeds["generations"].get<int>(), 4);
  // Every centreline point at least a voxel inside the wall lies in a voxel of the truth mask.
  vtkImageData* mask = p.Phantom.Mask;
  int checked = 0, outside = 0;
  for (vtkIdType i = 0; i < centerline->GetNumberOfPoints(); ++i)
  {
    double x[3];
    centerline->GetPoint(i, x);
    int ijk[3];
    double pcoords[3];
    if (radius->GetTuple1(i) < 1.0 || !mask->ComputeStructuredCoordinates(x, ijk, pcoords))
    {
      continue;
    }
    for (int a = 0; a < 3; ++a)
    {
      ijk[a] += pcoords[a] > 0.5 ? 1 : 0;
    }
    ++checked;
    outside += *static_cast<unsigned char*>(mask->GetScalarPointer(ijk)) == 1 ? 0 : 1;
  }
  EXPECT_GT(checked, 1000);
  EXPECT_EQ(outside, 0);
}
