#include "lumenMaskPieces.h"

#include "lumenVolumeIO.h"

#include <vtkImageConnectivityFilter.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <cmath>

namespace lumen
{
namespace segmentation
{

MaskPieces::MaskPieces(vtkImageData* mask)
  : Geometry(io::GetGeometry(mask))
{
  vtkNew<vtkImageConnectivityFilter> connectivity;
  connectivity->SetInputData(mask);
  connectivity->SetScalarRange(1, 255);
  connectivity->SetExtractionModeToAllRegions();
  connectivity->SetLabelScalarTypeToInt();
  connectivity->Update();
  const auto* label = static_cast<const int*>(connectivity->GetOutput()->GetScalarPointer());
  this->Labels.assign(label, label + this->Geometry.NumberOfVoxels());
  this->Count = static_cast<int>(connectivity->GetNumberOfExtractedRegions());
}

int MaskPieces::At(const Eigen::Vector3d& p) const
{
  const Eigen::Vector3d x = this->Geometry.PhysicalToIndex(p);
  int best = 0;
  double nearest = 1e300;
  for (int c = -2; c <= 2; ++c)
    for (int b = -2; b <= 2; ++b)
      for (int a = -2; a <= 2; ++a)
      {
        const std::int64_t i = std::lround(x.x()) + a, j = std::lround(x.y()) + b,
                           k = std::lround(x.z()) + c;
        const double d = Eigen::Vector3d(i - x.x(), j - x.y(), k - x.z()).norm();
        if (this->Inside(i, j, k) && d < nearest && this->Labels[this->Index(i, j, k)] != 0)
        {
          nearest = d;
          best = this->Labels[this->Index(i, j, k)];
        }
      }
  return best;
}

/// The two voxels, one of the `joined` pieces and one of the `wanted` ones, nearest each other
/// along a breadth-first search from the joined pieces through the voxels outside the mask, at
/// most `reach` mm from where it started; -1, -1 when none is that near.
std::pair<std::int64_t, std::int64_t> NearestAcross(const MaskPieces& pieces,
  const std::set<int>& joined, const std::set<int>& wanted, double reach, const Progress& progress)
{
  const auto& n = pieces.Geometry.Size;
  const std::int64_t count = pieces.Voxels();
  std::vector<std::int64_t> origin(static_cast<std::size_t>(count), -1);
  std::vector<std::int64_t> queue;
  for (std::int64_t v = 0; v < count; ++v)
  {
    if (joined.count(pieces.Labels[static_cast<std::size_t>(v)]))
    {
      origin[static_cast<std::size_t>(v)] = v;
      queue.push_back(v);
    }
  }
  const std::int64_t step[6] = { 1, -1, n[0], -n[0], std::int64_t(n[0]) * n[1],
    -std::int64_t(n[0]) * n[1] };
  for (std::size_t q = 0; q < queue.size(); ++q)
  {
    if (q % 65536 == 0)
    {
      progress.CheckCancelled();
    }
    const std::int64_t v = queue[q];
    const std::int64_t i = v % n[0], j = (v / n[0]) % n[1], k = v / (std::int64_t(n[0]) * n[1]);
    const bool edge[6] = { i + 1 >= n[0], i == 0, j + 1 >= n[1], j == 0, k + 1 >= n[2], k == 0 };
    for (int s = 0; s < 6; ++s)
    {
      const std::int64_t w = v + step[s];
      if (edge[s] || origin[static_cast<std::size_t>(w)] >= 0)
      {
        continue;
      }
      const std::int64_t from = origin[static_cast<std::size_t>(v)];
      const int label = pieces.Labels[static_cast<std::size_t>(w)];
      if (wanted.count(label))
      {
        return { from, w };
      }
      if (label == 0 && (pieces.Position(w) - pieces.Position(from)).norm() <= reach)
      {
        origin[static_cast<std::size_t>(w)] = from;
        queue.push_back(w);
      }
    }
  }
  return { -1, -1 };
}

} // namespace segmentation
} // namespace lumen
