// The partial-volume step (lumenPartialVolume.h) on a ball of air with partial volume at its
// wall, as a CT phantom draws it: a voxel's value is the mix of air (-1000 HU) and wall (+40 HU)
// by the fraction of it inside the ball, so a voxel is half air exactly where its centre lies on
// the ball's surface. A front from a bound near air (-930 HU) stops a voxel short of that; the
// step must put every voxel whose centre is inside the ball in, and every other one out.
#include "lumenPartialVolume.h"

#include <vtkImageData.h>
#include <vtkNew.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace
{
constexpr int N = 40;
constexpr double Radius = 10.3;
constexpr double Wall = 1.5;

double DistanceFromCentre(int i, int j, int k)
{
  const double c = 0.5 * (N - 1);
  return std::sqrt((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c));
}

/// Air inside, wall in a shell, lung parenchyma (-850 HU) beyond, each blended over one voxel.
double Value(double d)
{
  const double air = std::clamp(0.5 - (d - Radius), 0.0, 1.0);
  const double lung = std::clamp(0.5 + (d - Radius - Wall), 0.0, 1.0);
  return -1000.0 * air - 850.0 * lung + 40.0 * (1.0 - air - lung);
}
} // namespace

TEST(PartialVolume, FrontMovesToTheHalfWayValueWithinOneVoxel)
{
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(N, N, N);
  volume->AllocateScalars(VTK_FLOAT, 1);
  vtkNew<vtkImageData> mask;
  mask->SetDimensions(N, N, N);
  mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  vtkNew<vtkImageData> levelSet;
  levelSet->SetDimensions(N, N, N);
  levelSet->AllocateScalars(VTK_FLOAT, 1);
  auto* v = static_cast<float*>(volume->GetScalarPointer());
  auto* m = static_cast<unsigned char*>(mask->GetScalarPointer());
  auto* phi = static_cast<float*>(levelSet->GetScalarPointer());
  long long converged = 0, truth = 0;
  for (int k = 0; k < N; ++k)
  {
    for (int j = 0; j < N; ++j)
    {
      for (int i = 0; i < N; ++i)
      {
        const int at = i + N * (j + N * k);
        const double d = DistanceFromCentre(i, j, k);
        v[at] = static_cast<float>(Value(d));
        m[at] = Value(d) < -930.0 ? 1 : 0;
        phi[at] = m[at] ? -1.0f : 1.0f;
        converged += m[at];
        truth += d < Radius ? 1 : 0;
      }
    }
  }
  ASSERT_LT(converged, truth); // the bound's front lies inside the edge
  const auto change =
    lumen::segmentation::detail::MoveFrontToHalfWay(volume, mask, levelSet, 100.0, 2);
  EXPECT_EQ(change.LumenValue, -1000.0);
  EXPECT_EQ(change.Removed, 0);
  EXPECT_EQ(change.Added, truth - converged);
  int wrong = 0;
  for (int k = 0; k < N; ++k)
  {
    for (int j = 0; j < N; ++j)
    {
      for (int i = 0; i < N; ++i)
      {
        const int at = i + N * (j + N * k);
        const bool in = DistanceFromCentre(i, j, k) < Radius;
        wrong += (m[at] == 1) != in;
        EXPECT_EQ(phi[at] < 0.0f, m[at] == 1);
      }
    }
  }
  EXPECT_EQ(wrong, 0);
}

TEST(PartialVolume, NoWallNoChange)
{
  // A front inside uniform air: no wall within two voxels, nothing moves.
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(12, 12, 12);
  volume->AllocateScalars(VTK_SHORT, 1);
  vtkNew<vtkImageData> mask;
  mask->SetDimensions(12, 12, 12);
  mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* v = static_cast<short*>(volume->GetScalarPointer());
  auto* m = static_cast<unsigned char*>(mask->GetScalarPointer());
  for (int at = 0; at < 12 * 12 * 12; ++at)
  {
    v[at] = static_cast<short>(-1000 + (at % 7) * 5); // air with a little noise
    const int i = at % 12, j = (at / 12) % 12, k = at / 144;
    m[at] = i >= 4 && i < 8 && j >= 4 && j < 8 && k >= 4 && k < 8 ? 1 : 0;
  }
  const auto change =
    lumen::segmentation::detail::MoveFrontToHalfWay(volume, mask, nullptr, 100.0, 2);
  EXPECT_EQ(change.Added, 0);
  EXPECT_EQ(change.Removed, 0);
}
