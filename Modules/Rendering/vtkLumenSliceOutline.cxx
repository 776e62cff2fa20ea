#include "vtkLumenSliceOutline.h"

#include "lumenError.h"

#include <vtkCellArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

vtkStandardNewMacro(vtkLumenSliceOutline);

vtkLumenSliceOutline::vtkLumenSliceOutline()
{
  this->SetNumberOfInputPorts(0);
}

vtkLumenSliceOutline::~vtkLumenSliceOutline() = default;

size_t vtkLumenSliceOutline::SlabOf(double height) const
{
  const double s = std::floor((height - this->Low) / this->Thickness);
  return static_cast<size_t>(std::clamp(s, 0.0, static_cast<double>(this->Slabs.size() - 1)));
}

void vtkLumenSliceOutline::SetSurface(vtkPolyData* surface, const Eigen::Vector3d& axis)
{
  vtkPoints* points = surface ? surface->GetPoints() : nullptr;
  vtkCellArray* polys = surface ? surface->GetPolys() : nullptr;
  if (!points || !polys || polys->GetNumberOfCells() == 0)
  {
    throw lumen::Error("slice view surface: no triangles to outline");
  }
  const vtkIdType n = points->GetNumberOfPoints();
  std::vector<double> height(static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    height[static_cast<size_t>(i)] = axis.dot(Eigen::Vector3d(points->GetPoint(i)));
  }
  const auto [low, high] = std::minmax_element(height.begin(), height.end());
  this->PointType = points->GetDataType();
  this->Low = *low;
  this->Thickness = std::max(1.0, (*high - *low) / 64.0);
  this->Slabs.assign(static_cast<size_t>((*high - *low) / this->Thickness) + 1, Slab{});
  // Each slab's own copy of the points its triangles use (old id -> slab id).
  std::vector<std::unordered_map<vtkIdType, int>> maps(this->Slabs.size());
  const auto add = [&](size_t s, vtkIdType id)
  {
    auto [it, inserted] = maps[s].emplace(id, static_cast<int>(this->Slabs[s].Points.size()));
    if (inserted)
    {
      this->Slabs[s].Points.emplace_back(points->GetPoint(id));
      this->Slabs[s].Heights.push_back(height[static_cast<size_t>(id)]);
    }
    return it->second;
  };
  vtkIdType npts = 0;
  const vtkIdType* ids = nullptr;
  for (polys->InitTraversal(); polys->GetNextCell(npts, ids);)
  {
    for (vtkIdType k = 2; k < npts; ++k) // a fan over the polygon's corners
    {
      const vtkIdType corner[3] = { ids[0], ids[k - 1], ids[k] };
      double lo = height[static_cast<size_t>(corner[0])], hi = lo;
      for (vtkIdType c : { corner[1], corner[2] })
      {
        lo = std::min(lo, height[static_cast<size_t>(c)]);
        hi = std::max(hi, height[static_cast<size_t>(c)]);
      }
      for (size_t s = this->SlabOf(lo); s <= this->SlabOf(hi); ++s)
      {
        this->Slabs[s].Triangles.push_back(
          { add(s, corner[0]), add(s, corner[1]), add(s, corner[2]) });
      }
    }
  }
  this->Modified();
}

void vtkLumenSliceOutline::SetPosition(double position)
{
  if (position != this->Position)
  {
    this->Position = position;
    this->Modified();
  }
}

int vtkLumenSliceOutline::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  vtkNew<vtkPoints> points;
  points->SetDataType(this->PointType); // the surface's precision, as vtkCutter keeps it
  vtkNew<vtkCellArray> lines;
  if (!this->Slabs.empty())
  {
    const Slab& slab = this->Slabs[this->SlabOf(this->Position)];
    const auto cross = [&](int a, int b)
    {
      const double da = slab.Heights[static_cast<size_t>(a)] - this->Position;
      const double db = slab.Heights[static_cast<size_t>(b)] - this->Position;
      const double t = da / (da - db);
      return Eigen::Vector3d(slab.Points[static_cast<size_t>(a)] +
        t * (slab.Points[static_cast<size_t>(b)] - slab.Points[static_cast<size_t>(a)]));
    };
    for (const auto& tri : slab.Triangles)
    {
      // Corners at or above the plane, as vtkTriangle::Contour classifies them.
      bool above[3];
      int count = 0;
      for (int k = 0; k < 3; ++k)
      {
        above[k] = slab.Heights[static_cast<size_t>(tri[static_cast<size_t>(k)])] >= this->Position;
        count += above[k] ? 1 : 0;
      }
      if (count == 0 || count == 3)
      {
        continue;
      }
      // The odd corner out: the segment joins the crossings on its two edges.
      int odd = 0;
      while (above[odd] != (count == 1))
      {
        ++odd;
      }
      const int a = tri[static_cast<size_t>(odd)];
      Eigen::Vector3d p = cross(a, tri[static_cast<size_t>((odd + 1) % 3)]);
      Eigen::Vector3d q = cross(a, tri[static_cast<size_t>((odd + 2) % 3)]);
      if (this->PointType == VTK_FLOAT)
      {
        p = p.cast<float>().cast<double>();
        q = q.cast<float>().cast<double>();
      }
      if (p == q)
      {
        continue; // both ends at one point (a corner on the plane): no segment, as vtkCutter
      }
      const vtkIdType first = points->InsertNextPoint(p.data());
      points->InsertNextPoint(q.data());
      const vtkIdType segment[2] = { first, first + 1 };
      lines->InsertNextCell(2, segment);
    }
  }
  output->SetPoints(points);
  output->SetLines(lines);
  return 1;
}
