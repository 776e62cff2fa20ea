#include "vtkLumenSliceCentroids.h"

#include "lumenCentroids.h"
#include "lumenError.h"
#include "lumenPathMesh.h"
#include "lumenProgress.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <sstream>
#include <utility>

vtkStandardNewMacro(vtkLumenSliceCentroids);

vtkLumenSliceCentroids::vtkLumenSliceCentroids() = default;

void vtkLumenSliceCentroids::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mode: " << (this->Mode == ADAPTIVE ? "Adaptive" : "Axis") << "\n";
  os << indent << "PlaneSpacing: " << this->PlaneSpacing << "\n";
  os << indent << "NumberOfPlanes: " << this->NumberOfPlanes << "\n";
  os << indent << "MaximumNumberOfPlanes: " << this->MaximumNumberOfPlanes << "\n";
  os << indent << "StartPoint: (" << this->StartPoint[0] << ", " << this->StartPoint[1] << ", "
     << this->StartPoint[2] << ")\n";
  os << indent << "UseStartPoint: " << this->UseStartPoint << "\n";
  os << indent << "EndPoint: (" << this->EndPoint[0] << ", " << this->EndPoint[1] << ", "
     << this->EndPoint[2] << ")\n";
  os << indent << "UseEndPoint: " << this->UseEndPoint << "\n";
  os << indent << "PlanesCut: " << this->PlanesCut << "\n";
  os << indent << "Warnings: " << this->Warnings.size() << "\n";
}

namespace
{
/// The march's start from a surface end: the first of the two vertices farthest apart along the
/// surface, heading towards the nearby part of the surface. `unreached` counts the vertices of
/// other components.
void AutomaticStart(const lumen::path::MeshSliceIndex& index, double spacing,
  Eigen::Vector3d& start, Eigen::Vector3d& direction, size_t& unreached,
  const lumen::Progress& progress)
{
  const std::vector<double>& meshPoints = index.GetPoints();
  double length = 0.0;
  const auto ends = lumen::path::FarthestVerticesAlongSurface(
    meshPoints, index.GetTriangles(), length, unreached, progress);
  start = Eigen::Vector3d(&meshPoints[3 * static_cast<size_t>(ends.first)]);
  const double radius = std::max(0.05 * length, 4.0 * spacing);
  std::vector<Eigen::Vector3d> near;
  for (size_t i = 0; i + 2 < meshPoints.size(); i += 3)
  {
    const Eigen::Vector3d p(meshPoints[i], meshPoints[i + 1], meshPoints[i + 2]);
    if ((p - start).norm() <= radius)
    {
      near.push_back(p);
    }
  }
  Eigen::Vector3d mean;
  Eigen::Vector3d axis;
  lumen::path::PrincipalAxis(near, mean, axis);
  direction = (mean - start).norm() > 0.0 ? Eigen::Vector3d((mean - start).normalized()) : axis;
}

} // namespace

int vtkLumenSliceCentroids::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  this->PlanesCut = 0;
  this->Warnings.clear();
  if (!input || input->GetNumberOfPoints() == 0)
  {
    return 1;
  }
  // Progress for the maths (at least once per plane and every few milliseconds of the index's
  // loops); an abort (VTK 9.1 has no CheckAbort) stops it by CancelledError, caught below.
  const lumen::Progress progress(
    [this](double fraction, const std::string&)
    {
      if (this->GetAbortExecute())
      {
        throw lumen::CancelledError();
      }
      this->UpdateProgress(fraction);
    });
  try
  {
    return this->Centroids(input, output, progress);
  }
  catch (const lumen::CancelledError&)
  {
    output->Initialize();
    this->PlanesCut = 0;
    return 1;
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    vtkErrorMacro(<< e.what());
    return 0;
  }
}

int vtkLumenSliceCentroids::Centroids(
  vtkPolyData* input, vtkPolyData* output, const lumen::Progress& progress)
{
  std::vector<double> points;
  std::vector<std::array<int, 3>> triangles;
  size_t degenerate = 0;
  size_t nonTriangles = 0;
  lumen::path::ExtractTriangles(
    input, points, triangles, degenerate, nonTriangles, progress.Sub(0.0, 0.02));
  if (triangles.empty())
  {
    vtkErrorMacro("the mesh has no triangles (" << input->GetNumberOfCells() << " cells)");
    return 0;
  }
  const auto warn = [this](const std::string& message)
  {
    this->Warnings.push_back(message);
    vtkWarningMacro(<< message);
  };
  if (degenerate > 0)
  {
    warn("skipped " + std::to_string(degenerate) + " degenerate triangles (a repeated vertex)");
  }
  size_t boundary = 0;
  size_t nonManifold = 0;
  lumen::path::CountEdgeUses(
    triangles, points.size() / 3, boundary, nonManifold, progress.Sub(0.02, 0.03));
  if (boundary > 0)
  {
    warn("the mesh is open: " + std::to_string(boundary) +
      " edges bound a hole; a plane through a hole has no closed cross-section there, and "
      "inside tests near it are unreliable");
  }
  if (nonManifold > 0)
  {
    warn("the mesh is not manifold: " + std::to_string(nonManifold) +
      " edges are shared by more than two triangles; cross-sections through them are skipped");
  }

  lumen::path::CentroidOptions options;
  options.Spacing = this->PlaneSpacing;
  options.NumberOfPlanes = this->NumberOfPlanes;
  options.MaximumNumberOfPlanes = this->MaximumNumberOfPlanes;
  if (this->UseStartPoint)
  {
    options.Start = Eigen::Vector3d(this->StartPoint);
  }
  if (this->UseEndPoint)
  {
    options.End = Eigen::Vector3d(this->EndPoint);
  }
  // The index keeps the only copy of the mesh (its triangles in its own order): the hierarchy
  // for the start, the inside tests and the planes a trace cannot follow, and the edge
  // neighbours, through which each adaptive plane's contour is traced from the one before
  // (MeshSliceIndex::Trace; on 4M triangles about 5 times faster than cutting every plane).
  // The edge neighbours are Lumen::Mesh's dual graph.
  lumen::path::MeshSliceIndex index(
    std::move(points), std::move(triangles), true, progress.Sub(0.03, 0.05));
  if (this->Mode == ADAPTIVE)
  {
    index.BuildAdjacency(progress.Sub(0.05, 0.06));
  }
  progress.Report(0.06);
  for (const auto& [given, name] :
    { std::make_pair(options.Start, "start"), std::make_pair(options.End, "end") })
  {
    if (given && !lumen::path::IsInsideMesh(index, *given))
    {
      vtkErrorMacro(<< "the " << name << " point (" << given->x() << ", " << given->y() << ", "
                    << given->z() << ") is outside the lumen surface");
      return 0;
    }
  }
  lumen::path::CentroidReport report;
  std::vector<lumen::path::SliceCentroid> centroids;
  if (this->Mode == AXIS)
  {
    centroids = lumen::path::AxisCentroids(index, options, report, progress.Sub(0.1, 1.0));
  }
  else
  {
    Eigen::Vector3d start;
    Eigen::Vector3d direction;
    bool startIsCentroid = true;
    if (options.Start)
    {
      start = *options.Start;
      if (!lumen::path::InitialDirection(
            index, start, options.End, direction, progress.Sub(0.06, 0.1)))
      {
        vtkErrorMacro(<< "no cross-section of the lumen surrounds the start point (" << start.x()
                      << ", " << start.y() << ", " << start.z() << ")");
        return 0;
      }
    }
    else
    {
      size_t unreached = 0;
      AutomaticStart(
        index, this->PlaneSpacing, start, direction, unreached, progress.Sub(0.06, 0.1));
      if (unreached > 0)
      {
        warn("the mesh has several components: " + std::to_string(unreached) +
          " vertices are not connected to the path's component");
      }
      startIsCentroid = false;
    }
    centroids = lumen::path::AdaptiveCentroids(
      index, start, direction, startIsCentroid, options, report, progress.Sub(0.1, 1.0));
  }
  this->PlanesCut = report.Planes;
  for (const std::string& w : report.Warnings)
  {
    warn(w);
  }
  lumen::path::WriteCentroids(centroids, output);
  this->UpdateProgress(1.0);
  return 1;
}
