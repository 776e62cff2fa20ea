// Mask agreement as segmentation papers report it: Dice, Jaccard, volume difference, and the
// symmetric surface distances (mean and 95th percentile) between the two masks' boundary voxels
// in mm, found with VTK's static point locator.
#include "lumenError.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace lumen
{
namespace segmentation
{

namespace
{
std::vector<unsigned char> Binary(vtkImageData* image, const char* what, const Progress& progress)
{
  vtkDataArray* scalars = image ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars || scalars->GetNumberOfComponents() != 1)
  {
    throw Error(
      std::string("mask comparison: the ") + what + " is not a scalar (one-component) image");
  }
  const vtkIdType n = scalars->GetNumberOfTuples();
  std::vector<unsigned char> out(static_cast<size_t>(n));
  constexpr vtkIdType Block = 1 << 20;
  for (vtkIdType begin = 0; begin < n; begin += Block)
  {
    progress.Report(static_cast<double>(begin) / n);
    const vtkIdType end = std::min(n, begin + Block);
    for (vtkIdType i = begin; i < end; ++i)
    {
      out[i] = scalars->GetComponent(i, 0) != 0.0 ? 1 : 0;
    }
  }
  return out;
}

/// Physical points of the boundary voxels (inside, with a 6-neighbour outside or on the edge).
vtkSmartPointer<vtkPoints> Boundary(
  const std::vector<unsigned char>& m, const ImageGeometry& g, const Progress& progress)
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  const int nx = g.Size[0], ny = g.Size[1], nz = g.Size[2];
  auto at = [&](int i, int j, int k)
  { return m[i + static_cast<size_t>(nx) * (j + static_cast<size_t>(ny) * k)]; };
  for (int k = 0; k < nz; ++k)
  {
    progress.Report(static_cast<double>(k) / nz);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        if (!at(i, j, k))
        {
          continue;
        }
        const bool edge = i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1;
        if (edge || !at(i - 1, j, k) || !at(i + 1, j, k) || !at(i, j - 1, k) || !at(i, j + 1, k) ||
          !at(i, j, k - 1) || !at(i, j, k + 1))
        {
          const Eigen::Vector3d p = g.IndexToPhysical(Eigen::Vector3d(i, j, k));
          points->InsertNextPoint(p.data());
        }
      }
  }
  return points;
}

void Distances(vtkPoints* from, vtkPoints* to, std::vector<double>& out, const Progress& progress)
{
  vtkNew<vtkPolyData> target;
  target->SetPoints(to);
  vtkNew<vtkStaticPointLocator> locator;
  locator->SetDataSet(target);
  locator->BuildLocator();
  double p[3], q[3];
  const vtkIdType n = from->GetNumberOfPoints();
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (i % 4096 == 0)
    {
      progress.Report(static_cast<double>(i) / n);
    }
    from->GetPoint(i, p);
    to->GetPoint(locator->FindClosestPoint(p), q);
    out.push_back(std::sqrt(vtkMath::Distance2BetweenPoints(p, q)));
  }
}
} // namespace

MaskComparison CompareMasks(vtkImageData* mask, vtkImageData* truth, const Progress& progress)
{
  if (!mask || !truth)
  {
    throw Error("mask comparison: a mask is missing");
  }
  const ImageGeometry a = io::GetGeometry(mask);
  const ImageGeometry b = io::GetGeometry(truth);
  bool same = a.Size == b.Size;
  for (int i = 0; i < 3 && same; ++i)
  {
    same = std::abs(a.Spacing[i] - b.Spacing[i]) <= 1e-4 * std::abs(b.Spacing[i]) &&
      std::abs(a.Origin[i] - b.Origin[i]) <= 1e-3 * std::max(1.0, b.Spacing[i]);
  }
  for (int i = 0; i < 9 && same; ++i)
  {
    same = std::abs(a.Direction[i] - b.Direction[i]) <= 1e-4;
  }
  if (!same)
  {
    std::ostringstream s;
    s << "mask comparison: the masks are on different grids (" << a.Size[0] << " x " << a.Size[1]
      << " x " << a.Size[2] << " vs " << b.Size[0] << " x " << b.Size[1] << " x " << b.Size[2]
      << ", or different spacing, origin or direction)";
    throw Error(s.str());
  }
  const auto m = Binary(mask, "mask", progress.Sub(0.0, 0.15));
  const auto t = Binary(truth, "truth", progress.Sub(0.15, 0.3));
  long long nm = 0, nt = 0, both = 0;
  for (size_t i = 0; i < m.size(); ++i)
  {
    nm += m[i];
    nt += t[i];
    both += m[i] & t[i];
  }
  MaskComparison c;
  const double voxelMl = a.Spacing[0] * a.Spacing[1] * a.Spacing[2] / 1000.0;
  c.VolumeMl = nm * voxelMl;
  c.TruthVolumeMl = nt * voxelMl;
  c.Dice = (nm + nt) > 0 ? 2.0 * both / static_cast<double>(nm + nt) : 1.0;
  c.Jaccard = (nm + nt - both) > 0 ? both / static_cast<double>(nm + nt - both) : 1.0;
  c.VolumeDifferencePercent =
    nt > 0 ? 100.0 * (nm - nt) / static_cast<double>(nt) : std::numeric_limits<double>::quiet_NaN();
  if (nm == 0 || nt == 0)
  {
    c.MeanSurfaceDistanceMm = std::numeric_limits<double>::quiet_NaN();
    c.Hausdorff95Mm = std::numeric_limits<double>::quiet_NaN();
    return c;
  }
  auto pm = Boundary(m, a, progress.Sub(0.3, 0.45));
  auto pt = Boundary(t, a, progress.Sub(0.45, 0.6));
  std::vector<double> d;
  d.reserve(pm->GetNumberOfPoints() + pt->GetNumberOfPoints());
  Distances(pm, pt, d, progress.Sub(0.6, 0.8));
  Distances(pt, pm, d, progress.Sub(0.8, 1.0));
  double sum = 0.0;
  for (double v : d)
  {
    sum += v;
  }
  c.MeanSurfaceDistanceMm = sum / d.size();
  const size_t k = std::min(d.size() - 1, static_cast<size_t>(std::ceil(0.95 * d.size())) - 1);
  std::nth_element(d.begin(), d.begin() + k, d.end());
  c.Hausdorff95Mm = d[k];
  return c;
}

Json MaskComparison::ToJson() const
{
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  return { { "dice", this->Dice }, { "jaccard", this->Jaccard }, { "volume_ml", this->VolumeMl },
    { "truth_volume_ml", this->TruthVolumeMl },
    { "volume_difference_percent", number(this->VolumeDifferencePercent) },
    { "mean_surface_distance_mm", number(this->MeanSurfaceDistanceMm) },
    { "hausdorff95_mm", number(this->Hausdorff95Mm) } };
}

} // namespace segmentation
} // namespace lumen
