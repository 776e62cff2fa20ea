// The physical frame of a volume: size, spacing, origin and direction, as ITK defines them (LPS,
// millimetres). Every mesh and path Lumen makes lives in this frame, so it overlays the image it
// came from. Points given as voxel indices are converted here.
#ifndef lumenGeometry_h
#define lumenGeometry_h

#include <Eigen/Core>

#include <array>

namespace lumen
{

struct ImageGeometry
{
  std::array<int, 3> Size{ 0, 0, 0 };
  std::array<double, 3> Spacing{ 1.0, 1.0, 1.0 };
  std::array<double, 3> Origin{ 0.0, 0.0, 0.0 };
  /// Row-major 3x3: column j is the physical direction of index axis j.
  std::array<double, 9> Direction{ 1, 0, 0, 0, 1, 0, 0, 0, 1 };

  Eigen::Matrix3d DirectionMatrix() const;
  /// Physical point (mm) of a (continuous) voxel index.
  Eigen::Vector3d IndexToPhysical(const Eigen::Vector3d& index) const;
  /// Continuous voxel index of a physical point (mm).
  Eigen::Vector3d PhysicalToIndex(const Eigen::Vector3d& point) const;
  /// True when the continuous index lies within the voxel centres' box (half a voxel of margin).
  bool ContainsIndex(const Eigen::Vector3d& index) const;
  bool ContainsPhysical(const Eigen::Vector3d& point) const;
  /// A point the user typed: physical (mm) as it is, or a voxel index when `isIndex` (the
  /// `--index` flag of the CLI), converted to mm.
  Eigen::Vector3d UserPointToPhysical(const std::array<double, 3>& value, bool isIndex) const;
  long long NumberOfVoxels() const;
};

} // namespace lumen

#endif
