// The path stage's exact output (centroids and spline: points, lines, every point-data array and
// the refinement report) on the tubes of TestBSplinePath.cxx, as digests recorded from the code as
// it is. A restructuring of the filters (the refinement moved out of the spline filter, the
// cancel checks in the march) must keep them bit for bit.
#include "lumenDigest.h"
#include "lumenPath.h"
#include "lumenTubeMesh.h"

#include <gtest/gtest.h>

#include <vtkPolyData.h>

#include <cmath>
#include <iostream>

using lumen::test::MakeTube;

namespace
{
void ExpectPathDigest(vtkPolyData* surface, const lumen::path::PathParameters& parameters,
  std::uint64_t centroids, std::uint64_t path)
{
  const lumen::path::PathResult result = lumen::path::ComputePath(surface, parameters);
  lumen::test::Fnv1a c;
  lumen::test::AddPolyData(c, result.Centroids);
  lumen::test::Fnv1a p;
  lumen::test::AddPolyData(p, result.Path);
  p.AddString(result.Report);
  std::cout << "digest: centroids " << lumen::test::Hex(c.Get()) << " path "
            << lumen::test::Hex(p.Get()) << " (" << result.Path->GetNumberOfPoints() << " samples; "
            << result.Report << ")" << std::endl;
  EXPECT_EQ(lumen::test::Hex(c.Get()), lumen::test::Hex(centroids));
  EXPECT_EQ(lumen::test::Hex(p.Get()), lumen::test::Hex(path));
}

/// The L-shaped tube with a tight bend of RefinementFixesACutCornerAndReportsIt.
vtkSmartPointer<vtkPolyData> LTube()
{
  return MakeTube(lumen::test::LBend(), 0.0, 3.0, 700, 40, 5.0);
}
} // namespace

TEST(PathDigest, StraightCylinder)
{
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 120 }), 0, 1, 121, 48, 9);
  lumen::path::PathParameters parameters;
  parameters.Start = { 0.5, -0.3, 3 };
  parameters.End = { -0.2, 0.4, 117 };
  ExpectPathDigest(tube, parameters, 0x75dd47ddbf6c5ac4ULL, 0x56cd26c9c3fc5130ULL);
}

TEST(PathDigest, HelixTube)
{
  auto helix = lumen::test::Helix(25.0, 6.0);
  auto tube = MakeTube(helix, 0.0, 4 * M_PI, 800, 40, 5.0);
  lumen::path::PathParameters parameters;
  parameters.Start = { helix(0.1).x(), helix(0.1).y(), helix(0.1).z() };
  parameters.End = { helix(4 * M_PI - 0.1).x(), helix(4 * M_PI - 0.1).y(),
    helix(4 * M_PI - 0.1).z() };
  parameters.PlaneSpacing = 1.5;
  // Since routes through branching lumens: the route graph of this helix finds a second tip, so
  // its planes follow the route (213 centroids, clearance 1 x the radius everywhere) instead of
  // the march (215 centroids, 0.999 x).
  ExpectPathDigest(tube, parameters, 0xcfdbfd1cc46008e9ULL, 0xf33645a1d583f80eULL);
}

TEST(PathDigest, RefinedCornerOfAnLTube)
{
  lumen::path::PathParameters parameters;
  parameters.Start = { 0, 0, 85 };
  parameters.End = { 85, 0, 0 };
  parameters.NumberOfControlPoints = 5;
  ExpectPathDigest(LTube(), parameters, 0xe8967e5a39a6b577ULL, 0x7caa4567dce00a30ULL);
}

TEST(PathDigest, UnrefinedCornerOfAnLTubeWrittenOutside)
{
  lumen::path::PathParameters parameters;
  parameters.Start = { 0, 0, 85 };
  parameters.End = { 85, 0, 0 };
  parameters.NumberOfControlPoints = 5;
  parameters.MaximumRefinements = 0;
  parameters.AllowOutside = true;
  ExpectPathDigest(LTube(), parameters, 0xe8967e5a39a6b577ULL, 0xa7beb92f533bfea3ULL);
}

TEST(PathDigest, AutomaticEndsOfAStraightCylinder)
{
  // No start or end point: the march starts from the surface's farthest vertices.
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 120 }), 0, 1, 121, 48, 9);
  lumen::path::PathParameters parameters;
  ExpectPathDigest(tube, parameters, 0xe37a0a10e20d328eULL, 0xdebae9800d396559ULL);
}
