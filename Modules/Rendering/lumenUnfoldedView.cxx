#include "lumenUnfoldedView.h"

#include "lumenError.h"
#include "lumenRayCaster.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkTriangle.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace lumen
{
namespace rendering
{

namespace
{
using Vec3 = std::array<double, 3>;

std::string Format(double value)
{
  std::ostringstream s;
  s << value;
  return s.str();
}

/// The path's frame per sample, in walking order (its first polyline, else point order).
struct Frames
{
  std::vector<Vec3> Origins, Tangents, Normals, Binormals;
  std::vector<double> ArcLengths;
  std::vector<double> Radii; // the path's local lumen radius (0 without a Radius array)
  double LargestRadius = 0.0;
};

Vec3 Tuple(vtkDataArray* array, vtkIdType id)
{
  Vec3 v{ 0.0, 0.0, 0.0 };
  array->GetTuple(id, v.data());
  return v;
}

Frames ReadFrames(vtkPolyData* path)
{
  if (!path || path->GetNumberOfPoints() == 0)
  {
    throw Error("unfolded view: the path has no points");
  }
  vtkPointData* pd = path->GetPointData();
  vtkDataArray* tangents = pd->GetArray("Tangent");
  if (!tangents || tangents->GetNumberOfComponents() != 3)
  {
    throw Error("unfolded view: the path has no 'Tangent' point array of 3 components");
  }
  vtkDataArray* normals = pd->GetArray("Normal") ? pd->GetArray("Normal") : pd->GetArray("Normals");
  vtkDataArray* binormals = pd->GetArray("Binormal");
  vtkDataArray* arcs = pd->GetArray("ArcLength");
  vtkDataArray* radii = pd->GetArray("Radius");
  std::vector<vtkIdType> order;
  if (path->GetLines() && path->GetLines()->GetNumberOfCells() > 0)
  {
    vtkNew<vtkIdList> ids;
    path->GetLines()->GetCellAtId(0, ids);
    order.assign(ids->begin(), ids->end());
  }
  else
  {
    for (vtkIdType i = 0; i < path->GetNumberOfPoints(); ++i)
    {
      order.push_back(i);
    }
  }
  Frames f;
  double arc = 0.0;
  for (size_t i = 0; i < order.size(); ++i)
  {
    const vtkIdType id = order[i];
    Vec3 p;
    path->GetPoint(id, p.data());
    if (i > 0)
    {
      arc += std::sqrt(vtkMath::Distance2BetweenPoints(p.data(), f.Origins.back().data()));
    }
    Vec3 t = Tuple(tangents, id);
    if (vtkMath::Normalize(t.data()) <= 0.0)
    {
      throw Error("unfolded view: path sample " + std::to_string(id) + " has a zero Tangent");
    }
    // The frame's normal made perpendicular to the tangent; any perpendicular when missing.
    Vec3 n = normals && normals->GetNumberOfComponents() == 3 ? Tuple(normals, id) : Vec3{};
    const double along = vtkMath::Dot(n.data(), t.data());
    for (int k = 0; k < 3; ++k)
    {
      n[k] -= along * t[k];
    }
    Vec3 b;
    if (vtkMath::Normalize(n.data()) < 1e-6)
    {
      vtkMath::Perpendiculars(t.data(), n.data(), b.data(), 0.0);
    }
    vtkMath::Cross(t.data(), n.data(), b.data());
    if (binormals && binormals->GetNumberOfComponents() == 3 &&
      vtkMath::Dot(Tuple(binormals, id).data(), b.data()) < 0.0)
    {
      b = { -b[0], -b[1], -b[2] }; // keep the path's handedness
    }
    f.Origins.push_back(p);
    f.Tangents.push_back(t);
    f.Normals.push_back(n);
    f.Binormals.push_back(b);
    f.ArcLengths.push_back(arcs ? arcs->GetComponent(id, 0) : arc);
    f.Radii.push_back(radii ? std::max(0.0, radii->GetComponent(id, 0)) : 0.0);
    f.LargestRadius = std::max(f.LargestRadius, f.Radii.back());
  }
  return f;
}

/// The texture's colour at texture coordinate (u, v), nearest texel, repeating outside [0, 1].
void SampleTexture(vtkImageData* texture, double u, double v, double rgb[3])
{
  int dims[3];
  texture->GetDimensions(dims);
  u -= std::floor(u);
  v -= std::floor(v);
  const int x = std::min(dims[0] - 1, static_cast<int>(u * dims[0]));
  const int y = std::min(dims[1] - 1, static_cast<int>(v * dims[1]));
  const auto* p = static_cast<const unsigned char*>(texture->GetScalarPointer(x, y, 0));
  const int components = texture->GetNumberOfScalarComponents();
  for (int k = 0; k < 3; ++k)
  {
    rgb[k] = p[components >= 3 ? k : 0];
  }
}
} // namespace

void UnfoldedViewParameters::Validate() const
{
  if (this->AngleSamples < 8 || this->AngleSamples > 8192)
  {
    throw ParameterError(
      "angle_samples", "must be in [8, 8192], got " + std::to_string(this->AngleSamples));
  }
  if (!(this->MaximumDistance >= 0.0) || !std::isfinite(this->MaximumDistance))
  {
    throw ParameterError("maximum_distance",
      "must be > 0 mm (or 0 for automatic), got " + Format(this->MaximumDistance));
  }
}

UnfoldedView ComputeUnfoldedView(const RayCaster& caster, vtkPolyData* surface, vtkPolyData* path,
  const UnfoldedViewParameters& parameters, const UnfoldedViewColouring& colouring)
{
  parameters.Validate();
  const Frames frames = ReadFrames(path);
  const vtkIdType cells = surface->GetNumberOfCells();
  if (colouring.Seen && static_cast<vtkIdType>(colouring.Seen->size()) != cells)
  {
    throw Error("unfolded view: " + std::to_string(colouring.Seen->size()) +
      " seen flags for a surface of " + std::to_string(cells) + " cells");
  }
  double reach = parameters.MaximumDistance;
  if (reach <= 0.0)
  {
    reach = frames.LargestRadius > 0.0 ? 4.0 * frames.LargestRadius : surface->GetLength();
  }
  vtkDataArray* tcoords = surface->GetPointData()->GetTCoords();
  vtkImageData* texture =
    tcoords && colouring.Texture && colouring.Texture->GetScalarType() == VTK_UNSIGNED_CHAR
    ? colouring.Texture
    : nullptr;

  UnfoldedView view;
  view.Columns = parameters.AngleSamples;
  view.Rows = static_cast<int>(frames.Origins.size());
  view.Origins = frames.Origins;
  view.Tangents = frames.Tangents;
  view.ArcLengths = frames.ArcLengths;
  const vtkIdType texels = vtkIdType(view.Columns) * view.Rows;
  vtkNew<vtkUnsignedCharArray> colour;
  colour->SetName("Colour");
  colour->SetNumberOfComponents(3);
  colour->SetNumberOfTuples(texels);
  vtkNew<vtkDoubleArray> hits;
  hits->SetName("HitPoint");
  hits->SetNumberOfComponents(3);
  hits->SetNumberOfTuples(texels);
  vtkNew<vtkIdTypeArray> cellIds;
  cellIds->SetName("CellId");
  cellIds->SetNumberOfTuples(texels);
  vtkNew<vtkDoubleArray> distances;
  distances->SetName("Distance");
  distances->SetNumberOfTuples(texels);

  // The surface is only read from here on: GetCell with a cell per thread is safe once built.
  vtkNew<vtkPolyData> mesh;
  mesh->ShallowCopy(surface);
  mesh->BuildCells();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int columns = view.Columns;
  vtkSMPTools::For(0, view.Rows,
    [&](vtkIdType rowBegin, vtkIdType rowEnd)
    {
      vtkNew<vtkIdList> ids;
      for (vtkIdType row = rowBegin; row < rowEnd; ++row)
      {
        const Vec3& o = frames.Origins[row];
        const Vec3& n = frames.Normals[row];
        const Vec3& b = frames.Binormals[row];
        for (int column = 0; column < columns; ++column)
        {
          const vtkIdType texel = row * columns + column;
          const double angle = 2.0 * vtkMath::Pi() * column / columns;
          const double c = std::cos(angle), s = std::sin(angle);
          const Vec3 d{ c * n[0] + s * b[0], c * n[1] + s * b[1], c * n[2] + s * b[2] };
          // Most rays meet the wall near the local radius: a short cast first crosses fewer of
          // the locator's bins; the full reach only when it meets nothing.
          const double shortReach = std::min(reach, 2.0 * frames.Radii[row]);
          double length = shortReach;
          Vec3 x;
          double t = 0.0;
          vtkIdType cell = -1;
          if (shortReach > 0.0)
          {
            const Vec3 near{ o[0] + length * d[0], o[1] + length * d[1], o[2] + length * d[2] };
            cell = caster.Cast(o, near, &x, &t);
          }
          if (cell < 0 && shortReach < reach)
          {
            length = reach;
            const Vec3 to{ o[0] + reach * d[0], o[1] + reach * d[1], o[2] + reach * d[2] };
            cell = caster.Cast(o, to, &x, &t);
          }
          cellIds->SetValue(texel, cell);
          if (cell < 0 || mesh->GetCellType(cell) != VTK_TRIANGLE)
          {
            const unsigned char black[3] = { 0, 0, 0 };
            colour->SetTypedTuple(texel, black);
            hits->SetTuple3(texel, nan, nan, nan);
            distances->SetValue(texel, nan);
            continue;
          }
          hits->SetTuple(texel, x.data());
          distances->SetValue(texel, t * length);
          mesh->GetCellPoints(cell, ids);
          double p[3][3];
          for (int k = 0; k < 3; ++k)
          {
            mesh->GetPoint(ids->GetId(k), p[k]);
          }
          double normal[3];
          vtkTriangle::ComputeNormal(p[0], p[1], p[2], normal);
          // Lambert against the ray; the absolute value so that either winding shades alike.
          const double shade = 0.15 + 0.85 * std::abs(vtkMath::Dot(normal, d.data()));
          double rgb[3] = { 230.0, 160.0, 150.0 }; // mucosa pink without a texture
          if (texture)
          {
            double bary[3];
            vtkTriangle::BarycentricCoords(x.data(), p[0], p[1], p[2], bary);
            double uv[2] = { 0.0, 0.0 };
            for (int k = 0; k < 3; ++k)
            {
              uv[0] += bary[k] * tcoords->GetComponent(ids->GetId(k), 0);
              uv[1] += bary[k] * tcoords->GetComponent(ids->GetId(k), 1);
            }
            SampleTexture(texture, uv[0], uv[1], rgb);
          }
          if (colouring.Seen && !(*colouring.Seen)[cell])
          {
            rgb[0] = 0.5 * rgb[0] + 0.5 * 255.0;
            rgb[1] *= 0.5;
            rgb[2] *= 0.5;
          }
          unsigned char out[3];
          for (int k = 0; k < 3; ++k)
          {
            out[k] = static_cast<unsigned char>(std::min(255.0, std::round(shade * rgb[k])));
          }
          colour->SetTypedTuple(texel, out);
        }
      }
    });
  view.Image = vtkSmartPointer<vtkImageData>::New();
  view.Image->SetDimensions(view.Columns, view.Rows, 1);
  view.Image->GetPointData()->SetScalars(colour);
  view.Image->GetPointData()->AddArray(hits);
  view.Image->GetPointData()->AddArray(cellIds);
  view.Image->GetPointData()->AddArray(distances);
  return view;
}

UnfoldedView ComputeUnfoldedView(vtkPolyData* surface, vtkPolyData* path,
  const UnfoldedViewParameters& parameters, const UnfoldedViewColouring& colouring)
{
  if (!surface || surface->GetNumberOfCells() == 0)
  {
    throw Error("unfolded view: the surface has no triangles");
  }
  const RayCaster caster(surface);
  return ComputeUnfoldedView(caster, surface, path, parameters, colouring);
}

bool TexelPose(const UnfoldedView& view, int column, int row, CameraPose& pose)
{
  if (column < 0 || column >= view.Columns || row < 0 || row >= view.Rows)
  {
    throw ParameterError("texel",
      "(" + std::to_string(column) + ", " + std::to_string(row) + ") is outside the " +
        std::to_string(view.Columns) + " x " + std::to_string(view.Rows) + " image");
  }
  const vtkIdType texel = vtkIdType(row) * view.Columns + column;
  vtkDataArray* hits = view.Image->GetPointData()->GetArray("HitPoint");
  Vec3 hit;
  hits->GetTuple(texel, hit.data());
  if (!std::isfinite(hit[0]))
  {
    return false;
  }
  pose.Position = view.Origins[row];
  pose.FocalPoint = hit;
  pose.ViewUp = view.Tangents[row];
  return true;
}

} // namespace rendering
} // namespace lumen
