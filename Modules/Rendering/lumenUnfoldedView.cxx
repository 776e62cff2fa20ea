#include "lumenUnfoldedView.h"

#include "lumenError.h"
#include "lumenParse.h"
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
/// The colour of a texel from the wall it meets: Lambert against the ray (the absolute value,
/// so either winding shades alike), the texture at the hit when there is one, red where unseen.
struct TexelShading
{
  vtkPolyData* Mesh = nullptr;
  vtkDataArray* TCoords = nullptr;
  vtkImageData* Texture = nullptr;
  const std::vector<unsigned char>* Seen = nullptr;

  void Shade(
    vtkIdType cell, const Vec3& x, const Vec3& d, vtkIdList* ids, unsigned char out[3]) const
  {
    this->Mesh->GetCellPoints(cell, ids);
    double p[3][3];
    for (int k = 0; k < 3; ++k)
    {
      this->Mesh->GetPoint(ids->GetId(k), p[k]);
    }
    double normal[3];
    vtkTriangle::ComputeNormal(p[0], p[1], p[2], normal);
    const double shade = 0.15 + 0.85 * std::abs(vtkMath::Dot(normal, d.data()));
    double rgb[3] = { 230.0, 160.0, 150.0 }; // mucosa pink without a texture
    if (this->Texture)
    {
      double bary[3];
      double hit[3] = { x[0], x[1], x[2] };
      vtkTriangle::BarycentricCoords(hit, p[0], p[1], p[2], bary);
      double uv[2] = { 0.0, 0.0 };
      for (int k = 0; k < 3; ++k)
      {
        uv[0] += bary[k] * this->TCoords->GetComponent(ids->GetId(k), 0);
        uv[1] += bary[k] * this->TCoords->GetComponent(ids->GetId(k), 1);
      }
      SampleTexture(this->Texture, uv[0], uv[1], rgb);
    }
    if (this->Seen && !(*this->Seen)[cell])
    {
      rgb[0] = 0.5 * rgb[0] + 0.5 * 255.0;
      rgb[1] *= 0.5;
      rgb[2] *= 0.5;
    }
    for (int k = 0; k < 3; ++k)
    {
      out[k] = static_cast<unsigned char>(std::min(255.0, std::round(shade * rgb[k])));
    }
  }
};
} // namespace

namespace
{
/// The unit direction of column `column` of row `row`: from the Normal towards the Binormal.
Vec3 RayDirection(const Frames& frames, vtkIdType row, int column, int columns)
{
  const double angle = 2.0 * vtkMath::Pi() * column / columns;
  const double c = std::cos(angle), s = std::sin(angle);
  const Vec3& n = frames.Normals[row];
  const Vec3& b = frames.Binormals[row];
  return { c * n[0] + s * b[0], c * n[1] + s * b[1], c * n[2] + s * b[2] };
}

/// The nearest wall along every column's ray of `row` within `reach`: each nearby triangle that
/// the row's plane cuts leaves a segment in the plane, and a ray meets the triangle exactly
/// where it meets that segment, so only the columns whose angles the segment spans are tested
/// (the same first hits as one ray cast per column, at a fraction of the cost).
void CutRow(vtkPolyData* mesh, const Frames& frames, vtkIdType row, double reach, vtkIdList* near,
  vtkIdList* ids, std::vector<double>& best, std::vector<vtkIdType>& bestCell)
{
  const Vec3& o = frames.Origins[row];
  const Vec3& t = frames.Tangents[row];
  const Vec3& n = frames.Normals[row];
  const Vec3& b = frames.Binormals[row];
  const int columns = static_cast<int>(best.size());
  const double step = 2.0 * vtkMath::Pi() / columns;
  for (vtkIdType i = 0; i < near->GetNumberOfIds(); ++i)
  {
    const vtkIdType cell = near->GetId(i);
    if (mesh->GetCellType(cell) != VTK_TRIANGLE)
    {
      continue;
    }
    mesh->GetCellPoints(cell, ids);
    double p[3][3];
    double side[3];
    for (int k = 0; k < 3; ++k)
    {
      mesh->GetPoint(ids->GetId(k), p[k]);
      side[k] = (p[k][0] - o[0]) * t[0] + (p[k][1] - o[1]) * t[1] + (p[k][2] - o[2]) * t[2];
    }
    // The two edges that change side (a vertex on the plane counts as in front) give the
    // segment's ends, in the plane's (Normal, Binormal) coordinates.
    double cut[2][2];
    int ends = 0;
    for (int k = 0; k < 3 && ends < 2; ++k)
    {
      const int l = (k + 1) % 3;
      if ((side[k] >= 0.0) == (side[l] >= 0.0))
      {
        continue;
      }
      const double f = side[k] / (side[k] - side[l]);
      double q[3];
      for (int m = 0; m < 3; ++m)
      {
        q[m] = p[k][m] + f * (p[l][m] - p[k][m]) - o[m];
      }
      cut[ends][0] = vtkMath::Dot(q, n.data());
      cut[ends][1] = vtkMath::Dot(q, b.data());
      ++ends;
    }
    if (ends < 2)
    {
      continue;
    }
    const double* P = cut[0];
    const double E[2] = { cut[1][0] - P[0], cut[1][1] - P[1] };
    const double span =
      std::atan2(P[0] * cut[1][1] - P[1] * cut[1][0], P[0] * cut[1][0] + P[1] * cut[1][1]);
    const double start = std::atan2(P[1], P[0]) + std::min(0.0, span);
    const int first = static_cast<int>(std::ceil((start - 1e-9) / step));
    const int last = static_cast<int>(std::floor((start + std::abs(span) + 1e-9) / step));
    for (int j = first; j <= last; ++j)
    {
      const int column = ((j % columns) + columns) % columns;
      const double angle = step * column;
      const double d[2] = { std::cos(angle), std::sin(angle) };
      const double denominator = d[0] * E[1] - d[1] * E[0];
      if (std::abs(denominator) < 1e-300)
      {
        continue;
      }
      const double distance = (P[0] * E[1] - P[1] * E[0]) / denominator;
      const double along = (P[0] * d[1] - P[1] * d[0]) / denominator;
      if (distance > 0.0 && distance <= reach && along >= -1e-9 && along <= 1.0 + 1e-9 &&
        distance < best[column])
      {
        best[column] = distance;
        bestCell[column] = cell;
      }
    }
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
      "must be > 0 mm (or 0 for automatic), got " + FormatNumber(this->MaximumDistance));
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
  const TexelShading shading{ mesh, tcoords, texture, colouring.Seen };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int columns = view.Columns;
  vtkSMPTools::For(0, view.Rows,
    [&](vtkIdType rowBegin, vtkIdType rowEnd)
    {
      vtkNew<vtkIdList> ids;
      vtkNew<vtkIdList> near;
      std::vector<double> best(columns);
      std::vector<vtkIdType> bestCell(columns);
      for (vtkIdType row = rowBegin; row < rowEnd; ++row)
      {
        const Vec3& o = frames.Origins[row];
        const double rowReach =
          frames.Radii[row] > 0.0 ? std::min(reach, 2.0 * frames.Radii[row]) : reach;
        std::fill(best.begin(), best.end(), std::numeric_limits<double>::infinity());
        std::fill(bestCell.begin(), bestCell.end(), -1);
        caster.CellsNearPlane(o, frames.Tangents[row], rowReach, near);
        CutRow(mesh, frames, row, rowReach, near, ids, best, bestCell);
        for (int column = 0; column < columns; ++column)
        {
          const vtkIdType texel = row * columns + column;
          const Vec3 d = RayDirection(frames, row, column, columns);
          Vec3 x;
          double distance = best[column];
          vtkIdType cell = bestCell[column];
          if (cell >= 0)
          {
            x = { o[0] + distance * d[0], o[1] + distance * d[1], o[2] + distance * d[2] };
          }
          else if (rowReach < reach)
          {
            // No wall within twice the local radius (a side branch, a sample off-centre): the
            // whole reach by a ray cast.
            const Vec3 to{ o[0] + reach * d[0], o[1] + reach * d[1], o[2] + reach * d[2] };
            double t = 0.0;
            cell = caster.Cast(o, to, &x, &t);
            distance = t * reach;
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
          distances->SetValue(texel, distance);
          unsigned char out[3];
          shading.Shade(cell, x, d, ids, out);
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

bool TexelPose(const UnfoldedView& view, int column, int row, ViewPose& pose)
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
