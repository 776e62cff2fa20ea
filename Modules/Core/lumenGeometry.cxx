#include "lumenGeometry.h"

#include <Eigen/LU>

namespace lumen
{

Eigen::Matrix3d ImageGeometry::DirectionMatrix() const
{
  Eigen::Matrix3d d;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      d(r, c) = this->Direction[3 * r + c];
    }
  }
  return d;
}

Eigen::Vector3d ImageGeometry::IndexToPhysical(const Eigen::Vector3d& index) const
{
  const Eigen::Vector3d spacing(this->Spacing[0], this->Spacing[1], this->Spacing[2]);
  const Eigen::Vector3d origin(this->Origin[0], this->Origin[1], this->Origin[2]);
  return origin + this->DirectionMatrix() * index.cwiseProduct(spacing);
}

Eigen::Vector3d ImageGeometry::PhysicalToIndex(const Eigen::Vector3d& point) const
{
  const Eigen::Vector3d spacing(this->Spacing[0], this->Spacing[1], this->Spacing[2]);
  const Eigen::Vector3d origin(this->Origin[0], this->Origin[1], this->Origin[2]);
  return (this->DirectionMatrix().inverse() * (point - origin)).cwiseQuotient(spacing);
}

bool ImageGeometry::ContainsIndex(const Eigen::Vector3d& index) const
{
  for (int i = 0; i < 3; ++i)
  {
    if (!(index[i] >= -0.5 && index[i] <= this->Size[i] - 0.5))
    {
      return false;
    }
  }
  return true;
}

bool ImageGeometry::ContainsPhysical(const Eigen::Vector3d& point) const
{
  return this->ContainsIndex(this->PhysicalToIndex(point));
}

Eigen::Vector3d ImageGeometry::UserPointToPhysical(
  const std::array<double, 3>& value, bool isIndex) const
{
  const Eigen::Vector3d v(value[0], value[1], value[2]);
  return isIndex ? this->IndexToPhysical(v) : v;
}

long long ImageGeometry::NumberOfVoxels() const
{
  return static_cast<long long>(this->Size[0]) * this->Size[1] * this->Size[2];
}

} // namespace lumen
