#include "lumenSurface.h"

#include "lumenError.h"
#include "lumenGeometry.h"
#include "lumenVTKFilter.h"
#include "lumenVolumeIO.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkDataArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageConstantPad.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataConnectivityFilter.h>
#include <vtkPolyDataNormals.h>
#include <vtkQuadricDecimation.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>

namespace lumen
{
namespace surface
{

namespace
{
int FindRoot(std::vector<int>& parent, int i)
{
  while (parent[static_cast<size_t>(i)] != i)
  {
    parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
    i = parent[static_cast<size_t>(i)];
  }
  return i;
}

int CountComponents(vtkPolyData* mesh)
{
  const vtkIdType n = mesh->GetNumberOfPoints();
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(static_cast<size_t>(n), 0);
  auto it = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    for (vtkIdType k = 0; k < size; ++k)
    {
      used[static_cast<size_t>(ids[k])] = 1;
      const int a = FindRoot(parent, static_cast<int>(ids[k]));
      const int b = FindRoot(parent, static_cast<int>(ids[(k + 1) % size]));
      parent[static_cast<size_t>(a)] = b;
    }
  }
  int components = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    components += used[static_cast<size_t>(i)] && FindRoot(parent, static_cast<int>(i)) == i;
  }
  return components;
}

vtkSmartPointer<vtkPolyData> OutwardNormals(vtkPolyData* mesh, const Progress& progress)
{
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(mesh);
  normals->SplittingOff();
  normals->ConsistencyOn();
  normals->AutoOrientNormalsOn();
  normals->ComputePointNormalsOn();
  normals->ComputeCellNormalsOff();
  lumen::io::RunVTKFilter(normals, progress, "surface: normals");
  return normals->GetOutput();
}
} // namespace

void SurfaceParameters::Validate() const
{
  if (this->Input != "mask" && this->Input != "levelset")
  {
    throw lumen::ParameterError(
      "input", "must be 'mask' or 'levelset', got '" + Excerpt(this->Input) + "'");
  }
  if (this->IsoValue && !std::isfinite(*this->IsoValue))
  {
    throw lumen::ParameterError("iso", "must be a finite number");
  }
  if (this->SmoothingIterations < 0 || this->SmoothingIterations > 500)
  {
    throw lumen::ParameterError(
      "smoothing", "must be 0..500 iterations, got " + std::to_string(this->SmoothingIterations));
  }
  if (!(this->PassBand > 0.0 && this->PassBand <= 2.0))
  {
    throw lumen::ParameterError("pass_band", "must be in (0, 2]");
  }
  if (this->DecimatedTriangles < 0)
  {
    throw lumen::ParameterError("model_triangles", "must be >= 0 (0: no model copy)");
  }
}

Json SurfaceParameters::ToJson() const
{
  Json j{ { "input", this->Input }, { "smoothing", this->SmoothingIterations },
    { "pass_band", this->PassBand }, { "model_triangles", this->DecimatedTriangles } };
  if (this->IsoValue)
  {
    j["iso"] = *this->IsoValue;
  }
  if (this->Seed)
  {
    j["seed"] = *this->Seed;
  }
  return j;
}

SurfaceParameters SurfaceParameters::FromJson(const Json& json, const std::string& context)
{
  CheckKnownKeys(
    json, { "input", "iso", "smoothing", "pass_band", "model_triangles", "seed" }, context);
  SurfaceParameters p;
  ReadIfPresent(json, "input", p.Input, context);
  ReadIfPresent(json, "smoothing", p.SmoothingIterations, context);
  ReadIfPresent(json, "pass_band", p.PassBand, context);
  ReadIfPresent(json, "model_triangles", p.DecimatedTriangles, context);
  if (json.contains("iso"))
  {
    double iso = 0.0;
    ReadIfPresent(json, "iso", iso, context);
    p.IsoValue = iso;
  }
  if (json.contains("seed"))
  {
    std::array<double, 3> seed{};
    ReadIfPresent(json, "seed", seed, context);
    p.Seed = seed;
  }
  ValidateFromFile(p, context);
  return p;
}

Json SurfaceQuality::ToJson() const
{
  return Json{ { "points", this->Points }, { "triangles", this->Triangles },
    { "edges", this->Edges }, { "boundary_edges", this->BoundaryEdges },
    { "non_manifold_edges", this->NonManifoldEdges },
    { "degenerate_triangles", this->DegenerateTriangles }, { "components", this->Components },
    { "closed", this->Closed }, { "manifold", this->Manifold },
    { "euler_characteristic", this->EulerCharacteristic }, { "genus", this->Genus },
    { "edge_length",
      { { "min", this->MinimumEdgeLength }, { "mean", this->MeanEdgeLength },
        { "max", this->MaximumEdgeLength } } },
    { "area", this->SurfaceArea } };
}

std::vector<std::string> SurfaceQuality::Problems() const
{
  std::vector<std::string> problems;
  if (this->BoundaryEdges > 0)
  {
    problems.push_back(
      "the mesh is open (" + std::to_string(this->BoundaryEdges) + " boundary edges)");
  }
  if (this->NonManifoldEdges > 0)
  {
    problems.push_back("the mesh is not manifold (" + std::to_string(this->NonManifoldEdges) +
      " non-manifold edges)");
  }
  if (this->Components > 1)
  {
    problems.push_back("the mesh has " + std::to_string(this->Components) + " components");
  }
  if (this->DegenerateTriangles > 0)
  {
    problems.push_back(std::to_string(this->DegenerateTriangles) + " degenerate triangles");
  }
  return problems;
}

SurfaceQuality AnalyzeSurface(vtkPolyData* mesh)
{
  SurfaceQuality q;
  if (!mesh || !mesh->GetPoints() || !mesh->GetPolys())
  {
    return q;
  }
  const vtkIdType n = mesh->GetNumberOfPoints();
  std::vector<std::uint64_t> edges;
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(static_cast<size_t>(n), 0);
  const auto point = [mesh](vtkIdType id)
  {
    double x[3];
    mesh->GetPoint(id, x);
    return Eigen::Vector3d(x[0], x[1], x[2]);
  };
  auto it = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
  double meanLength = 0.0;
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    for (vtkIdType k = 1; k + 1 < size; ++k)
    {
      const vtkIdType t[3] = { ids[0], ids[k], ids[k + 1] };
      ++q.Triangles;
      const Eigen::Vector3d a = point(t[0]);
      const Eigen::Vector3d b = point(t[1]);
      const Eigen::Vector3d c = point(t[2]);
      const double area = 0.5 * (b - a).cross(c - a).norm();
      q.SurfaceArea += area;
      const double longest = std::max({ (b - a).norm(), (c - b).norm(), (a - c).norm() });
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || area <= 1e-12 * longest * longest)
      {
        ++q.DegenerateTriangles;
      }
      for (int e = 0; e < 3; ++e)
      {
        const auto u = static_cast<std::uint64_t>(std::min(t[e], t[(e + 1) % 3]));
        const auto v = static_cast<std::uint64_t>(std::max(t[e], t[(e + 1) % 3]));
        edges.push_back(u << 32 | v);
        used[static_cast<size_t>(t[e])] = 1;
        const int ru = FindRoot(parent, static_cast<int>(t[e]));
        const int rv = FindRoot(parent, static_cast<int>(t[(e + 1) % 3]));
        parent[static_cast<size_t>(ru)] = rv;
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  q.MinimumEdgeLength = std::numeric_limits<double>::max();
  for (size_t i = 0; i < edges.size();)
  {
    size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i])
    {
      ++j;
    }
    ++q.Edges;
    q.BoundaryEdges += (j - i) == 1;
    q.NonManifoldEdges += (j - i) > 2;
    const double length = (point(static_cast<vtkIdType>(edges[i] >> 32)) -
      point(static_cast<vtkIdType>(edges[i] & 0xffffffffULL)))
                            .norm();
    q.MinimumEdgeLength = std::min(q.MinimumEdgeLength, length);
    q.MaximumEdgeLength = std::max(q.MaximumEdgeLength, length);
    meanLength += length;
    i = j;
  }
  if (q.Edges == 0)
  {
    q.MinimumEdgeLength = 0.0;
  }
  q.MeanEdgeLength = q.Edges > 0 ? meanLength / q.Edges : 0.0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (used[static_cast<size_t>(i)])
    {
      ++q.Points;
      q.Components += FindRoot(parent, static_cast<int>(i)) == i;
    }
  }
  q.Closed = q.Triangles > 0 && q.BoundaryEdges == 0;
  q.Manifold = q.NonManifoldEdges == 0;
  q.EulerCharacteristic = q.Points - q.Edges + q.Triangles;
  if (q.Closed && q.Manifold)
  {
    q.Genus = static_cast<int>((2 * q.Components - q.EulerCharacteristic) / 2);
  }
  return q;
}

std::optional<std::string> DescribeLevelSet(vtkImageData* image)
{
  vtkDataArray* scalars =
    image && image->GetPointData() ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars || scalars->GetNumberOfComponents() != 1 ||
    (scalars->GetDataType() != VTK_FLOAT && scalars->GetDataType() != VTK_DOUBLE))
  {
    return std::nullopt;
  }
  const vtkIdType n = scalars->GetNumberOfTuples();
  vtkIdType positive = 0, negative = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = scalars->GetComponent(i, 0);
    positive += v > 0.0 ? 1 : 0;
    negative += v < 0.0 ? 1 : 0;
  }
  if (negative == 0 || 2 * positive <= n)
  {
    return std::nullopt;
  }
  std::ostringstream s;
  s << "a floating-point image with " << std::fixed << std::setprecision(1) << 100.0 * negative / n
    << " % of its voxels < 0 and " << 100.0 * positive / n
    << " % > 0, which looks like a level set (negative inside)";
  return s.str();
}

SurfaceResult ExtractSurface(
  vtkImageData* image, const SurfaceParameters& parameters, const Progress& progress)
{
  parameters.Validate();
  if (!image || image->GetNumberOfPoints() == 0 || !image->GetPointData()->GetScalars())
  {
    throw lumen::Error("surface: the image is empty");
  }
  if (image->GetNumberOfScalarComponents() != 1)
  {
    throw lumen::ParameterError("surface: the image must have one component (a mask or a level "
                                "set), it has " +
      std::to_string(image->GetNumberOfScalarComponents()));
  }
  // Flying edges interpolates across a NaN voxel and writes NaN points.
  vtkDataArray* values = image->GetPointData()->GetScalars();
  vtkIdType nonFinite = 0;
  const bool floating = values->GetDataType() == VTK_FLOAT || values->GetDataType() == VTK_DOUBLE;
  for (vtkIdType i = 0; floating && i < values->GetNumberOfTuples(); ++i)
  {
    nonFinite += std::isfinite(values->GetComponent(i, 0)) ? 0 : 1;
  }
  if (nonFinite > 0)
  {
    throw lumen::Error("surface: the image has " + std::to_string(nonFinite) +
      " NaN/infinite voxels; a surface through them would have NaN points");
  }
  const bool levelSet = parameters.Input == "levelset";
  const double iso = parameters.IsoValue.value_or(levelSet ? 0.0 : 0.5);
  double range[2];
  image->GetScalarRange(range);
  if (!(range[0] < iso && iso < range[1]))
  {
    throw lumen::Error("surface: the image has no voxel on both sides of the iso-value " +
      std::to_string(iso) + " (values " + std::to_string(range[0]) + " .. " +
      std::to_string(range[1]) + "): no lumen");
  }
  const ImageGeometry geometry = lumen::io::GetGeometry(image);

  // Work in index space (origin 0, unit spacing, no direction) and map the points to the
  // physical frame afterwards: that keeps the direction matrix, which the filter ignores.
  vtkNew<vtkImageData> indexImage;
  indexImage->ShallowCopy(image);
  indexImage->SetOrigin(0.0, 0.0, 0.0);
  indexImage->SetSpacing(1.0, 1.0, 1.0);
  indexImage->SetDirectionMatrix(1, 0, 0, 0, 1, 0, 0, 0, 1);
  int extent[6];
  indexImage->GetExtent(extent);
  // One voxel of background all round closes the surface where the lumen meets the border.
  vtkNew<vtkImageConstantPad> pad;
  pad->SetInputData(indexImage);
  pad->SetOutputWholeExtent(
    extent[0] - 1, extent[1] + 1, extent[2] - 1, extent[3] + 1, extent[4] - 1, extent[5] + 1);
  pad->SetConstant(levelSet ? range[1] : range[0]);
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputConnection(pad->GetOutputPort());
  contour->SetValue(0, iso);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  io::RunVTKFilter(contour, progress.Sub(0.0, 0.3, "contour"), "surface: contour");
  vtkSmartPointer<vtkPolyData> mesh = contour->GetOutput();
  if (mesh->GetNumberOfPolys() == 0)
  {
    throw lumen::Error("surface: no surface at the iso-value " + std::to_string(iso));
  }
  vtkPoints* points = mesh->GetPoints();
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    const Eigen::Vector3d p = geometry.IndexToPhysical(Eigen::Vector3d(x[0], x[1], x[2]));
    points->SetPoint(i, p.data());
  }
  points->Modified();

  SurfaceResult result;
  vtkNew<vtkPolyDataConnectivityFilter> connectivity;
  connectivity->SetInputData(mesh);
  if (parameters.Seed)
  {
    connectivity->SetExtractionModeToClosestPointRegion();
    connectivity->SetClosestPoint(parameters.Seed->data());
  }
  else
  {
    connectivity->SetExtractionModeToLargestRegion();
  }
  connectivity->ColorRegionsOff();
  io::RunVTKFilter(connectivity, progress.Sub(0.3, 0.4, "components"), "surface: components");
  const int components = CountComponents(mesh);
  if (components > 1)
  {
    result.Warnings.push_back("kept one of " + std::to_string(components) +
      " surface components (" + (parameters.Seed ? "the one nearest the seed" : "the largest") +
      ")");
  }
  vtkSmartPointer<vtkPolyData> smoothed = connectivity->GetOutput();
  if (parameters.SmoothingIterations > 0)
  {
    vtkNew<vtkWindowedSincPolyDataFilter> smoother;
    smoother->SetInputConnection(connectivity->GetOutputPort());
    smoother->SetNumberOfIterations(parameters.SmoothingIterations);
    smoother->SetPassBand(parameters.PassBand);
    smoother->NormalizeCoordinatesOn();
    smoother->BoundarySmoothingOff();
    smoother->FeatureEdgeSmoothingOff();
    smoother->NonManifoldSmoothingOn();
    io::RunVTKFilter(smoother, progress.Sub(0.4, 0.65, "smoothing"), "surface: smoothing");
    smoothed = smoother->GetOutput();
  }
  result.Mesh = OutwardNormals(smoothed, progress.Sub(0.65, 0.75, "normals"));
  progress.CheckCancelled();
  result.Quality = AnalyzeSurface(result.Mesh);
  progress.Report(0.8);
  if (parameters.DecimatedTriangles > 0)
  {
    const double triangles = static_cast<double>(result.Mesh->GetNumberOfPolys());
    if (triangles > parameters.DecimatedTriangles)
    {
      vtkNew<vtkQuadricDecimation> decimate;
      decimate->SetInputData(result.Mesh);
      decimate->SetTargetReduction(1.0 - parameters.DecimatedTriangles / triangles);
      decimate->VolumePreservationOn();
      io::RunVTKFilter(decimate, progress.Sub(0.8, 0.97, "decimation"), "surface: decimation");
      result.Decimated = OutwardNormals(decimate->GetOutput(), progress.Sub(0.97, 1.0));
    }
    else
    {
      result.Decimated = vtkSmartPointer<vtkPolyData>::New();
      result.Decimated->DeepCopy(result.Mesh);
    }
  }
  progress.Report(1.0);
  return result;
}

} // namespace surface
} // namespace lumen
