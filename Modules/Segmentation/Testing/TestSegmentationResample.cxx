// Optional resampling (resample_mm): the resampling functions keep the physical frame, and a
// segmentation on a coarser isotropic grid comes back onto the input's grid close to the truth.
#include "lumenError.h"
#include "lumenPhantom.h"
#include "lumenSegmentation.h"
#include "lumenSegmentationResample.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace lumen;
using namespace lumen::segmentation;

namespace
{
/// A float ramp v = x + 2y - z (mm) on a grid with a rotated direction.
vtkSmartPointer<vtkImageData> Ramp()
{
  ImageGeometry g;
  g.Size = { 20, 16, 9 };
  g.Spacing = { 0.8, 1.1, 2.5 };
  g.Origin = { -10.0, 4.0, 30.0 };
  g.Direction = { 0, -1, 0, 1, 0, 0, 0, 0, 1 }; // index i runs along +y, j along -x
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(g.Size.data());
  io::SetGeometry(image, g);
  image->AllocateScalars(VTK_FLOAT, 1);
  float* v = static_cast<float*>(image->GetScalarPointer());
  for (int k = 0; k < g.Size[2]; ++k)
    for (int j = 0; j < g.Size[1]; ++j)
      for (int i = 0; i < g.Size[0]; ++i)
      {
        const Eigen::Vector3d p = g.IndexToPhysical(Eigen::Vector3d(i, j, k));
        *v++ = static_cast<float>(p.x() + 2.0 * p.y() - p.z());
      }
  return image;
}
} // namespace

TEST(SegmentationResample, KeepsThePhysicalFrameAndInterpolatesLinearly)
{
  auto ramp = Ramp();
  const ImageGeometry g = io::GetGeometry(ramp);
  auto coarse = ResampleIsotropic(ramp, 2.0, true);
  const ImageGeometry c = io::GetGeometry(coarse);
  EXPECT_EQ(c.Origin, g.Origin);
  EXPECT_EQ(c.Direction, g.Direction);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_DOUBLE_EQ(c.Spacing[a], 2.0);
    // The same box: the last coarse centre lies within one coarse voxel of the last fine one.
    const double fine = (g.Size[a] - 1) * g.Spacing[a];
    const double last = (c.Size[a] - 1) * c.Spacing[a];
    EXPECT_LE(last, fine + 1e-9);
    EXPECT_GT(last, fine - 2.0);
  }
  // A linear function survives linear interpolation wherever the point is inside the grid.
  const float* cv = static_cast<const float*>(coarse->GetScalarPointer());
  for (int k = 0; k < c.Size[2]; ++k)
    for (int j = 0; j < c.Size[1]; ++j)
      for (int i = 0; i < c.Size[0]; ++i)
      {
        const Eigen::Vector3d p = c.IndexToPhysical(Eigen::Vector3d(i, j, k));
        ASSERT_NEAR(*cv++, p.x() + 2.0 * p.y() - p.z(), 1e-3) << i << "," << j << "," << k;
      }
  // And back onto the fine grid: within the coarse grid's box the ramp again.
  auto back = ResampleOntoGrid(coarse, ramp, 1000.0);
  EXPECT_EQ(io::GetGeometry(back).Size, g.Size);
  const float* bv = static_cast<const float*>(back->GetScalarPointer());
  const float* rv = static_cast<const float*>(ramp->GetScalarPointer());
  long long inside = 0;
  for (int k = 0; k < g.Size[2]; ++k)
    for (int j = 0; j < g.Size[1]; ++j)
      for (int i = 0; i < g.Size[0]; ++i)
      {
        const int index[3] = { i, j, k };
        bool within = true;
        for (int a = 0; a < 3; ++a)
        {
          within = within && index[a] * g.Spacing[a] <= (c.Size[a] - 1) * c.Spacing[a] + 1e-9;
        }
        const size_t n =
          i + static_cast<size_t>(g.Size[0]) * (j + static_cast<size_t>(g.Size[1]) * k);
        if (within)
        {
          ASSERT_NEAR(bv[n], rv[n], 1e-3) << i << "," << j << "," << k;
          ++inside;
        }
      }
  EXPECT_GT(inside, g.NumberOfVoxels() / 2);
  EXPECT_THROW(ResampleIsotropic(ramp, 0.0, true), ParameterError);
}

TEST(SegmentationResample, PhantomSegmentedOnACoarserGridComesBackOntoTheInputGrid)
{
  phantom::PhantomParameters pp;
  pp.Size = "small";
  const phantom::Phantom ph = phantom::Generate(pp);
  SegmentationParameters p;
  p.Seeds = SegmentationParameters::SeedsFromJson(ph.Seeds, "seeds.json");
  p.ResampleMm = 3.0;
  const SegmentationResult r = Segment(ph.Volume, p);
  EXPECT_EQ(io::GetGeometry(r.Mask).Size, io::GetGeometry(ph.Volume).Size);
  EXPECT_EQ(io::GetGeometry(r.LevelSet).Spacing, io::GetGeometry(ph.Volume).Spacing);
  const MaskComparison c = CompareMasks(r.Mask, ph.Mask);
  std::cout << "resampled to 3 mm: " << c.ToJson().dump() << std::endl;
  EXPECT_GE(c.Dice, 0.95);
  EXPECT_NEAR(r.Statistics.VolumeMl, c.VolumeMl, 1e-6);
  // The effective parameters say so, and bad values are refused by name.
  EXPECT_EQ(p.ToJson()["resample_mm"], 3.0);
  EXPECT_EQ(SegmentationParameters::FromJson(p.ToJson(), "test").ResampleMm, 3.0);
  SegmentationParameters bad = p;
  bad.ResampleMm = -1.0;
  EXPECT_THROW(bad.Validate(), ParameterError);
  bad.ResampleMm = 50.0;
  EXPECT_THROW(bad.Validate(), ParameterError);
  bad.ResampleMm = 2.0;
  bad.Roi = std::array<int, 6>{ 0, 0, 0, 10, 10, 10 };
  try
  {
    bad.Validate();
    ADD_FAILURE() << "roi with resample_mm accepted";
  }
  catch (const ParameterError& e)
  {
    EXPECT_NE(std::string(e.what()).find("resample_mm"), std::string::npos) << e.what();
  }
}
