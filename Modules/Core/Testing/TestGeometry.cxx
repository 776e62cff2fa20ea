#include "lumenGeometry.h"

#include <gtest/gtest.h>

#include <cmath>

TEST(Geometry, IndexAndPhysicalRoundTripWithObliqueDirection)
{
  lumen::ImageGeometry g;
  g.Size = { 10, 20, 30 };
  g.Spacing = { 0.5, 0.8, 2.0 };
  g.Origin = { -100.0, 50.0, 7.5 };
  const double c = std::cos(0.3), s = std::sin(0.3);
  g.Direction = { c, -s, 0, s, c, 0, 0, 0, 1 };
  const Eigen::Vector3d index(3.0, 4.5, 10.0);
  const Eigen::Vector3d p = g.IndexToPhysical(index);
  // Column j of the direction matrix is the physical direction of index axis j.
  EXPECT_NEAR(p.x(), -100.0 + c * 1.5 - s * 3.6, 1e-12);
  EXPECT_NEAR(p.y(), 50.0 + s * 1.5 + c * 3.6, 1e-12);
  EXPECT_NEAR(p.z(), 27.5, 1e-12);
  EXPECT_TRUE(g.PhysicalToIndex(p).isApprox(index, 1e-12));
  EXPECT_TRUE(g.ContainsIndex(Eigen::Vector3d(-0.5, 0, 29.5)));
  EXPECT_FALSE(g.ContainsIndex(Eigen::Vector3d(0, 20.0, 0)));
  EXPECT_EQ(g.NumberOfVoxels(), 6000);
  EXPECT_TRUE(g.UserPointToPhysical({ 3.0, 4.5, 10.0 }, true).isApprox(p, 1e-12));
  EXPECT_TRUE(g.UserPointToPhysical({ 1.0, 2.0, 3.0 }, false).isApprox(Eigen::Vector3d(1, 2, 3)));
}
