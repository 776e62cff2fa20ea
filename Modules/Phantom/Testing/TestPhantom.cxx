// The generated phantom against its own ground truth: the mask is the analytic lumen, the
// centreline runs inside it, tissues have their values, and the output is reproducible.
#include "lumenError.h"
#include "lumenPhantom.h"
#include "lumenPhantomAnatomy.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <iostream>
#include <map>
#include <memory>
#include <random>

using lumen::phantom::Anatomy;
using lumen::phantom::Phantom;
using lumen::phantom::PhantomParameters;

namespace
{

struct Volume
{
  explicit Volume(vtkImageData* image)
    : Image(image)
  {
    image->GetDimensions(this->Dims);
    image->GetSpacing(this->Spacing);
    image->GetOrigin(this->Origin);
  }
  size_t Index(int i, int j, int k) const
  {
    return (static_cast<size_t>(k) * this->Dims[1] + j) * this->Dims[0] + i;
  }
  Eigen::Vector3d Point(int i, int j, int k) const
  {
    return { this->Origin[0] + i * this->Spacing[0], this->Origin[1] + j * this->Spacing[1],
      this->Origin[2] + k * this->Spacing[2] };
  }
  /// Nearest voxel of a physical point; false outside the grid.
  bool Voxel(const Eigen::Vector3d& p, int ijk[3]) const
  {
    for (int a = 0; a < 3; ++a)
    {
      ijk[a] = static_cast<int>(std::lround((p[a] - this->Origin[a]) / this->Spacing[a]));
      if (ijk[a] < 0 || ijk[a] >= this->Dims[a])
      {
        return false;
      }
    }
    return true;
  }
  size_t Count() const
  {
    return static_cast<size_t>(this->Dims[0]) * this->Dims[1] * this->Dims[2];
  }
  vtkImageData* Image;
  int Dims[3];
  double Spacing[3];
  double Origin[3];
};

const unsigned char* MaskOf(const Phantom& p)
{
  return static_cast<const unsigned char*>(p.Mask->GetScalarPointer());
}

const short* HUOf(const Phantom& p)
{
  return static_cast<const short*>(p.Volume->GetScalarPointer());
}

/// Phantoms are generated once per parameter set and shared by the tests.
const Phantom& Cached(const std::string& size, const std::string& modality = "ct",
  bool fluid = false, double noise = 20.0)
{
  static std::map<std::string, std::unique_ptr<Phantom>> cache;
  const std::string key = size + modality + (fluid ? "f" : "") + std::to_string(noise);
  auto& slot = cache[key];
  if (!slot)
  {
    PhantomParameters p;
    p.Size = size;
    p.Modality = modality;
    p.FluidLevel = fluid;
    p.NoiseHU = noise;
    slot = std::make_unique<Phantom>(lumen::phantom::Generate(p));
  }
  return *slot;
}

Eigen::Vector3d Centre()
{
  const auto& c = lumen::phantom::FieldOfViewCentre;
  return { c[0], c[1], c[2] };
}

} // namespace

TEST(Phantom, GridSizesSpacingAndOrigin)
{
  PhantomParameters p;
  const std::map<std::string, std::array<int, 3>> sizes{ { "small", { 96, 96, 128 } },
    { "medium", { 256, 256, 200 } }, { "large", { 512, 512, 400 } } };
  for (const auto& [size, dims] : sizes)
  {
    p.Size = size;
    const auto grid = lumen::phantom::GetGrid(p);
    EXPECT_EQ(grid.Size, dims) << size;
    EXPECT_GT(grid.Spacing[2], 1.2 * grid.Spacing[0]) << size << ": anisotropic by default";
    EXPECT_NE(grid.Origin[0], 0.0);
    EXPECT_NE(grid.Origin[2], 0.0);
  }
  p.Size = "medium";
  EXPECT_EQ(lumen::phantom::GetGrid(p).Spacing, (std::array<double, 3>{ 0.9, 0.9, 2.0 }));
  p.Spacing = std::array<double, 3>{ 1.0, 1.0, 1.0 };
  const auto grid = lumen::phantom::GetGrid(p);
  EXPECT_EQ(grid.Size, (std::array<int, 3>{ 230, 230, 400 }));
}

TEST(Phantom, MaskVolumeMatchesTheAnalyticVolume)
{
  for (const char* size : { "small", "medium" })
  {
    const Phantom& p = Cached(size);
    const Volume v(p.Mask);
    size_t n = 0;
    for (size_t i = 0; i < v.Count(); ++i)
    {
      n += MaskOf(p)[i] != 0;
    }
    const double ml = n * v.Spacing[0] * v.Spacing[1] * v.Spacing[2] / 1000.0;
    EXPECT_NEAR(ml / p.AnalyticLumenVolumeMl, 1.0, 0.03) << size << ": mask " << ml << " ml";
    // A stomach, an esophagus and a duodenum: several hundred millilitres.
    EXPECT_GT(p.AnalyticLumenVolumeMl, 400.0);
    EXPECT_LT(p.AnalyticLumenVolumeMl, 2000.0);
  }
}

TEST(Phantom, MaskIsExactlyTheAnalyticLumen)
{
  // Random voxels, checked against the slow reference that tries every centreline piece.
  const Phantom& p = Cached("small");
  const Volume v(p.Mask);
  const Anatomy& a = Anatomy::Get();
  std::mt19937 random(5);
  int inside = 0;
  for (int n = 0; n < 40000; ++n)
  {
    const int i = random() % v.Dims[0], j = random() % v.Dims[1], k = random() % v.Dims[2];
    const bool expected = a.Evaluate(v.Point(i, j, k) - Centre()).Distance < 0.0;
    ASSERT_EQ(MaskOf(p)[v.Index(i, j, k)] != 0, expected) << i << "," << j << "," << k;
    inside += expected;
  }
  EXPECT_GT(inside, 100);
}

TEST(Phantom, CentrelineRunsInsideTheLumenAtLeast3mmFromTheWall)
{
  const Phantom& p = Cached("medium");
  const Volume v(p.Mask);
  vtkPolyData* line = p.Centerline;
  ASSERT_EQ(line->GetNumberOfLines(), 1);
  vtkDataArray* radius = line->GetPointData()->GetArray("Radius");
  vtkDataArray* arc = line->GetPointData()->GetArray("ArcLength");
  ASSERT_NE(radius, nullptr);
  ASSERT_NE(arc, nullptr);
  const vtkIdType n = line->GetNumberOfPoints();
  ASSERT_GT(n, 100);
  // From the top of the esophagus (highest) to the end of the duodenum.
  EXPECT_GT(line->GetPoint(0)[2], line->GetPoint(n - 1)[2] + 100.0);
  EXPECT_EQ(arc->GetTuple1(0), 0.0);
  const int reach[3] = { static_cast<int>(std::ceil(3.0 / v.Spacing[0])),
    static_cast<int>(std::ceil(3.0 / v.Spacing[1])),
    static_cast<int>(std::ceil(3.0 / v.Spacing[2])) };
  for (vtkIdType id = 0; id < n; ++id)
  {
    const Eigen::Vector3d c(line->GetPoint(id));
    if (id > 0)
    {
      EXPECT_NEAR(arc->GetTuple1(id) - arc->GetTuple1(id - 1),
        (c - Eigen::Vector3d(line->GetPoint(id - 1))).norm(), 1e-3);
    }
    EXPECT_GE(radius->GetTuple1(id), 3.0);
    int ijk[3];
    ASSERT_TRUE(v.Voxel(c, ijk));
    for (int dk = -reach[2]; dk <= reach[2]; ++dk)
    {
      for (int dj = -reach[1]; dj <= reach[1]; ++dj)
      {
        for (int di = -reach[0]; di <= reach[0]; ++di)
        {
          const int i = ijk[0] + di, j = ijk[1] + dj, k = ijk[2] + dk;
          if ((v.Point(i, j, k) - c).norm() <= 3.0)
          {
            ASSERT_EQ(MaskOf(p)[v.Index(i, j, k)], 1)
              << "voxel " << i << "," << j << "," << k << " within 3 mm of centreline point " << id;
          }
        }
      }
    }
  }
}

TEST(Phantom, DiametersMeasuredFromTheMask)
{
  // Cast rays from the centreline across the mask, perpendicular to the tangent.
  const Phantom& p = Cached("medium");
  const Volume v(p.Mask);
  const Anatomy& a = Anatomy::Get();
  const auto diameter = [&](double s)
  {
    const Eigen::Vector3d c = Centre() + a.Point(s);
    const Eigen::Vector3d t = a.Tangent(s);
    const Eigen::Vector3d u = t.unitOrthogonal();
    const Eigen::Vector3d w = t.cross(u);
    double sum = 0.0;
    constexpr int rays = 24;
    for (int r = 0; r < rays; ++r)
    {
      const double angle = 2.0 * 3.14159265358979 * r / rays;
      const Eigen::Vector3d d = std::cos(angle) * u + std::sin(angle) * w;
      double length = 0.0;
      int ijk[3];
      while (v.Voxel(c + (length + 0.05) * d, ijk) && MaskOf(p)[v.Index(ijk[0], ijk[1], ijk[2])])
      {
        length += 0.05;
      }
      sum += length;
    }
    return 2.0 * sum / rays;
  };
  const auto middle = [&](const char* name)
  {
    const auto& segment = a.GetSegment(name);
    return 0.5 * (segment.Begin + segment.End);
  };
  const double tolerance = 1.5; // the mask's voxels quantise the boundary
  const double esophagus = diameter(middle("esophagus"));
  EXPECT_GE(esophagus, 18.0 - tolerance);
  EXPECT_LE(esophagus, 22.0 + tolerance);
  const double pylorus = diameter(middle("pylorus"));
  EXPECT_GE(pylorus, 8.0 - tolerance);
  EXPECT_LE(pylorus, 12.0 + tolerance);
  const double duodenum = diameter(middle("duodenum"));
  EXPECT_NEAR(duodenum, 25.0, 2.0 + tolerance);
  double stomach = 0.0;
  for (double s = a.GetSegment("fundus").Begin; s < a.GetSegment("antrum").End; s += 5.0)
  {
    stomach = std::max(stomach, diameter(s));
  }
  EXPECT_GE(stomach, 70.0);
  EXPECT_LE(stomach, 100.0 + tolerance);
  std::cout << "diameters (mm): esophagus " << esophagus << ", pylorus " << pylorus << ", duodenum "
            << duodenum << ", stomach max " << stomach << std::endl;
}

TEST(Phantom, LumenIsOneComponentAwayFromTheBorder)
{
  const Phantom& p = Cached("small");
  const Volume v(p.Mask);
  const unsigned char* mask = MaskOf(p);
  size_t total = 0;
  for (int k = 0; k < v.Dims[2]; ++k)
  {
    for (int j = 0; j < v.Dims[1]; ++j)
    {
      for (int i = 0; i < v.Dims[0]; ++i)
      {
        if (mask[v.Index(i, j, k)])
        {
          ++total;
          const bool border = i == 0 || j == 0 || k == 0 || i == v.Dims[0] - 1 ||
            j == v.Dims[1] - 1 || k == v.Dims[2] - 1;
          ASSERT_FALSE(border) << "lumen touches the border at " << i << "," << j << "," << k;
        }
      }
    }
  }
  // Flood fill (6-connected) from the start seed.
  const auto& start = p.Seeds["start"]["index"];
  std::vector<unsigned char> seen(v.Count(), 0);
  std::deque<std::array<int, 3>> queue{ { start[0].get<int>(), start[1].get<int>(),
    start[2].get<int>() } };
  ASSERT_EQ(mask[v.Index(queue[0][0], queue[0][1], queue[0][2])], 1);
  seen[v.Index(queue[0][0], queue[0][1], queue[0][2])] = 1;
  size_t reached = 0;
  const int steps[6][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 },
    { 0, 0, -1 } };
  while (!queue.empty())
  {
    const auto q = queue.front();
    queue.pop_front();
    ++reached;
    for (const auto& step : steps)
    {
      const int i = q[0] + step[0], j = q[1] + step[1], k = q[2] + step[2];
      const size_t index = v.Index(i, j, k); // never outside: the lumen keeps off the border
      if (mask[index] && !seen[index])
      {
        seen[index] = 1;
        queue.push_back({ i, j, k });
      }
    }
  }
  EXPECT_EQ(reached, total);
  // The end seed is reached too.
  const auto& end = p.Seeds["end"]["index"];
  EXPECT_EQ(seen[v.Index(end[0], end[1], end[2])], 1);
}

TEST(Phantom, TissueValues)
{
  const Phantom& p = Cached("medium");
  const Volume v(p.Volume);
  const Anatomy& a = Anatomy::Get();
  const auto& body = a.GetBody();
  double lumen = 0.0, wall = 0.0, fat = 0.0;
  long nLumen = 0, nWall = 0, nFat = 0;
  std::mt19937 random(11);
  for (int n = 0; n < 400000; ++n)
  {
    const int i = random() % v.Dims[0], j = random() % v.Dims[1], k = random() % v.Dims[2];
    const double d = a.Evaluate(v.Point(i, j, k) - Centre()).Distance;
    const double hu = HUOf(p)[v.Index(i, j, k)];
    if (d < -3.0)
    {
      lumen += hu;
      ++nLumen;
      EXPECT_EQ(MaskOf(p)[v.Index(i, j, k)], 1);
    }
    else if (d > 1.5 && d < body.WallThickness - 1.5)
    {
      wall += hu;
      ++nWall;
    }
    else if (d > body.WallThickness + 1.5 && d < body.WallThickness + body.FatThickness - 1.5)
    {
      fat += hu;
      ++nFat;
    }
  }
  ASSERT_GT(nLumen, 1000);
  ASSERT_GT(nWall, 100);
  ASSERT_GT(nFat, 100);
  EXPECT_NEAR(lumen / nLumen, -1000.0, 5.0);
  EXPECT_NEAR(wall / nWall, 40.0, 8.0);
  EXPECT_NEAR(fat / nFat, -100.0, 8.0);
  // Noise: the lumen's spread is the requested sigma (clamping at -1024 is not reached).
  double sq = 0.0;
  long count = 0;
  for (size_t i = 0; i < v.Count(); i += 7)
  {
    if (MaskOf(p)[i] && HUOf(p)[i] < -900)
    {
      sq += (HUOf(p)[i] + 1000.0) * (HUOf(p)[i] + 1000.0);
      ++count;
    }
  }
  EXPECT_NEAR(std::sqrt(sq / count), 20.0, 3.0);
  // Vertebrae: the brightest tissue, behind the esophagus.
  short maximum = -32768;
  for (size_t i = 0; i < v.Count(); ++i)
  {
    maximum = std::max(maximum, HUOf(p)[i]);
  }
  EXPECT_GT(maximum, 650);
}

TEST(Phantom, SameSeedSameBytesOtherSeedOtherBytes)
{
  PhantomParameters p;
  p.Seed = 3;
  const Phantom a = lumen::phantom::Generate(p);
  const Phantom b = lumen::phantom::Generate(p);
  p.Seed = 4;
  const Phantom c = lumen::phantom::Generate(p);
  const size_t bytes = Volume(a.Volume).Count() * sizeof(short);
  EXPECT_EQ(std::memcmp(a.Volume->GetScalarPointer(), b.Volume->GetScalarPointer(), bytes), 0);
  EXPECT_NE(std::memcmp(a.Volume->GetScalarPointer(), c.Volume->GetScalarPointer(), bytes), 0);
  // The ground truth does not depend on the noise.
  EXPECT_EQ(std::memcmp(a.Mask->GetScalarPointer(), c.Mask->GetScalarPointer(), bytes / 2), 0);
  EXPECT_EQ(a.Seeds, c.Seeds);
}

TEST(Phantom, FluidLevelFillsTheBackOfTheStomach)
{
  const Phantom& dry = Cached("medium", "ct", false, 0.0);
  const Phantom& wet = Cached("medium", "ct", true, 0.0);
  const Volume v(wet.Volume);
  const size_t bytes = v.Count();
  EXPECT_EQ(std::memcmp(dry.Mask->GetScalarPointer(), wet.Mask->GetScalarPointer(), bytes), 0)
    << "fluid still counts as lumen";
  const Anatomy& a = Anatomy::Get();
  const double level = a.GetFluidLevelY();
  long below = 0, above = 0;
  for (int k = 0; k < v.Dims[2]; k += 2)
  {
    for (int j = 0; j < v.Dims[1]; ++j)
    {
      for (int i = 0; i < v.Dims[0]; ++i)
      {
        const size_t index = v.Index(i, j, k);
        if (!MaskOf(wet)[index])
        {
          continue;
        }
        const Eigen::Vector3d x = v.Point(i, j, k) - Centre();
        const auto at = a.Evaluate(x);
        if (at.Distance > -2.0 || !a.IsStomach(at.S))
        {
          continue;
        }
        if (x.y() > level + 1.0)
        {
          ++below;
          ASSERT_NEAR(HUOf(wet)[index], 10, 1) << i << "," << j << "," << k;
        }
        else if (x.y() < level - 1.0)
        {
          ++above;
          ASSERT_EQ(HUOf(wet)[index], -1000) << i << "," << j << "," << k;
        }
      }
    }
  }
  EXPECT_GT(below, 1000);
  EXPECT_GT(above, 1000);
}

TEST(Phantom, FluidLevelAddsASeedInTheFluid)
{
  const Phantom& dry = Cached("small", "ct", false, 20.0);
  const Phantom& wet = Cached("small", "ct", true, 20.0);
  auto named = [](const Phantom& p) -> const lumen::Json*
  {
    for (const auto& seed : p.Seeds["seeds"])
    {
      if (seed["name"] == "gastric fluid")
      {
        return &seed;
      }
    }
    return nullptr;
  };
  EXPECT_EQ(named(dry), nullptr);
  const lumen::Json* seed = named(wet);
  ASSERT_NE(seed, nullptr) << wet.Seeds.dump(2);
  EXPECT_EQ(wet.Seeds["seeds"].size(), dry.Seeds["seeds"].size() + 1);
  const Anatomy& a = Anatomy::Get();
  const Eigen::Vector3d point((*seed)["point"][0], (*seed)["point"][1], (*seed)["point"][2]);
  const double radius = (*seed)["radius"].get<double>();
  EXPECT_GE(radius, 4.0);
  // The whole bubble is lumen, in the stomach, below the fluid's surface.
  const auto at = a.Evaluate(point - Centre());
  EXPECT_LT(at.Distance, -radius);
  EXPECT_TRUE(a.IsStomach(at.S));
  EXPECT_GT((point - Centre()).y() - a.GetFluidLevelY(), radius);
  const Volume v(wet.Volume);
  const auto& index = (*seed)["index"];
  EXPECT_NEAR(HUOf(wet)[v.Index(index[0], index[1], index[2])], 10.0, 80.0);
}

TEST(Phantom, ColourModalityLooksLikeACryosection)
{
  const Phantom& p = Cached("small", "rgb");
  ASSERT_EQ(p.Volume->GetNumberOfScalarComponents(), 3);
  ASSERT_EQ(p.Volume->GetScalarType(), VTK_UNSIGNED_CHAR);
  const Volume v(p.Volume);
  const auto* rgb = static_cast<const unsigned char*>(p.Volume->GetScalarPointer());
  const Anatomy& a = Anatomy::Get();
  double mucosa[3] = { 0, 0, 0 }, fat[3] = { 0, 0, 0 }, lumen[3] = { 0, 0, 0 };
  long nMucosa = 0, nFat = 0, nLumen = 0;
  const auto& body = a.GetBody();
  for (int k = 0; k < v.Dims[2]; ++k)
  {
    for (int j = 0; j < v.Dims[1]; ++j)
    {
      for (int i = 0; i < v.Dims[0]; ++i)
      {
        const double d = a.Evaluate(v.Point(i, j, k) - Centre()).Distance;
        const size_t index = v.Index(i, j, k);
        double* sum = nullptr;
        if (d > 0.0 && d < body.MucosaThickness)
        {
          sum = mucosa;
          ++nMucosa;
        }
        else if (d > body.WallThickness + 2.0 && d < body.WallThickness + body.FatThickness - 2.0)
        {
          sum = fat;
          ++nFat;
        }
        else if (d < -4.0)
        {
          sum = lumen;
          ++nLumen;
        }
        for (int c = 0; sum && c < 3; ++c)
        {
          sum[c] += rgb[3 * index + c];
        }
      }
    }
  }
  ASSERT_GT(nMucosa, 100);
  ASSERT_GT(nFat, 100);
  ASSERT_GT(nLumen, 100);
  // Pinkish mucosa: red above green and blue (partial volume with the gel included).
  EXPECT_GT(mucosa[0] / nMucosa, mucosa[1] / nMucosa + 20.0);
  EXPECT_GT(mucosa[0] / nMucosa, mucosa[2] / nMucosa + 20.0);
  // Yellow fat: red and green well above blue.
  EXPECT_GT(fat[1] / nFat, fat[2] / nFat + 40.0);
  EXPECT_GT(fat[0] / nFat, fat[2] / nFat + 40.0);
  // Dark blue-grey gel in the lumen.
  EXPECT_LT(lumen[0] / nLumen, 90.0);
  EXPECT_GT(lumen[2] / nLumen, lumen[0] / nLumen);
}

TEST(Phantom, SmallGeneratesQuickly)
{
  PhantomParameters p;
  const auto start = std::chrono::steady_clock::now();
  const Phantom phantom = lumen::phantom::Generate(p);
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "small phantom generated in " << seconds << " s" << std::endl;
  EXPECT_LT(seconds, 10.0);
  EXPECT_EQ(phantom.Volume->GetDimensions()[2], 128);
}

TEST(Phantom, SeedsAreInsideTheirSegments)
{
  const Phantom& p = Cached("small");
  const Volume v(p.Mask);
  const Anatomy& a = Anatomy::Get();
  const auto& seeds = p.Seeds["seeds"];
  ASSERT_GE(seeds.size(), 4u);
  std::vector<std::string> names;
  for (const auto& seed : seeds)
  {
    names.push_back(seed["name"]);
    const Eigen::Vector3d point(seed["point"][0], seed["point"][1], seed["point"][2]);
    // A ball of the given radius around the seed is lumen.
    EXPECT_LT(a.Evaluate(point - Centre()).Distance, -seed["radius"].get<double>() + 1e-6);
    EXPECT_GE(seed["radius"].get<double>(), 4.0);
    const auto& index = seed["index"];
    EXPECT_EQ(MaskOf(p)[v.Index(index[0], index[1], index[2])], 1) << seed.dump();
  }
  for (const char* name : { "esophagus", "stomach body", "antrum", "duodenum" })
  {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  EXPECT_EQ(p.Seeds["start"]["arc_length"], 0.0);
  EXPECT_GT(p.Seeds["start"]["point"][2].get<double>(), p.Seeds["end"]["point"][2].get<double>());
  ASSERT_EQ(p.Seeds["segments"].size(), a.GetSegments().size());
  EXPECT_EQ(p.Seeds["segments"][0]["name"], "esophagus");
  EXPECT_EQ(p.Seeds["segments"].back()["name"], "duodenum");
}

TEST(Phantom, CancelStopsGeneration)
{
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  int reports = 0;
  lumen::Progress progress(
    [&](double fraction, const std::string&)
    {
      ++reports;
      if (fraction > 0.3)
      {
        *cancel = true;
      }
    },
    cancel);
  EXPECT_THROW(lumen::phantom::Generate(PhantomParameters(), progress), lumen::CancelledError);
  EXPECT_GT(reports, 3);
}

TEST(PhantomParameters, ValidateNamesTheParameter)
{
  const auto expectError = [](const PhantomParameters& p, const std::string& needle)
  {
    try
    {
      p.Validate();
      ADD_FAILURE() << "no error for " << p.ToJson().dump();
    }
    catch (const lumen::ParameterError& e)
    {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  PhantomParameters p;
  EXPECT_NO_THROW(p.Validate());
  p.Size = "huge";
  expectError(p, "size");
  p = PhantomParameters();
  p.Modality = "mri";
  expectError(p, "modality");
  p = PhantomParameters();
  p.NoiseHU = -1.0;
  expectError(p, "noise");
  p.NoiseHU = std::nan("");
  expectError(p, "noise");
  p = PhantomParameters();
  p.Spacing = std::array<double, 3>{ 0.0, 1.0, 1.0 };
  expectError(p, "spacing");
  p.Spacing = std::array<double, 3>{ 1.0, 1.0, INFINITY };
  expectError(p, "spacing");
  p.Spacing = std::array<double, 3>{ 0.1, 0.1, 0.2 }; // 2304 x 2304 x 2000: too many voxels
  expectError(p, "voxels");
  EXPECT_THROW(lumen::phantom::Generate(p), lumen::ParameterError);
}

TEST(PhantomParameters, JsonRoundTripAndStrictReading)
{
  PhantomParameters p;
  p.Size = "medium";
  p.Modality = "rgb";
  p.Seed = 42;
  p.NoiseHU = 7.5;
  p.Spacing = std::array<double, 3>{ 1.0, 1.0, 2.5 };
  p.FluidLevel = true;
  const PhantomParameters q = PhantomParameters::FromJson(p.ToJson(), "test");
  EXPECT_EQ(q.ToJson(), p.ToJson());
  EXPECT_EQ(q.Seed, 42u);
  ASSERT_TRUE(q.Spacing);
  EXPECT_EQ((*q.Spacing)[2], 2.5);
  EXPECT_FALSE(PhantomParameters::FromJson(PhantomParameters().ToJson(), "test").Spacing);

  const auto expectError = [](const char* text, const std::string& needle)
  {
    try
    {
      PhantomParameters::FromJson(lumen::Json::parse(text), "phantom.json");
      ADD_FAILURE() << "no error for " << text;
    }
    catch (const lumen::ParameterError& e)
    {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("phantom.json"), std::string::npos) << e.what();
    }
  };
  expectError(R"({"colour": "blue"})", "colour");
  expectError(R"({"size": 3})", "size");
  expectError(R"({"size": "huge"})", "size");
  expectError(R"({"seed": -1})", "seed");
  expectError(R"({"seed": 1.5})", "seed");
  expectError(R"({"seed": 99999999999})", "seed");
  expectError(R"({"noise": "loud"})", "noise");
  expectError(R"({"noise": -3})", "noise");
  expectError(R"({"spacing": [1, 2]})", "spacing");
  expectError(R"({"spacing": [1, 2, -1]})", "spacing");
  expectError(R"({"fluid_level": "yes"})", "fluid_level");
  expectError(R"([1, 2])", "object");
}
