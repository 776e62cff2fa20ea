// Flattening (the report's §4.2) and the lapped texture mapping (§4.3): exact unfolding of
// developable strips, growth stopped by overlap, stretch and patch size, full coverage with no
// flipped triangles, and the filter's output and error policy.
#include "lumenError.h"
#include "lumenLappedTexture.h"
#include "lumenMucosaTexture.h"
#include "lumenTestMeshes.h"
#include "vtkLumenLappedTexture.h"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkSMPTools.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include <Eigen/Geometry>

using namespace lumen::texture;
using Eigen::Vector2d;
using Eigen::Vector3d;
using lumen::mesh::BuildDualGraph;
using lumen::mesh::TriangleMesh;
using lumen::mesh::ViewTriangles;

namespace
{

struct Mapped
{
  vtkSmartPointer<vtkPolyData> Mesh;
  std::vector<vtkIdType> Storage;
  TriangleMesh View;
  LappedTextureResult Result;
};

Mapped Map(vtkPolyData* mesh, const LappedTextureParameters& parameters)
{
  Mapped m;
  m.Mesh = mesh;
  m.View = ViewTriangles(mesh, m.Storage);
  std::vector<double> xyz(3 * mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    mesh->GetPoint(i, &xyz[3 * i]);
  }
  m.Result = ComputeLappedTexture(xyz.data(), m.View, BuildDualGraph(m.View), parameters);
  return m;
}

Vector3d Point(const Mapped& m, vtkIdType v)
{
  double p[3];
  m.Mesh->GetPoint(v, p);
  return Vector3d(p[0], p[1], p[2]);
}

Vector2d Plane(const Mapped& m, vtkIdType t, int k)
{
  const auto& q = m.Result.PointPlane[m.Result.CornerPoint[3 * t + k]];
  return Vector2d(q[0], q[1]);
}

// Largest difference between a triangle's edge lengths on the surface and in its patch plane.
double MaxEdgeLengthError(const Mapped& m)
{
  double worst = 0.0;
  for (vtkIdType t = 0; t < m.View.NumberOfTriangles; ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType a = m.View.Connectivity[3 * t + k];
      const vtkIdType b = m.View.Connectivity[3 * t + (k + 1) % 3];
      const double surface = (Point(m, a) - Point(m, b)).norm();
      const double plane = (Plane(m, t, k) - Plane(m, t, (k + 1) % 3)).norm();
      worst = std::max(worst, std::abs(surface - plane));
    }
  }
  return worst;
}

bool Overlap2d(const Vector2d* p, const Vector2d* q)
{
  for (const Vector2d* t : { p, q })
  {
    for (int k = 0; k < 3; ++k)
    {
      const Vector2d e = t[(k + 1) % 3] - t[k];
      const Vector2d n(-e.y(), e.x());
      double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
      for (int i = 0; i < 3; ++i)
      {
        a0 = std::min(a0, n.dot(p[i]));
        a1 = std::max(a1, n.dot(p[i]));
        b0 = std::min(b0, n.dot(q[i]));
        b1 = std::max(b1, n.dot(q[i]));
      }
      const double eps = 1e-9 * e.squaredNorm();
      if (a1 <= b0 + eps || b1 <= a0 + eps)
      {
        return false;
      }
    }
  }
  return true;
}

// Number of pairs of triangles of one patch whose planar images overlap (brute force within
// each patch).
int OverlappingPairs(const Mapped& m)
{
  std::vector<vtkIdType> order(m.View.NumberOfTriangles);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
    [&m](vtkIdType a, vtkIdType b)
    { return m.Result.PatchOfTriangle[a] < m.Result.PatchOfTriangle[b]; });
  int pairs = 0;
  for (size_t i = 0; i < order.size(); ++i)
  {
    const vtkIdType s = order[i];
    const Vector2d p[3] = { Plane(m, s, 0), Plane(m, s, 1), Plane(m, s, 2) };
    for (size_t j = i + 1;
         j < order.size() && m.Result.PatchOfTriangle[order[j]] == m.Result.PatchOfTriangle[s]; ++j)
    {
      const vtkIdType t = order[j];
      const Vector2d q[3] = { Plane(m, t, 0), Plane(m, t, 1), Plane(m, t, 2) };
      pairs += Overlap2d(p, q);
    }
  }
  return pairs;
}

void ExpectFullCoverage(const Mapped& m, const char* what)
{
  const vtkIdType nt = m.View.NumberOfTriangles;
  EXPECT_EQ(m.Result.CoveredTriangles, nt) << what;
  EXPECT_DOUBLE_EQ(m.Result.Coverage(), 1.0) << what;
  EXPECT_EQ(m.Result.FlippedTriangles, 0) << what;
  // Check it independently of the result's own counters.
  for (vtkIdType t = 0; t < nt; ++t)
  {
    ASSERT_GE(m.Result.PatchOfTriangle[t], 0) << what << " triangle " << t;
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType p = m.Result.CornerPoint[3 * t + k];
      ASSERT_GE(p, 0);
      ASSERT_EQ(m.Result.PointSource[p], m.View.Connectivity[3 * t + k]) << what;
      ASSERT_TRUE(
        std::isfinite(m.Result.PointTCoords[p][0]) && std::isfinite(m.Result.PointTCoords[p][1]));
    }
  }
}

/// A fan of `n` triangles round an apex at the origin, its rim (radius 5) going `turns` times
/// round, every other rim point raised by `zigzag`. `xyz` gets the points.
vtkSmartPointer<vtkPolyData> Fan(int n, double turns, double zigzag, std::vector<double>& xyz)
{
  xyz = { 0, 0, 0 };
  std::vector<vtkIdType> tri;
  for (int i = 0; i <= n; ++i)
  {
    const double a = 2.0 * M_PI * turns * i / n;
    xyz.insert(xyz.end(), { 5 * std::cos(a), 5 * std::sin(a), (i % 2) * zigzag });
  }
  for (int i = 0; i < n; ++i)
  {
    tri.insert(tri.end(), { 0, i + 1, i + 2 });
  }
  return lumen::test::MakePolyData(xyz, tri);
}

/// The two results are the same, bit for bit.
void ExpectIdentical(const LappedTextureResult& r, const LappedTextureResult& a, const char* what)
{
  auto same = [](const auto& x, const auto& y)
  {
    return x.size() == y.size() &&
      (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  EXPECT_EQ(r.PatchOfTriangle, a.PatchOfTriangle) << what;
  EXPECT_EQ(r.CornerPoint, a.CornerPoint) << what;
  EXPECT_EQ(r.PointSource, a.PointSource) << what;
  EXPECT_TRUE(same(r.PointTCoords, a.PointTCoords)) << what;
  EXPECT_TRUE(same(r.PointPlane, a.PointPlane)) << what;
  EXPECT_TRUE(same(r.AreaDistortion, a.AreaDistortion)) << what;
  EXPECT_TRUE(same(r.AngleDistortion, a.AngleDistortion)) << what;
  ASSERT_EQ(r.Patches.size(), a.Patches.size()) << what;
  for (size_t i = 0; i < r.Patches.size(); ++i)
  {
    ASSERT_EQ(r.Patches[i].Seed, a.Patches[i].Seed) << what;
    ASSERT_EQ(r.Patches[i].Rotation, a.Patches[i].Rotation) << what;
    ASSERT_EQ(r.Patches[i].NumberOfTriangles, a.Patches[i].NumberOfTriangles) << what;
    ASSERT_EQ(r.Patches[i].Area, a.Patches[i].Area) << what;
  }
  EXPECT_EQ(r.CoveredTriangles, a.CoveredTriangles) << what;
  EXPECT_EQ(r.FlippedTriangles, a.FlippedTriangles) << what;
}

/// Maps `mesh` without and with the overlap test: without it the unfolding overlaps itself (in
/// one patch when `onePatchUnchecked`); with it every triangle is covered and no two overlap.
/// Returns the number of patches with the test.
size_t PatchesWithOverlapCheck(
  vtkPolyData* mesh, LappedTextureParameters p, const char* what, bool onePatchUnchecked = true)
{
  p.CheckOverlap = false;
  const Mapped unchecked = Map(mesh, p);
  if (onePatchUnchecked)
  {
    EXPECT_EQ(unchecked.Result.Patches.size(), 1u) << what;
  }
  EXPECT_GT(OverlappingPairs(unchecked), 0) << what;
  p.CheckOverlap = true;
  const Mapped checked = Map(mesh, p);
  ExpectFullCoverage(checked, what);
  EXPECT_EQ(OverlappingPairs(checked), 0) << what;
  // The deferred test (the default) grows the patches the test at every step grows.
  p.DeferOverlapTest = false;
  ExpectIdentical(Map(mesh, p).Result, checked.Result, what);
  return checked.Result.Patches.size();
}

} // namespace

TEST(Flattening, RotationMatrixIsAProperRotation)
{
  const Vector3d axis = Vector3d(1.0, -2.0, 0.5).normalized();
  const Eigen::Matrix3d r = RotationAboutAxis(axis, 0.7);
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  EXPECT_LT((r * axis - axis).norm(), 1e-14);
  EXPECT_LT((r - Eigen::AngleAxisd(0.7, axis).toRotationMatrix()).norm(), 1e-14);
  EXPECT_LT(
    (RotationAboutAxis(Vector3d::UnitZ(), M_PI / 2) * Vector3d::UnitX() - Vector3d::UnitY()).norm(),
    1e-15);
}

TEST(Flattening, UnfoldAcrossEdgeKeepsDistancesAndLandsOppositeInThePlane)
{
  const Vector3d a(0, 0, 0), b(2, 0, 0), c(0.5, 1.5, 0);
  for (const Vector3d& f : { Vector3d(1, 0.3, 1.2), Vector3d(1.5, 1, -2), Vector3d(0.2, -0.4, 0.1),
         Vector3d(3, 0.2, 0.001) })
  {
    const Vector3d g = UnfoldAcrossEdge(a, b, c, f);
    EXPECT_NEAR(g.z(), 0.0, 1e-14);
    EXPECT_LT(g.y(), 0.0);
    EXPECT_NEAR((g - a).norm(), (f - a).norm(), 1e-14);
    EXPECT_NEAR((g - b).norm(), (f - b).norm(), 1e-14);
  }
}

TEST(Flattening, CylinderPatchUnfoldsExactly)
{
  auto patch = lumen::test::MakeCylinderPatch(20, 10, 5.0, 2.5, 8.0);
  LappedTextureParameters p;
  p.PatchSize = 1000.0;
  p.MaxStretch = 1.0 + 1e-9;
  const Mapped m = Map(patch, p);
  ExpectFullCoverage(m, "cylinder patch");
  EXPECT_EQ(m.Result.Patches.size(), 1u);
  EXPECT_LT(MaxEdgeLengthError(m), 1e-9);
  EXPECT_LT(m.Result.Distortion.AngleP95, 1e-9);
  EXPECT_LT(m.Result.Distortion.AreaP95, 1e-9);
  EXPECT_EQ(OverlappingPairs(m), 0);
}

TEST(Flattening, FoldedStripUnfoldsExactlyIntoAStraightStrip)
{
  auto strip = lumen::test::MakeFoldedStrip(30, 3.0, 2.0);
  LappedTextureParameters p;
  p.PatchSize = 1000.0;
  p.MaxStretch = 1.0 + 1e-9;
  const Mapped m = Map(strip, p);
  ExpectFullCoverage(m, "folded strip");
  ASSERT_EQ(m.Result.Patches.size(), 1u);
  EXPECT_LT(MaxEdgeLengthError(m), 1e-9);
  // Unfolded, the strip's long side is straight: 31 collinear vertices 2 mm apart.
  const auto& q0 = m.Result.PointPlane[m.Result.CornerPoint[0]];
  double longest = 0.0;
  for (const auto& q : m.Result.PointPlane)
  {
    longest = std::max(longest, std::hypot(q[0] - q0[0], q[1] - q0[1]));
  }
  EXPECT_NEAR(longest, std::hypot(60.0, 3.0), 1e-9);
}

TEST(Flattening, OverlapStopsGrowth)
{
  // An open fan zig-zagging up and down once round the apex: its corner angles add up to more
  // than 3 pi, so flattened whole it would overlap itself.
  const int n = 12;
  std::vector<double> xyz;
  auto fan = Fan(n, 1.0, 4.0, xyz);
  double total = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const Vector3d u(xyz[3 * (i + 1)], xyz[3 * (i + 1) + 1], xyz[3 * (i + 1) + 2]);
    const Vector3d v(xyz[3 * (i + 2)], xyz[3 * (i + 2) + 1], xyz[3 * (i + 2) + 2]);
    total += std::acos(u.normalized().dot(v.normalized()));
  }
  ASSERT_GT(total, 2.0 * M_PI + 0.5);
  LappedTextureParameters p;
  p.PatchSize = 1000.0;
  p.MaxStretch = 100.0;
  EXPECT_GE(PatchesWithOverlapCheck(fan, p, "fan"), 2u);
}

TEST(Flattening, OverlapStopsGrowthWhereThePatchMeetsItselfExactly)
{
  // A flat fan going twice round its apex: its second round lies exactly on its first (the
  // same positions, other vertex ids). Unfolded whole, the patch would cover its own start, its
  // boundary meeting the new triangles only along their shared edge.
  std::vector<double> xyz;
  auto fan = Fan(12, 2.0, 0.0, xyz);
  LappedTextureParameters p;
  p.PatchSize = 1000.0;
  p.MaxStretch = 1.0 + 1e-9;
  EXPECT_EQ(PatchesWithOverlapCheck(fan, p, "double fan"), 2u);
}

TEST(Flattening, OverlapStopsGrowthOnABumpySurface)
{
  // Marching cubes of blended spheres and a torus, with patches stopped by overlap alone (the
  // largest stretch bound, no patch size): saddles fold the unfolding over itself.
  auto mc = lumen::test::MakeMarchingCubes(24);
  LappedTextureParameters p;
  p.PatchSize = 1000.0;
  p.MaxStretch = 100.0;
  EXPECT_GT(PatchesWithOverlapCheck(mc, p, "marching cubes", false), 1u);
}

TEST(Flattening, DeferredOverlapTestGrowsThePatchesOfTheTestAtEveryStep)
{
  // Each patch grown without the overlap test and checked once finished (its boundary one
  // simple closed curve), or grown again with the test at every step: the same result as the
  // test at every step, on meshes whose patches meet themselves, fold over saddles, twist
  // round a Moebius strip, or are clipped by their neighbours.
  struct Case
  {
    const char* What;
    vtkSmartPointer<vtkPolyData> Mesh;
    double PatchSize, MaxStretch;
  };
  std::vector<double> xyz;
  const Case cases[] = {
    { "fan", Fan(12, 1.0, 4.0, xyz), 1000.0, 100.0 },
    { "double fan", Fan(12, 2.0, 0.0, xyz), 1000.0, 1.0 + 1e-9 },
    { "marching cubes, loosest bounds", lumen::test::MakeMarchingCubes(24), 1000.0, 100.0 },
    { "marching cubes", lumen::test::MakeMarchingCubes(48), 8.0, 1.5 },
    { "shuffled marching cubes", lumen::test::Shuffle(lumen::test::MakeMarchingCubes(48), 3), 8.0,
      1.5 },
    { "sphere", lumen::test::MakeSphere(40), 12.0, 1.2 },
    { "random soup", lumen::test::MakeRandomSoup(40, 300, 5), 8.0, 1.5 },
    { "Moebius strip", lumen::test::MakeMoebiusStrip(60, 4), 1000.0, 100.0 },
    { "Moebius strip, bounded", lumen::test::MakeMoebiusStrip(60, 4), 1000.0, 3.0 },
    { "split tube", lumen::test::MakeTube(100, 400), 16.0, 1.5 },
  };
  for (const Case& c : cases)
  {
    LappedTextureParameters p;
    p.PatchSize = c.PatchSize;
    p.MaxStretch = c.MaxStretch;
    const Mapped deferred = Map(c.Mesh, p);
    EXPECT_EQ(OverlappingPairs(deferred), 0) << c.What;
    EXPECT_EQ(deferred.Result.CoveredTriangles, deferred.View.NumberOfTriangles) << c.What;
    p.DeferOverlapTest = false;
    ExpectIdentical(Map(c.Mesh, p).Result, deferred.Result, c.What);
  }
}

TEST(Flattening, StretchAndPatchSizeStopGrowth)
{
  auto sphere = lumen::test::MakeSphere(40, 10.0);
  LappedTextureParameters p;
  p.PatchSize = 12.0;
  p.MaxStretch = 1.2;
  const Mapped m = Map(sphere, p);
  ExpectFullCoverage(m, "sphere");
  EXPECT_GT(m.Result.Patches.size(), 4u);
  EXPECT_EQ(OverlappingPairs(m), 0);
  for (vtkIdType t = 0; t < m.View.NumberOfTriangles; ++t)
  {
    double s1, s2, det;
    const vtkIdType* c = m.View.Connectivity + 3 * t;
    ASSERT_TRUE(TriangleStretch(Point(m, c[0]), Point(m, c[1]), Point(m, c[2]), Plane(m, t, 0),
      Plane(m, t, 1), Plane(m, t, 2), s1, s2, det));
    EXPECT_LE(s1, 1.2 + 1e-9);
    EXPECT_GE(s2, 1.0 / 1.2 - 1e-9);
    EXPECT_GT(det, 0.0);
  }
  for (const auto& q : m.Result.PointPlane)
  {
    EXPECT_LE(std::hypot(q[0], q[1]), 6.0 + 1e-9);
  }
  // Smaller patches, more of them.
  p.PatchSize = 6.0;
  EXPECT_GT(Map(sphere, p).Result.Patches.size(), m.Result.Patches.size());
}

TEST(LappedTexture, ParametersOutsideTheirRangesAreErrorsNamingTheParameter)
{
  EXPECT_NO_THROW(LappedTextureParameters().Validate());
  struct Case
  {
    const char* Name;
    void (*Set)(LappedTextureParameters&);
  };
  const Case cases[] = {
    { "patch_size: ", [](LappedTextureParameters& p) { p.PatchSize = 0.5 * MinimumPatchSize; } },
    { "patch_size: ", [](LappedTextureParameters& p) { p.PatchSize = 2.0 * MaximumPatchSize; } },
    { "patch_size: ", [](LappedTextureParameters& p) { p.PatchSize = std::nan(""); } },
    { "texels_per_mm: ",
      [](LappedTextureParameters& p) { p.TexelsPerMm = 0.5 * MinimumTexelsPerMm; } },
    { "texels_per_mm: ",
      [](LappedTextureParameters& p) { p.TexelsPerMm = 2.0 * MaximumTexelsPerMm; } },
    { "max_stretch: ", [](LappedTextureParameters& p) { p.MaxStretch = 0.99; } },
    { "max_stretch: ",
      [](LappedTextureParameters& p) { p.MaxStretch = std::numeric_limits<double>::infinity(); } },
    { "texture_width: ", [](LappedTextureParameters& p) { p.TextureWidth = 0; } },
    { "texture_width: ",
      [](LappedTextureParameters& p) { p.TextureWidth = MaximumTextureSize + 1; } },
    { "texture_height: ", [](LappedTextureParameters& p) { p.TextureHeight = -1; } },
  };
  auto tube = lumen::test::MakeTube(8, 4);
  for (const Case& c : cases)
  {
    LappedTextureParameters p;
    c.Set(p);
    try
    {
      p.Validate();
      ADD_FAILURE() << c.Name << "no error";
    }
    catch (const lumen::ParameterError& e)
    {
      EXPECT_EQ(std::string(e.what()).rfind(c.Name, 0), 0u) << e.what();
      EXPECT_EQ(e.GetParameter() + ": ", c.Name);
    }
    EXPECT_THROW(Map(tube, p), lumen::ParameterError) << c.Name;
  }
  // The ends of each range are valid.
  LappedTextureParameters p;
  p.PatchSize = MaximumPatchSize;
  p.TexelsPerMm = MinimumTexelsPerMm;
  p.MaxStretch = MaximumMaxStretch;
  p.TextureWidth = MaximumTextureSize;
  p.TextureHeight = MinimumTextureSize;
  EXPECT_NO_THROW(p.Validate());
}

TEST(LappedTexture, CoversMarchingCubesShuffledAndBrokenMeshes)
{
  LappedTextureParameters p;
  p.PatchSize = 8.0;
  auto mc = lumen::test::MakeMarchingCubes(48);
  ExpectFullCoverage(Map(mc, p), "marching cubes");
  ExpectFullCoverage(Map(lumen::test::Shuffle(mc, 11), p), "shuffled marching cubes");
  ExpectFullCoverage(Map(lumen::test::MakeTube(64, 40), p), "tube");
  // Non-manifold edges, boundary edges, repeated vertices and zero-area triangles.
  const Mapped soup = Map(lumen::test::MakeRandomSoup(40, 300, 5), p);
  ExpectFullCoverage(soup, "random soup");
  EXPECT_GT(soup.Result.DegenerateTriangles, 0);
  auto flat = lumen::test::MakePolyData(
    { 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0 }, { 0, 1, 3, 0, 1, 2, 1, 2, 3 });
  const Mapped sliver = Map(flat, p);
  ExpectFullCoverage(sliver, "zero-area triangle");
  EXPECT_EQ(sliver.Result.DegenerateTriangles, 1);
}

TEST(LappedTexture, PatchesGetTheTextureScaleAndTheSameSeedGivesTheSameResult)
{
  auto tube = lumen::test::MakeTube(60, 40);
  LappedTextureParameters p;
  p.TexelsPerMm = 10.0;
  p.TextureWidth = 256;
  p.TextureHeight = 256;
  const Mapped a = Map(tube, p);
  const Mapped b = Map(tube, p);
  EXPECT_EQ(a.Result.PointTCoords, b.Result.PointTCoords);
  p.Seed = 2;
  const Mapped c = Map(tube, p);
  EXPECT_NE(a.Result.PointTCoords, c.Result.PointTCoords);
  // Texture distance = surface distance * texels per mm / texture size.
  const vtkIdType* t0 = a.View.Connectivity;
  const auto& u = a.Result.PointTCoords[a.Result.CornerPoint[0]];
  const auto& v = a.Result.PointTCoords[a.Result.CornerPoint[1]];
  EXPECT_NEAR(std::hypot(u[0] - v[0], u[1] - v[1]),
    (Point(a, t0[0]) - Point(a, t0[1])).norm() * 10.0 / 256.0, 1e-5);
}

TEST(LappedTexture, SplitGrowthIsDeterministicAndCoversTheSplit)
{
  // Large enough to be grown in two spatial halves at once.
  auto tube = lumen::test::MakeTube(100, 400);
  ASSERT_GT(tube->GetNumberOfPolys(), 65536);
  LappedTextureParameters p;
  const Mapped a = Map(tube, p);
  const Mapped b = Map(tube, p);
  // One thread runs both halves one after the other: the same result again.
  vtkSMPTools::Initialize(1);
  const Mapped c = Map(tube, p);
  vtkSMPTools::Initialize(0);
  ExpectIdentical(b.Result, a.Result, "split tube, again");
  ExpectIdentical(c.Result, a.Result, "split tube, one thread");
  ExpectFullCoverage(a, "split tube");
  // The triangles along the median plane of the centroids across the tube's longest axis
  // (where the halves meet): covered, within the stretch bound, not flipped.
  const vtkIdType nt = a.View.NumberOfTriangles;
  const vtkIdType* conn = a.View.Connectivity;
  double bounds[6];
  tube->GetBounds(bounds);
  int axis = 0;
  for (int d = 1; d < 3; ++d)
  {
    axis = bounds[2 * d + 1] - bounds[2 * d] > bounds[2 * axis + 1] - bounds[2 * axis] ? d : axis;
  }
  std::vector<double> centroid(nt);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    centroid[t] = (Point(a, conn[3 * t])[axis] + Point(a, conn[3 * t + 1])[axis] +
                    Point(a, conn[3 * t + 2])[axis]) /
      3.0;
  }
  std::vector<double> sorted = centroid;
  std::nth_element(sorted.begin(), sorted.begin() + nt / 2, sorted.end());
  const double median = sorted[nt / 2];
  const double width = (bounds[2 * axis + 1] - bounds[2 * axis]) / 400.0;
  vtkIdType near = 0;
  std::vector<vtkIdType> patchesNear;
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (std::abs(centroid[t] - median) > 2.0 * width)
    {
      continue;
    }
    ++near;
    patchesNear.push_back(a.Result.PatchOfTriangle[t]);
    const vtkIdType* c = conn + 3 * t;
    double s1, s2, det;
    ASSERT_TRUE(TriangleStretch(Point(a, c[0]), Point(a, c[1]), Point(a, c[2]), Plane(a, t, 0),
      Plane(a, t, 1), Plane(a, t, 2), s1, s2, det));
    EXPECT_LE(s1, p.MaxStretch + 1e-9) << "triangle " << t;
    EXPECT_GE(s2 * p.MaxStretch, 1.0 - 1e-9) << "triangle " << t;
    EXPECT_GT(det, 0.0) << "triangle " << t;
  }
  EXPECT_GT(near, 100);
  std::sort(patchesNear.begin(), patchesNear.end());
  EXPECT_GT(std::unique(patchesNear.begin(), patchesNear.end()) - patchesNear.begin(), 2);
}

TEST(LappedTexture, ReusedMapperGivesTheFreshResult)
{
  auto sphere = lumen::test::MakeSphere(40, 10.0);
  auto tube = lumen::test::MakeTube(64, 40);
  LappedTextureParameters p;
  p.PatchSize = 8.0;
  LappedTextureMapper mapper;
  for (vtkPolyData* mesh : { static_cast<vtkPolyData*>(tube), static_cast<vtkPolyData*>(sphere),
         static_cast<vtkPolyData*>(tube) })
  {
    const Mapped fresh = Map(mesh, p);
    std::vector<double> xyz(3 * mesh->GetNumberOfPoints());
    for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
    {
      mesh->GetPoint(i, &xyz[3 * i]);
    }
    const LappedTextureResult& r =
      mapper.Map(xyz.data(), fresh.View, BuildDualGraph(fresh.View), p);
    EXPECT_EQ(r.PointTCoords, fresh.Result.PointTCoords);
    EXPECT_EQ(r.CornerPoint, fresh.Result.CornerPoint);
    EXPECT_EQ(r.PatchOfTriangle, fresh.Result.PatchOfTriangle);
    EXPECT_EQ(r.CoveredTriangles, fresh.Result.CoveredTriangles);
    EXPECT_EQ(r.Distortion.AngleP95, fresh.Result.Distortion.AngleP95);
    EXPECT_EQ(r.Patches.size(), fresh.Result.Patches.size());
  }
}

TEST(LappedTexture, EachTrianglesDistortionIsItsOutputMapsStretch)
{
  // The distortion the mapping records per triangle (measured as the triangle is accepted)
  // against TriangleStretch of the mesh's points and the output's plane coordinates.
  LappedTextureParameters p;
  p.PatchSize = 10.0;
  p.MaxStretch = 1.3;
  for (vtkSmartPointer<vtkPolyData> mesh :
    { lumen::test::MakeSphere(30, 10.0), lumen::test::MakeMarchingCubes(32) })
  {
    const Mapped m = Map(mesh, p);
    ExpectFullCoverage(m, "curved mesh");
    vtkIdType measured = 0;
    for (vtkIdType t = 0; t < m.View.NumberOfTriangles; ++t)
    {
      const vtkIdType* c = m.View.Connectivity + 3 * t;
      double s1, s2, det;
      if (!TriangleStretch(Point(m, c[0]), Point(m, c[1]), Point(m, c[2]), Plane(m, t, 0),
            Plane(m, t, 1), Plane(m, t, 2), s1, s2, det))
      {
        continue;
      }
      ++measured;
      const float area = m.Result.AreaDistortion[t];
      const float angle = m.Result.AngleDistortion[t];
      ASSERT_NEAR(area, std::abs(s1 * s2 - 1.0), 1e-5 * (1.0 + s1 * s2)) << "triangle " << t;
      ASSERT_NEAR(angle, s1 / s2 - 1.0, 1e-5 * s1 / s2) << "triangle " << t;
    }
    EXPECT_GT(measured, m.View.NumberOfTriangles / 2);
  }
}

TEST(LappedTexture, NonFinitePointsAreNotReportedAsCovered)
{
  // A large mesh (the percentiles take the histogram path) with one vertex at NaN: the
  // triangles around it get no finite coordinates and must not count as covered.
  auto tube = lumen::test::MakeTube(100, 400);
  ASSERT_GT(tube->GetNumberOfPolys(), 65536);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  tube->GetPoints()->SetPoint(1234, nan, nan, nan);
  vtkIdType touching = 0;
  std::vector<vtkIdType> storage;
  const TriangleMesh view = ViewTriangles(tube, storage);
  for (vtkIdType i = 0; i < 3 * view.NumberOfTriangles; ++i)
  {
    touching += view.Connectivity[i] == 1234 ? 1 : 0;
  }
  ASSERT_GT(touching, 0);
  LappedTextureParameters p;
  const Mapped m = Map(tube, p);
  EXPECT_EQ(m.Result.CoveredTriangles, view.NumberOfTriangles - touching);
  EXPECT_LT(m.Result.Coverage(), 1.0);
  EXPECT_EQ(m.Result.FlippedTriangles, 0);
  EXPECT_TRUE(std::isfinite(m.Result.Distortion.AngleP95));
  EXPECT_LT(m.Result.Distortion.AngleP95, 1e-6);
  // The same mesh without the NaN: the percentiles agree with a plain nth_element.
  const Mapped whole = Map(lumen::test::MakeTube(100, 400), p);
  std::vector<float> angle;
  for (float a : whole.Result.AngleDistortion)
  {
    angle.push_back(a);
  }
  const size_t k = static_cast<size_t>(std::ceil(0.95 * angle.size())) - 1;
  std::nth_element(angle.begin(), angle.begin() + k, angle.end());
  EXPECT_EQ(whole.Result.Distortion.AngleP95, angle[k]);
}

TEST(LappedTexture, PatchPercentilesAgreeWithNthElement)
{
  // A sphere: closing triangles stretch, so the per-patch distortions differ from triangle to
  // triangle and the 95th percentile is a real selection. Small patches (a few values above
  // the percentile) and patches of thousands of triangles (the other selection).
  struct Case
  {
    double PatchSize, MaxStretch;
  };
  for (const Case c : { Case{ 6.0, 1.5 }, Case{ 1000.0, 100.0 } })
  {
    LappedTextureParameters p;
    p.PatchSize = c.PatchSize;
    p.MaxStretch = c.MaxStretch;
    const Mapped m = Map(lumen::test::MakeSphere(40), p);
    ExpectFullCoverage(m, "sphere");
    std::vector<std::vector<float>> area(m.Result.Patches.size()), angle(m.Result.Patches.size());
    for (size_t t = 0; t < m.Result.PatchOfTriangle.size(); ++t)
    {
      if (!std::isnan(m.Result.AngleDistortion[t]))
      {
        area[m.Result.PatchOfTriangle[t]].push_back(m.Result.AreaDistortion[t]);
        angle[m.Result.PatchOfTriangle[t]].push_back(m.Result.AngleDistortion[t]);
      }
    }
    size_t selective = 0, largest = 0;
    for (size_t patch = 0; patch < m.Result.Patches.size(); ++patch)
    {
      std::vector<float>& a = area[patch];
      std::vector<float>& b = angle[patch];
      if (a.empty())
      {
        continue;
      }
      largest = std::max(largest, a.size());
      const size_t k = std::min(a.size() - 1, static_cast<size_t>(std::ceil(0.95 * a.size())) - 1);
      const float maxAngle = *std::max_element(b.begin(), b.end());
      double sum = 0.0;
      for (float x : b)
      {
        sum += x;
      }
      std::nth_element(a.begin(), a.begin() + k, a.end());
      std::nth_element(b.begin(), b.begin() + k, b.end());
      EXPECT_EQ(m.Result.Patches[patch].Distortion.AreaP95, a[k]) << "patch " << patch;
      EXPECT_EQ(m.Result.Patches[patch].Distortion.AngleP95, b[k]) << "patch " << patch;
      EXPECT_NEAR(m.Result.Patches[patch].Distortion.AngleMean, sum / b.size(),
        1e-12 * (1.0 + sum / b.size()))
        << "patch " << patch;
      selective += b[k] < maxAngle ? 1 : 0;
    }
    EXPECT_GE(selective, c.PatchSize < 100.0 ? 10u : 1u);
    if (c.PatchSize > 100.0)
    {
      EXPECT_GT(largest, 1300u); // more than 64 values above the percentile
    }
  }
}

namespace
{
struct EventCounter
{
  int Errors = 0;
  int Warnings = 0;
  vtkNew<vtkCallbackCommand> Callback;
  explicit EventCounter(vtkObject* object)
  {
    this->Callback->SetClientData(this);
    this->Callback->SetCallback(
      [](vtkObject*, unsigned long event, void* data, void*)
      {
        auto* self = static_cast<EventCounter*>(data);
        (event == vtkCommand::ErrorEvent ? self->Errors : self->Warnings)++;
      });
    object->AddObserver(vtkCommand::ErrorEvent, this->Callback);
    object->AddObserver(vtkCommand::WarningEvent, this->Callback);
  }
};
} // namespace

TEST(LappedTextureFilter, OutputRendersWithAPlainTexture)
{
  auto sphere = lumen::test::MakeSphere(30, 10.0);
  vtkNew<vtkLumenLappedTexture> filter;
  EventCounter events(filter);
  filter->SetInputData(sphere);
  filter->SetPatchSize(10.0);
  filter->Update();
  EXPECT_EQ(events.Errors, 0);
  EXPECT_EQ(events.Warnings, 0);
  vtkPolyData* out = filter->GetOutput();
  EXPECT_EQ(out->GetNumberOfPolys(), sphere->GetNumberOfPolys());
  EXPECT_GT(out->GetNumberOfPoints(), sphere->GetNumberOfPoints()); // duplicated at borders
  ASSERT_NE(out->GetPointData()->GetTCoords(), nullptr);
  EXPECT_EQ(out->GetPointData()->GetTCoords()->GetNumberOfComponents(), 2);
  ASSERT_NE(out->GetPointData()->GetNormals(), nullptr);
  auto* patchId = out->GetCellData()->GetArray("PatchId");
  ASSERT_NE(patchId, nullptr);
  EXPECT_EQ(patchId->GetRange()[1] + 1, static_cast<double>(filter->GetResult().Patches.size()));
  EXPECT_NE(out->GetCellData()->GetArray("AngleDistortion"), nullptr);
  // Every output triangle sits where the input one is.
  vtkIdType n;
  const vtkIdType* ids;
  const vtkIdType* inIds;
  for (vtkIdType c = 0; c < out->GetNumberOfPolys(); ++c)
  {
    out->GetPolys()->GetCellAtId(c, n, ids);
    vtkIdType m;
    sphere->GetPolys()->GetCellAtId(c, m, inIds);
    ASSERT_EQ(n, 3);
    for (int k = 0; k < 3; ++k)
    {
      double p[3], q[3];
      out->GetPoint(ids[k], p);
      sphere->GetPoint(inIds[k], q);
      ASSERT_EQ(p[0], q[0]);
      ASSERT_EQ(p[2], q[2]);
    }
  }
  EXPECT_EQ(filter->GetResult().FlippedTriangles, 0);
  EXPECT_EQ(filter->GetResult().CoveredTriangles, sphere->GetNumberOfPolys());
}

TEST(LappedTextureFilter, DefaultsAndRangesAreThoseOfTheParameters)
{
  vtkNew<vtkLumenLappedTexture> filter;
  const LappedTextureParameters defaults;
  const LappedTextureParameters p = filter->GetParameters();
  EXPECT_EQ(p.PatchSize, defaults.PatchSize);
  EXPECT_EQ(p.TexelsPerMm, defaults.TexelsPerMm);
  EXPECT_EQ(p.TextureWidth, defaults.TextureWidth);
  EXPECT_EQ(p.TextureHeight, defaults.TextureHeight);
  EXPECT_EQ(p.MaxStretch, defaults.MaxStretch);
  EXPECT_EQ(p.CheckOverlap, defaults.CheckOverlap);
  EXPECT_EQ(p.RandomRotation, defaults.RandomRotation);
  EXPECT_EQ(p.Seed, defaults.Seed);
  // Values outside the ranges are clamped to their ends, which Validate accepts.
  filter->SetPatchSize(0.0);
  EXPECT_EQ(filter->GetPatchSize(), MinimumPatchSize);
  filter->SetPatchSize(1e9);
  EXPECT_EQ(filter->GetPatchSize(), MaximumPatchSize);
  filter->SetTexelsPerMm(0.0);
  EXPECT_EQ(filter->GetTexelsPerMm(), MinimumTexelsPerMm);
  filter->SetTexelsPerMm(1e9);
  EXPECT_EQ(filter->GetTexelsPerMm(), MaximumTexelsPerMm);
  filter->SetMaxStretch(0.5);
  EXPECT_EQ(filter->GetMaxStretch(), MinimumMaxStretch);
  filter->SetMaxStretch(1e9);
  EXPECT_EQ(filter->GetMaxStretch(), MaximumMaxStretch);
  filter->SetTextureWidth(0);
  EXPECT_EQ(filter->GetTextureWidth(), MinimumTextureSize);
  filter->SetTextureHeight(1 << 20);
  EXPECT_EQ(filter->GetTextureHeight(), MaximumTextureSize);
  EXPECT_NO_THROW(filter->GetParameters().Validate());
}

TEST(LappedTextureFilter, ErrorPolicy)
{
  vtkNew<vtkLumenLappedTexture> filter;
  EventCounter events(filter);
  vtkNew<vtkPolyData> empty;
  filter->SetInputData(empty);
  filter->Update();
  EXPECT_EQ(events.Errors, 0);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 0);

  auto pointsOnly = lumen::test::MakePolyData({ 0, 0, 0, 1, 0, 0 }, {});
  filter->SetInputData(pointsOnly);
  filter->Update();
  EXPECT_EQ(events.Errors, 1);

  auto broken = lumen::test::MakePolyData(
    { 0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 2, 0, 0, 0, 1 }, { 0, 1, 2, 0, 0, 3, 0, 1, 3, 0, 1, 4 });
  filter->SetInputData(broken);
  filter->Update();
  EXPECT_EQ(events.Errors, 1);
  EXPECT_EQ(events.Warnings, 2); // non-manifold edge (0, 1), degenerate triangle 1
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPolys(), 4);
  EXPECT_EQ(filter->GetResult().CoveredTriangles, 4);
}

TEST(LappedTextureFilter, SplotchesOverlapNeighboursThroughTheAlphaMask)
{
  // A tube of 0.5 mm triangles; 16 mm patches in a 512-texel square at 24 texels/mm (21.3 mm of
  // surface): the overlays reach 10.67 mm from a patch's centre, the patch itself 8 mm.
  auto tube = lumen::test::MakeTube(120, 120, 10.0, 60.0);
  const vtkIdType nt = tube->GetNumberOfPolys();
  vtkNew<vtkLumenLappedTexture> plain;
  plain->SetInputData(tube);
  plain->Update();
  auto mask = lumen::texture::GenerateSplotchMask(512, 0.75, 3);
  vtkNew<vtkLumenLappedTexture> filter;
  EventCounter events(filter);
  filter->SetInputData(tube);
  filter->SetAlphaMask(mask);
  filter->Update();
  EXPECT_EQ(events.Errors, 0);
  EXPECT_EQ(events.Warnings, 0);
  vtkPolyData* out = filter->GetOutput();
  const vtkIdType overlays = filter->GetNumberOfOverlayCells();
  EXPECT_GT(overlays, nt / 4);
  ASSERT_EQ(out->GetNumberOfPolys(), nt + overlays);
  EXPECT_EQ(filter->GetResult().CoveredTriangles, nt);
  auto* layer = out->GetCellData()->GetArray("Layer");
  auto* patchId = out->GetCellData()->GetArray("PatchId");
  auto* alpha = out->GetPointData()->GetArray("SplotchAlpha");
  ASSERT_NE(layer, nullptr);
  ASSERT_NE(alpha, nullptr);
  auto* tcoords = out->GetPointData()->GetTCoords();
  // The base: every triangle once, first, exactly as without splotches.
  vtkDataArray* plainT = plain->GetOutput()->GetPointData()->GetTCoords();
  for (vtkIdType c = 0; c < nt + overlays; ++c)
  {
    ASSERT_EQ(layer->GetComponent(c, 0), c < nt ? 0.0 : 1.0);
  }
  for (vtkIdType i = 0; i < plainT->GetNumberOfTuples(); ++i)
  {
    ASSERT_EQ(tcoords->GetComponent(i, 0), plainT->GetComponent(i, 0));
    ASSERT_EQ(tcoords->GetComponent(i, 1), plainT->GetComponent(i, 1));
  }
  // Overlays: a triangle of the input, of another patch than its base one, inside the square's
  // inscribed circle, and never twice from the same patch.
  const auto& result = filter->GetResult();
  std::vector<std::pair<vtkIdType, vtkIdType>> seen;
  vtkIdType size;
  const vtkIdType* ids;
  const vtkIdType* inIds;
  for (vtkIdType c = nt; c < nt + overlays; ++c)
  {
    out->GetPolys()->GetCellAtId(c, size, ids);
    ASSERT_EQ(size, 3);
    // Which input triangle: the one with the same three positions (the tube's are distinct).
    double p[3][3];
    for (int k = 0; k < 3; ++k)
    {
      out->GetPoint(ids[k], p[k]);
      const double* uv = tcoords->GetTuple2(ids[k]);
      EXPECT_LE(std::hypot(uv[0] - 0.5, uv[1] - 0.5), 0.5 + 1e-6);
    }
    vtkIdType found = -1;
    for (vtkIdType t = 0; t < nt && found < 0; ++t)
    {
      tube->GetPolys()->GetCellAtId(t, size, inIds);
      bool same = true;
      for (int k = 0; k < 3 && same; ++k)
      {
        double q[3];
        tube->GetPoint(inIds[k], q);
        same = q[0] == p[k][0] && q[1] == p[k][1] && q[2] == p[k][2];
      }
      found = same ? t : -1;
    }
    ASSERT_GE(found, 0) << "overlay cell " << c;
    const vtkIdType patch = static_cast<vtkIdType>(patchId->GetComponent(c, 0));
    EXPECT_NE(patch, result.PatchOfTriangle[found]);
    seen.push_back({ patch, found });
    if (c > nt + 2000)
    {
      break; // the search is quadratic; the first 2000 overlays make the point
    }
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
  // Alpha: in [0, 1]; opaque over the patches themselves; fading out at the overlays' rim.
  double lowest = 1.0;
  for (vtkIdType i = 0; i < alpha->GetNumberOfTuples(); ++i)
  {
    const double a = alpha->GetComponent(i, 0);
    ASSERT_GE(a, 0.0);
    ASSERT_LE(a, 1.0);
    if (i < plainT->GetNumberOfTuples())
    {
      ASSERT_GE(a, 0.95) << "base point " << i;
    }
    lowest = std::min(lowest, a);
  }
  EXPECT_LT(lowest, 0.1);

  // A mask of another size than the texture is an error.
  filter->SetAlphaMask(lumen::texture::GenerateSplotchMask(256, 0.75));
  EventCounter more(filter);
  filter->Update();
  EXPECT_EQ(more.Errors, 1);
  // No room for overlaps (patch as large as the square): a warning, no overlays.
  filter->SetAlphaMask(mask);
  filter->SetPatchSize(30.0);
  filter->Update();
  EXPECT_EQ(more.Warnings, 1);
  EXPECT_EQ(filter->GetNumberOfOverlayCells(), 0);
}
