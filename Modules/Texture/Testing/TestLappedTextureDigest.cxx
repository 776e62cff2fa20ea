// The lapped texture mapping gives the same result, bit for bit, as the digests recorded here:
// a change to the code that is meant to keep the output (a reorganisation, a faster loop) must
// not move a single bit of it. The digest is FNV-1a over every array of the result (patch of
// each triangle, corner points, point sources, texture and plane coordinates, distortions), the
// patch infos field by field and the measured metrics; for the splotch layers, over their arrays.
//
// The meshes cover a closed surface from marching cubes (shuffled ids too), a random soup with
// boundary, non-manifold and degenerate triangles, a Moebius strip, a sphere with the overlap
// test at every step, a tube of 80,000 triangles (grown in two halves at once) and the splotch
// layers over a tube. A digest that changes on purpose (the algorithm changed) is recorded
// again from the output of LUMEN_PRINT_DIGESTS=1 build/bin/lumenTextureTests
// --gtest_filter='LappedTextureDigest.*'.
#include "lumenLappedTexture.h"
#include "lumenTestMeshes.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <vector>

using namespace lumen::texture;
using lumen::mesh::BuildDualGraph;
using lumen::mesh::DualGraph;
using lumen::mesh::TriangleMesh;
using lumen::mesh::ViewTriangles;

namespace
{

/// 64-bit FNV-1a over raw bytes.
class Fnv1a
{
public:
  void Bytes(const void* data, size_t size)
  {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i)
    {
      this->Hash = (this->Hash ^ p[i]) * 0x100000001b3ull;
    }
  }
  template <class T>
  void Value(const T& value)
  {
    static_assert(std::is_arithmetic<T>::value, "hash fields one by one, not padded structs");
    this->Bytes(&value, sizeof(T));
  }
  /// The size, then the elements' bytes (arrays of arithmetic types have no padding).
  template <class T>
  void Array(const std::vector<T>& values)
  {
    this->Value(static_cast<std::uint64_t>(values.size()));
    if (!values.empty())
    {
      this->Bytes(values.data(), values.size() * sizeof(T));
    }
  }
  void Stats(const DistortionStats& s)
  {
    this->Value(s.AreaMean);
    this->Value(s.AreaP95);
    this->Value(s.AngleMean);
    this->Value(s.AngleP95);
  }
  std::uint64_t Get() const { return this->Hash; }

private:
  std::uint64_t Hash = 0xcbf29ce484222325ull;
};

std::uint64_t Digest(const LappedTextureResult& r)
{
  Fnv1a h;
  h.Array(r.PatchOfTriangle);
  h.Array(r.CornerPoint);
  h.Array(r.PointSource);
  h.Array(r.PointTCoords);
  h.Array(r.PointPlane);
  h.Array(r.AreaDistortion);
  h.Array(r.AngleDistortion);
  h.Value(static_cast<std::uint64_t>(r.Patches.size()));
  for (const PatchInfo& patch : r.Patches)
  {
    h.Value(patch.Seed);
    h.Value(patch.NumberOfTriangles);
    h.Value(patch.Area);
    h.Value(patch.Rotation);
    h.Stats(patch.Distortion);
  }
  h.Value(r.CoveredTriangles);
  h.Value(r.FlippedTriangles);
  h.Value(r.DegenerateTriangles);
  h.Stats(r.Distortion);
  return h.Get();
}

std::uint64_t Digest(const SplotchLayers& layers)
{
  Fnv1a h;
  h.Array(layers.Triangle);
  h.Array(layers.Patch);
  h.Array(layers.CornerPoint);
  h.Array(layers.PointSource);
  h.Array(layers.PointTCoords);
  return h.Get();
}

struct Input
{
  std::vector<double> Points;
  std::vector<vtkIdType> Storage;
  TriangleMesh View;
  DualGraph Graph;
};

Input Prepare(vtkPolyData* mesh)
{
  Input in;
  in.Points.resize(3 * mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    mesh->GetPoint(i, &in.Points[3 * i]);
  }
  in.View = ViewTriangles(mesh, in.Storage);
  in.Graph = BuildDualGraph(in.View);
  return in;
}

/// Compares with the recorded digest; prints the digest when LUMEN_PRINT_DIGESTS is set.
void ExpectDigest(std::uint64_t digest, std::uint64_t recorded, const char* what)
{
  if (std::getenv("LUMEN_PRINT_DIGESTS"))
  {
    std::printf("%s: 0x%016llxull\n", what, static_cast<unsigned long long>(digest));
  }
  EXPECT_EQ(digest, recorded) << what << ": 0x" << std::hex << digest;
}

void ExpectMapping(
  vtkPolyData* mesh, const LappedTextureParameters& p, std::uint64_t recorded, const char* what)
{
  const Input in = Prepare(mesh);
  const LappedTextureResult r = ComputeLappedTexture(in.Points.data(), in.View, in.Graph, p);
  EXPECT_EQ(r.CoveredTriangles, in.View.NumberOfTriangles) << what;
  ExpectDigest(Digest(r), recorded, what);
}

} // namespace

TEST(LappedTextureDigest, MarchingCubes)
{
  LappedTextureParameters p;
  p.PatchSize = 8.0;
  auto mc = lumen::test::MakeMarchingCubes(48);
  ExpectMapping(mc, p, 0x62019608189096f3ull, "marching cubes");
  ExpectMapping(lumen::test::Shuffle(mc, 11), p, 0x4d910aa4c82d11b6ull, "shuffled marching cubes");
}

TEST(LappedTextureDigest, BrokenAndTwistedMeshes)
{
  LappedTextureParameters p;
  p.PatchSize = 8.0;
  ExpectMapping(lumen::test::MakeRandomSoup(40, 300, 5), p, 0x23406786f2ea117bull, "random soup");
  p.PatchSize = 1000.0;
  p.MaxStretch = 100.0;
  ExpectMapping(lumen::test::MakeMoebiusStrip(60, 4), p, 0x15911c394b1384f1ull, "Moebius strip");
}

TEST(LappedTextureDigest, SphereWithTheOverlapTestAtEveryStep)
{
  LappedTextureParameters p;
  p.PatchSize = 12.0;
  p.MaxStretch = 1.2;
  p.DeferOverlapTest = false;
  p.Seed = 7;
  ExpectMapping(
    lumen::test::MakeSphere(60), p, 0x487abf04e2bc8922ull, "sphere, test at every step");
}

TEST(LappedTextureDigest, TubeGrownInTwoHalves)
{
  auto tube = lumen::test::MakeTube(100, 400);
  ASSERT_GE(tube->GetNumberOfPolys(), 65536);
  ExpectMapping(tube, LappedTextureParameters(), 0x31a9eef3cfd16806ull, "split tube");
}

TEST(LappedTextureDigest, SplotchLayers)
{
  // As vtkLumenLappedTexture with an alpha mask: the overlays reach the texture square's
  // inscribed circle, 0.5 * 512 / 24 mm from a patch's centre.
  auto tube = lumen::test::MakeTube(120, 120, 10.0, 60.0);
  const LappedTextureParameters p;
  const Input in = Prepare(tube);
  const LappedTextureResult base = ComputeLappedTexture(in.Points.data(), in.View, in.Graph, p);
  ExpectDigest(Digest(base), 0xc1750f0882ce7335ull, "splotch tube, base");
  const double outer = 0.5 * p.TextureWidth / p.TexelsPerMm;
  const SplotchLayers layers =
    ComputeSplotchLayers(in.Points.data(), in.View, in.Graph, base, p, outer);
  EXPECT_GT(layers.Triangle.size(), 0u);
  ExpectDigest(Digest(layers), 0xe0cdaef518927613ull, "splotch tube, layers");
}
