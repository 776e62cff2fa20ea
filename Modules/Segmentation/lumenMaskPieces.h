// The 6-connected pieces of a mask (as a front grows) and the gap between two sets of them: what
// the joining of the pieces the seeds lie in (lumenSegmentationJoin.cxx) and the path stage's
// message on a lumen in pieces (lumenPipeline.cxx) look at.
#ifndef lumenMaskPieces_h
#define lumenMaskPieces_h

#include "lumenGeometry.h"
#include "lumenProgress.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

class vtkImageData;

namespace lumen
{
namespace segmentation
{

/// The mask's 6-connected pieces (labels 1, 2, ...; 0 outside) on its grid.
class MaskPieces
{
public:
  explicit MaskPieces(vtkImageData* mask);

  const ImageGeometry Geometry;
  std::vector<int> Labels; ///< per voxel, x fastest
  int Count = 0;           ///< pieces

  std::int64_t Voxels() const { return static_cast<std::int64_t>(this->Labels.size()); }

  /// The piece at a point: its voxel's, else the nearest mask voxel's within two voxels; 0: none.
  int At(const Eigen::Vector3d& p) const;

  bool Inside(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    const auto& n = this->Geometry.Size;
    return i >= 0 && j >= 0 && k >= 0 && i < n[0] && j < n[1] && k < n[2];
  }

  std::size_t Index(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    const auto& n = this->Geometry.Size;
    return static_cast<std::size_t>(i + n[0] * (j + n[1] * k));
  }

  Eigen::Vector3d Position(std::int64_t v) const
  {
    const auto& n = this->Geometry.Size;
    return this->Geometry.IndexToPhysical(Eigen::Vector3d(static_cast<double>(v % n[0]),
      static_cast<double>((v / n[0]) % n[1]), static_cast<double>(v / (n[0] * n[1]))));
  }
};

/// The two voxels, one of the `joined` pieces and one of the `wanted` ones, nearest each other
/// along a breadth-first search from the joined pieces through the voxels outside the mask, at
/// most `reach` mm from where it started; -1, -1 when none is that near.
std::pair<std::int64_t, std::int64_t> NearestAcross(const MaskPieces& pieces,
  const std::set<int>& joined, const std::set<int>& wanted, double reach, const Progress& progress);

} // namespace segmentation
} // namespace lumen

#endif
