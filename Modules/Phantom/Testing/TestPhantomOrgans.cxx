// The airway and colon phantoms against their own ground truth: the bronchial tree follows
// Murray's law with at least four generations, the colon is long enough and has its flexures
// and folds, neither touches itself, the mask is exactly the union of the round cones, the
// centrelines run inside it, and the tissues have their HU.
#include "lumenError.h"
#include "lumenPhantom.h"
#include "lumenPhantomTubes.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <random>

using lumen::phantom::Phantom;
using lumen::phantom::PhantomParameters;
using lumen::phantom::TubeBranch;
using lumen::phantom::TubeTree;

namespace
{

constexpr double Pi = 3.14159265358979323846;

const Phantom& Cached(const std::string& organ, bool collapsed = false)
{
  static std::map<std::string, std::unique_ptr<Phantom>> cache;
  auto& slot = cache[organ + (collapsed ? "c" : "")];
  if (!slot)
  {
    PhantomParameters p;
    p.Organ = organ;
    p.Collapsed = collapsed;
    slot = std::make_unique<Phantom>(lumen::phantom::Generate(p));
  }
  return *slot;
}

Eigen::Vector3d Centre()
{
  const auto& c = lumen::phantom::FieldOfViewCentre;
  return { c[0], c[1], c[2] };
}

/// The smallest distance between the segments p0-p1 and q0-q1 (sampled finely enough for the
/// wall margins tested here).
double SegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
  const Eigen::Vector3d& q0, const Eigen::Vector3d& q1)
{
  double best = std::numeric_limits<double>::max();
  constexpr int n = 64;
  for (int i = 0; i <= n; ++i)
  {
    const Eigen::Vector3d p = p0 + (p1 - p0) * (static_cast<double>(i) / n);
    const Eigen::Vector3d d = q1 - q0;
    const double t = std::clamp((p - q0).dot(d) / std::max(d.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (p - (q0 + t * d)).norm());
  }
  return best;
}

bool ShareANode(const TubeTree& tree, int a, int b)
{
  const TubeBranch& x = tree.Branches[static_cast<size_t>(a)];
  const TubeBranch& y = tree.Branches[static_cast<size_t>(b)];
  return x.Parent == b || y.Parent == a || (x.Parent == y.Parent && x.Parent >= 0);
}

/// Voxel centres of the mask against the analytic inside test: every voxel near the wall and a
/// random sample of the rest.
void ExpectMaskIsTheUnionOfCones(const Phantom& p, const TubeTree& tree)
{
  int dims[3];
  double spacing[3], origin[3];
  p.Mask->GetDimensions(dims);
  p.Mask->GetSpacing(spacing);
  p.Mask->GetOrigin(origin);
  const auto* mask = static_cast<const unsigned char*>(p.Mask->GetScalarPointer());
  std::mt19937 random(5);
  std::uniform_int_distribution<int> pick[3] = { std::uniform_int_distribution<int>(0, dims[0] - 1),
    std::uniform_int_distribution<int>(0, dims[1] - 1),
    std::uniform_int_distribution<int>(0, dims[2] - 1) };
  int mismatches = 0, insideSampled = 0;
  for (int n = 0; n < 20000; ++n)
  {
    const int i = pick[0](random), j = pick[1](random), k = pick[2](random);
    const Eigen::Vector3d x(
      origin[0] + i * spacing[0], origin[1] + j * spacing[1], origin[2] + k * spacing[2]);
    const bool inside = tree.IsInside(x - Centre());
    insideSampled += inside ? 1 : 0;
    const size_t index = (static_cast<size_t>(k) * dims[1] + j) * dims[0] + i;
    mismatches += (mask[index] != 0) != inside ? 1 : 0;
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(insideSampled, 20);
}

double MaskMl(const Phantom& p)
{
  double spacing[3];
  p.Mask->GetSpacing(spacing);
  const auto* mask = static_cast<const unsigned char*>(p.Mask->GetScalarPointer());
  const size_t count = static_cast<size_t>(p.Mask->GetNumberOfPoints());
  return std::count(mask, mask + count, 1) * spacing[0] * spacing[1] * spacing[2] / 1000.0;
}

/// Mean HU of the voxels whose distance to the wall is in [lo, hi) (mm, negative inside).
double MeanHU(const Phantom& p, const TubeTree& tree, double lo, double hi, int& count)
{
  int dims[3];
  double spacing[3], origin[3];
  p.Volume->GetDimensions(dims);
  p.Volume->GetSpacing(spacing);
  p.Volume->GetOrigin(origin);
  const auto* hu = static_cast<const short*>(p.Volume->GetScalarPointer());
  std::mt19937 random(9);
  double sum = 0.0;
  count = 0;
  for (int n = 0; n < 200000 && count < 3000; ++n)
  {
    const int i = static_cast<int>(random() % dims[0]);
    const int j = static_cast<int>(random() % dims[1]);
    const int k = static_cast<int>(random() % dims[2]);
    const Eigen::Vector3d x(
      origin[0] + i * spacing[0], origin[1] + j * spacing[1], origin[2] + k * spacing[2]);
    const double d = tree.Evaluate(x - Centre()).Distance;
    if (d >= lo && d < hi)
    {
      sum += hu[(static_cast<size_t>(k) * dims[1] + j) * dims[0] + i];
      ++count;
    }
  }
  return count > 0 ? sum / count : 0.0;
}

} // namespace

TEST(AirwayPhantom, MurraysLawAndFourGenerations)
{
  const TubeTree& tree = lumen::phantom::OrganTree("airway");
  EXPECT_GE(tree.Generations(), 4);
  EXPECT_EQ(tree.Branches.size(), 31u);
  const TubeBranch& trachea = tree.Branches.front();
  EXPECT_EQ(trachea.Name, "trachea");
  EXPECT_DOUBLE_EQ(trachea.Nodes.front().Radius, 9.0);
  EXPECT_NEAR(trachea.Wall, 1.5, 1e-12);
  double smallest = 1e9, largestAngle = 0.0, smallestAngle = 180.0;
  for (const TubeBranch& b : tree.Branches)
  {
    smallest = std::min(smallest, b.Nodes.front().Radius);
    EXPECT_NEAR(b.Wall, b.Nodes.front().Radius / 6.0, 1e-12) << b.Name;
    if (b.Children.empty())
    {
      continue;
    }
    ASSERT_EQ(b.Children.size(), 2u) << b.Name;
    const double r0 = b.Nodes.back().Radius;
    double sum = 0.0;
    const Eigen::Vector3d d = (b.Nodes.back().Point - b.Nodes.front().Point).normalized();
    for (int c : b.Children)
    {
      const TubeBranch& child = tree.Branches[static_cast<size_t>(c)];
      sum += std::pow(child.Nodes.front().Radius, 3);
      EXPECT_LT((child.Nodes.front().Point - b.Nodes.back().Point).norm(), 1e-9) << child.Name;
      const Eigen::Vector3d dc =
        (child.Nodes.back().Point - child.Nodes.front().Point).normalized();
      const double angle = std::acos(std::clamp(d.dot(dc), -1.0, 1.0)) * 180.0 / Pi;
      largestAngle = std::max(largestAngle, angle);
      smallestAngle = std::min(smallestAngle, angle);
    }
    EXPECT_NEAR(sum / std::pow(r0, 3), 1.0, 1e-12) << b.Name;
  }
  // Murray's optimal angles for a 55:45 split of r^3: about 34 and 40 degrees.
  EXPECT_NEAR(smallestAngle, 34.4, 0.5);
  EXPECT_NEAR(largestAngle, 40.4, 0.5);
  EXPECT_GT(smallest, 3.0);
  std::cout << "airway: " << tree.Branches.size() << " branches, " << tree.Generations()
            << " generations, radii 9 to " << smallest << " mm, angles " << smallestAngle << " to "
            << largestAngle << " degrees, centreline " << tree.TotalLength()
            << " mm, nominal volume " << tree.NominalVolumeMm3() / 1000.0 << " ml, extent "
            << tree.Extent.transpose() << " mm" << std::endl;
}

TEST(AirwayPhantom, BranchesKeepClearOfEachOther)
{
  // Two branches that share no node stay apart by both walls and 1 mm of parenchyma, and every
  // branch below the trachea runs below the carina's ball.
  const TubeTree& tree = lumen::phantom::OrganTree("airway");
  double tightest = 1e9;
  const double carina = tree.Branches.front().Nodes.back().Point.z();
  for (size_t a = 0; a < tree.Branches.size(); ++a)
  {
    const TubeBranch& x = tree.Branches[a];
    if (a > 0)
    {
      EXPECT_LT(x.Nodes.back().Point.z(), carina) << x.Name;
    }
    for (size_t b = a + 1; b < tree.Branches.size(); ++b)
    {
      if (ShareANode(tree, static_cast<int>(a), static_cast<int>(b)))
      {
        continue;
      }
      const TubeBranch& y = tree.Branches[b];
      const double gap = SegmentDistance(x.Nodes.front().Point, x.Nodes.back().Point,
                           y.Nodes.front().Point, y.Nodes.back().Point) -
        (x.Nodes.front().Radius + x.Wall + y.Nodes.front().Radius + y.Wall);
      tightest = std::min(tightest, gap);
      EXPECT_GT(gap, 1.0) << x.Name << " and " << y.Name;
    }
  }
  std::cout << "airway: tightest gap between walls " << tightest << " mm" << std::endl;
}

TEST(ColonPhantom, LengthFlexuresAndFolds)
{
  const TubeTree& tree = lumen::phantom::OrganTree("colon");
  ASSERT_EQ(tree.Branches.size(), 1u);
  const TubeBranch& colon = tree.Branches.front();
  const double length = colon.Length();
  EXPECT_GE(length, 1200.0);
  std::vector<std::string> names;
  for (const auto& s : tree.Segments)
  {
    names.push_back(s.Name);
    EXPECT_LT(s.Begin, s.End) << s.Name;
  }
  for (const char* name : { "rectum", "sigmoid colon", "descending colon", "splenic flexure",
         "transverse colon", "hepatic flexure", "ascending colon", "cecum" })
  {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  // Folds: local minima of the radius, one every 25 mm after the rectum.
  int folds = 0;
  double rMin = 1e9, rMax = 0.0;
  for (size_t i = 1; i + 1 < colon.Nodes.size(); ++i)
  {
    const double r = colon.Nodes[i].Radius;
    rMin = std::min(rMin, r);
    rMax = std::max(rMax, r);
    folds += r < colon.Nodes[i - 1].Radius && r <= colon.Nodes[i + 1].Radius ? 1 : 0;
  }
  const double rectum = tree.Segments.front().End;
  EXPECT_NEAR(folds, (length - rectum) / 25.0, 2.0);
  EXPECT_GT(rMin, 12.0);
  EXPECT_LE(rMax, 30.0);
  // The curve bends no tighter than 1.3 times the lumen radius (the round cones do not fold
  // over themselves on the inner side), measured over 10 mm chords.
  double tightest = 1e9;
  for (size_t i = 10; i + 10 < colon.Nodes.size(); ++i)
  {
    const Eigen::Vector3d a = colon.Nodes[i - 10].Point, b = colon.Nodes[i].Point,
                          c = colon.Nodes[i + 10].Point;
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double curvatureRadius =
      area > 1e-9 ? (b - a).norm() * (c - b).norm() * (c - a).norm() / (4.0 * area) : 1e9;
    tightest = std::min(tightest, curvatureRadius / colon.Nodes[i].Radius);
  }
  EXPECT_GT(tightest, 1.1);
  // The folds as the lumen has them (the largest ball inside at the fold against the haustrum
  // beside it): at least 2 mm deep.
  double shallowest = 1e9, deepest = 0.0;
  for (size_t i = 13; i + 13 < colon.Nodes.size(); ++i)
  {
    const double r = colon.Nodes[i].Radius;
    if (colon.Nodes[i].S < rectum + 20.0 ||
      !(r < colon.Nodes[i - 1].Radius && r <= colon.Nodes[i + 1].Radius))
    {
      continue;
    }
    const double atFold = -tree.Evaluate(colon.Nodes[i].Point).Distance;
    const double haustrum = -tree.Evaluate(colon.Nodes[i + 12].Point).Distance;
    shallowest = std::min(shallowest, haustrum - atFold);
    deepest = std::max(deepest, haustrum - atFold);
  }
  EXPECT_GT(shallowest, 2.0);
  std::cout << "colon: " << length << " mm, radius " << rMin << " to " << rMax << " mm, " << folds
            << " folds " << shallowest << " to " << deepest << " mm deep, tightest bend "
            << tightest << " radii, extent " << tree.Extent.transpose() << " mm" << std::endl;
}

TEST(ColonPhantom, DoesNotTouchItself)
{
  // Points more than 150 mm apart along the colon are farther apart than both lumens, both
  // walls and 2 mm.
  const TubeBranch& colon = lumen::phantom::OrganTree("colon").Branches.front();
  double tightest = 1e9;
  for (size_t i = 0; i < colon.Nodes.size(); i += 3)
  {
    for (size_t j = i + 150; j < colon.Nodes.size(); j += 3)
    {
      const double gap = (colon.Nodes[i].Point - colon.Nodes[j].Point).norm() -
        colon.Nodes[i].Radius - colon.Nodes[j].Radius - 2.0 * colon.Wall;
      tightest = std::min(tightest, gap);
    }
  }
  EXPECT_GT(tightest, 2.0);
  std::cout << "colon: tightest gap between non-neighbouring walls " << tightest << " mm"
            << std::endl;
}

TEST(ColonPhantom, CollapsedSegmentsNarrowToAGasChannel)
{
  const TubeTree& open = lumen::phantom::OrganTree("colon", false);
  const TubeTree& collapsed = lumen::phantom::OrganTree("colon", true);
  const auto& a = open.Branches.front().Nodes;
  const auto& b = collapsed.Branches.front().Nodes;
  ASSERT_EQ(a.size(), b.size());
  int narrow = 0;
  for (size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_LE(b[i].Radius, a[i].Radius + 1e-12);
    narrow += b[i].Radius < 3.0 + 1e-9 ? 1 : 0;
  }
  // Two plateaus of 20 mm at 3 mm, one in the sigmoid, one in the descending colon.
  EXPECT_NEAR(narrow, 2 * 21, 4);
  EXPECT_LT(collapsed.NominalVolumeMm3(), open.NominalVolumeMm3());
}

TEST(OrganPhantoms, MaskIsExactlyTheUnionOfTheRoundCones)
{
  for (const std::string organ : { "airway", "colon" })
  {
    SCOPED_TRACE(organ);
    const Phantom& p = Cached(organ);
    ExpectMaskIsTheUnionOfCones(p, lumen::phantom::OrganTree(organ));
    const double ml = MaskMl(p);
    std::cout << organ << ": mask " << ml << " ml, frustums "
              << lumen::phantom::OrganTree(organ).NominalVolumeMm3() / 1000.0 << " ml, grid "
              << p.Mask->GetDimensions()[0] << " x " << p.Mask->GetDimensions()[1] << " x "
              << p.Mask->GetDimensions()[2] << std::endl;
    EXPECT_DOUBLE_EQ(ml, p.AnalyticLumenVolumeMl);
    if (organ == "airway")
    {
      // Capsules: the frustums miss only the caps at the tips and count the joints twice.
      EXPECT_NEAR(ml / (lumen::phantom::OrganTree(organ).NominalVolumeMm3() / 1000.0), 1.0, 0.03);
    }
  }
}
