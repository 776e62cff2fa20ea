// The airway and colon phantoms through the surface and path stages: the walk-through on the
// colon follows its 1.2 m centreline; on the bronchial tree the branch-aware path from the top of
// the trachea to every branch tip follows that tip's route of the truth centreline, and a route
// to a point outside one branch's wall ends in that branch, facing the point.
#include "lumenOrganPhantomTesting.h"
#include "lumenPipeline.h"

#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkPointData.h>

#include <Eigen/Geometry>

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
  // Measured: mean 0.33 mm, max 1.08 mm along the distance map's route (the adaptive march: 0.47
  // and 1.21 mm); the bounds are 1 and 3 mm.
  EXPECT_LE(e.MeanDistance, 1.25 * 0.33);
  EXPECT_LE(e.MaxDistance, 1.25 * 1.08);
  EXPECT_DOUBLE_EQ(e.InsideFraction, 1.0);
  EXPECT_GE(e.Coverage, 0.99);
  EXPECT_GE(e.ReferenceLength, 1200.0);
}

TEST(OrganPhantomPath, CollapsedColonWalkThroughStaysInsideItsNarrowChannels)
{
  // Two 20 mm stretches (sigmoid, descending colon) narrowed to a 3 mm gas channel: the truth
  // mask's surface keeps them open, so the walk-through must pass them inside the lumen.
  const lumen::test::OrganPhantom p = lumen::test::MakeOrganPhantom("colon", true);
  const auto& seeds = p.Phantom.Seeds;
  lumen::path::PathEvaluation e;
  try
  {
    e = lumen::test::MeasureRoute(p, "colon", lumen::test::SeedPoint(seeds["start"]),
      lumen::test::SeedPoint(seeds["end"]), p.Phantom.Centerline, "collapsed, rectum to cecum");
  }
  catch (const lumen::Error& error)
  {
    FAIL() << error.what();
  }
  // Measured: mean 0.35 mm, max 1.08 mm (in the ascending colon), 100 % inside, 100 % of the
  // length, 1.07 mm least clearance to the wall; the bounds are 1.25 times the distances. The
  // adaptive march gave max 3.34 mm at the entry of the descending colon's collapsed stretch,
  // where the wide lumen ends in a dome (its last balls hold the ramp's) and the march's tilted
  // planes put the centroids up to 4.5 mm off the axis; the colon preset's planes follow the
  // distance map's route instead.
  EXPECT_LE(e.MeanDistance, 1.25 * 0.35);
  EXPECT_LE(e.MaxDistance, 1.25 * 1.08);
  EXPECT_DOUBLE_EQ(e.InsideFraction, 1.0);
  EXPECT_GE(e.Coverage, 0.99);
  EXPECT_GT(e.MinimumClearance, 0.0);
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
  EXPECT_LE(e.MaxDistance, 3.0);
  EXPECT_DOUBLE_EQ(e.InsideFraction, 1.0);
  EXPECT_GE(e.Coverage, 0.95);
}

TEST(OrganPhantomPath, AirwayRoutesToEveryBranchTip)
{
  const auto& p = Cached("airway");
  const auto& tree = lumen::phantom::OrganTree("airway");
  lumen::path::PathParameters parameters;
  parameters.ApplyOrgan("airway");
  parameters.Start = lumen::test::SeedPoint(p.Phantom.Seeds["start"]);
  parameters.AllBranches = true;
  const auto result = lumen::path::ComputePath(p.Surface, parameters);
  EXPECT_EQ(result.Method, "route");
  const auto lines = lumen::test::Lines(result.Path);
  const lumen::path::LumenClearance clearance(p.Surface);
  const auto leaves = tree.Leaves();
  ASSERT_EQ(leaves.size(), 16u);
  for (const int leaf : leaves)
  {
    // The path whose end lies nearest the leaf's last node, which must be within its radius.
    const auto& tip = tree.Branches[static_cast<size_t>(leaf)].Nodes.back();
    double nearest = 1e9;
    vtkPolyData* line = nullptr;
    for (const auto& l : lines)
    {
      double end[3];
      l->GetPoint(l->GetNumberOfPoints() - 1, end);
      const double d = (lumen::test::TreePoint(end) - tip.Point).norm();
      if (d < nearest)
      {
        nearest = d;
        line = l;
      }
    }
    ASSERT_NE(line, nullptr);
    EXPECT_LE(nearest, tip.Radius) << "branch " << leaf;
    const auto route = lumen::test::RouteCenterline(p.Phantom.Centerline, tree.Route(leaf));
    const auto e = lumen::path::EvaluatePath(line, route, clearance);
    std::cout << "airway trachea to branch " << leaf << ": end " << nearest << " mm from the tip, "
              << e.ToJson().dump() << std::endl;
    EXPECT_LE(e.MeanDistance, 1.0) << "branch " << leaf;
    EXPECT_LE(e.MaxDistance, 3.0) << "branch " << leaf;
    EXPECT_DOUBLE_EQ(e.InsideFraction, 1.0) << "branch " << leaf;
    EXPECT_EQ(lumen::test::OutsideAnalyticLumen(line, tree), 0) << "branch " << leaf;
  }
}

TEST(OrganPhantomPath, AirwayRouteToATargetEndsInItsBranchFacingIt)
{
  const auto& p = Cached("airway");
  const auto& tree = lumen::phantom::OrganTree("airway");
  // A point 5 mm outside the lumen beside the middle of a fourth-generation branch, on the side
  // where every other branch is farthest.
  const auto leaves = tree.Leaves();
  const int branch = leaves[leaves.size() / 2];
  const auto& nodes = tree.Branches[static_cast<size_t>(branch)].Nodes;
  const auto& middle = nodes[nodes.size() / 2];
  const Eigen::Vector3d axis = (nodes.back().Point - nodes.front().Point).normalized();
  const Eigen::Vector3d u = axis.unitOrthogonal();
  const Eigen::Vector3d v = axis.cross(u);
  Eigen::Vector3d target = middle.Point;
  double bestMargin = -1e9;
  for (int k = 0; k < 16; ++k)
  {
    const double angle = 2.0 * M_PI * k / 16;
    const Eigen::Vector3d x =
      middle.Point + (middle.Radius + 5.0) * (std::cos(angle) * u + std::sin(angle) * v);
    double others = 1e9;
    for (size_t b = 0; b < tree.Branches.size(); ++b)
    {
      for (size_t n = 0; b != static_cast<size_t>(branch) && n + 1 < tree.Branches[b].Nodes.size();
           ++n)
      {
        others =
          std::min(others, tree.Evaluate(x, static_cast<int>(b), static_cast<int>(n)).Distance);
      }
    }
    if (others - 5.0 > bestMargin)
    {
      bestMargin = others - 5.0;
      target = x;
    }
  }
  ASSERT_GT(bestMargin, 3.0);
  const auto truth = tree.Evaluate(target);
  ASSERT_EQ(truth.Branch, branch);
  const Eigen::Vector3d centre(lumen::phantom::FieldOfViewCentre[0],
    lumen::phantom::FieldOfViewCentre[1], lumen::phantom::FieldOfViewCentre[2]);
  lumen::path::PathParameters parameters;
  parameters.ApplyOrgan("airway");
  parameters.Start = lumen::test::SeedPoint(p.Phantom.Seeds["start"]);
  const Eigen::Vector3d inVolume = target + centre;
  parameters.Target = std::array<double, 3>{ inVolume.x(), inVolume.y(), inVolume.z() };
  const auto result = lumen::path::ComputePath(p.Surface, parameters);
  double end[3];
  result.Path->GetPoint(result.Path->GetNumberOfPoints() - 1, end);
  const auto atEnd = tree.Evaluate(lumen::test::TreePoint(end));
  std::cout << "airway target beside branch " << branch << " (" << truth.Distance
            << " mm outside its wall): wall distance reported " << result.TargetWallDistance
            << " mm, end distance " << result.TargetEndDistance << " mm; the end is in branch "
            << atEnd.Branch << " at arc " << atEnd.S << " mm (the target's foot: " << truth.S
            << " mm)" << std::endl;
  EXPECT_EQ(atEnd.Branch, branch);
  EXPECT_LT(atEnd.Distance, 0.0);
  // Facing it: seen from the end the target lies across the branch, within 20 degrees of the
  // perpendicular to its axis, and the end within a radius of the target's foot.
  const Eigen::Vector3d toTarget = (target - lumen::test::TreePoint(end)).normalized();
  EXPECT_LE(std::abs(toTarget.dot(axis)), std::sin(20.0 * M_PI / 180.0));
  EXPECT_NEAR(atEnd.S, truth.S, middle.Radius);
  EXPECT_NEAR(result.TargetWallDistance, truth.Distance, 1.0);
  EXPECT_NEAR(result.TargetEndDistance, (lumen::test::TreePoint(end) - target).norm(), 1e-9);
  EXPECT_NEAR(result.TargetEndDistance, truth.Distance + middle.Radius, 1.5);
  EXPECT_EQ(lumen::test::OutsideAnalyticLumen(result.Path, tree), 0);
}

TEST(OrganPhantomPath, AirwayRunStartsAtTheOpenEndNearestTheFirstSeed)
{
  const auto& p = Cached("airway");
  const auto& tree = lumen::phantom::OrganTree("airway");
  const Eigen::Vector3d centre(lumen::phantom::FieldOfViewCentre[0],
    lumen::phantom::FieldOfViewCentre[1], lumen::phantom::FieldOfViewCentre[2]);
  // The first seed in the middle of a fourth-generation branch: the nearest open end along the
  // lumen is that branch's tip.
  const int branch = tree.Leaves()[3];
  const auto& nodes = tree.Branches[static_cast<size_t>(branch)].Nodes;
  const Eigen::Vector3d seed = nodes[nodes.size() / 2].Point + centre;
  const auto firstPoint = [&](const std::vector<lumen::segmentation::Seed>& seeds)
  {
    lumen::pipeline::RunParameters parameters;
    lumen::pipeline::ApplyOrgan(parameters, "airway");
    parameters.Segmentation.Seeds = seeds;
    lumen::pipeline::RunResult result;
    result.Surface.Mesh = p.Surface;
    lumen::pipeline::RunPathStage(parameters, result);
    EXPECT_EQ(result.Path.Method, "route");
    EXPECT_EQ(parameters.Path.Seed.has_value(), !seeds.empty());
    double x[3];
    result.Path.Path->GetPoint(0, x);
    return lumen::test::TreePoint(x);
  };
  lumen::segmentation::Seed first;
  first.Point = { seed.x(), seed.y(), seed.z() };
  const Eigen::Vector3d fromSeed = firstPoint({ first });
  const double toTip = (fromSeed - nodes.back().Point).norm();
  std::cout << "airway run, first seed in branch " << branch << ": the path starts " << toTip
            << " mm from that branch's tip" << std::endl;
  EXPECT_LE(toTip, nodes.back().Radius);
  // Without seeds: the top of the trachea, the tip of the widest branch.
  const auto& trachea = tree.Branches.front().Nodes.front();
  const Eigen::Vector3d fromTop = firstPoint({});
  EXPECT_LE((fromTop - trachea.Point).norm(), trachea.Radius);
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
