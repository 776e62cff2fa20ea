#include "lumenPath.h"

#include "lumenBranchPath.h"
#include "lumenClearance.h"
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenPathMesh.h"
#include "lumenRoute.h"
#include "lumenVTKFilter.h"
#include "vtkLumenBSplinePath.h"
#include "vtkLumenSliceCentroids.h"

#include <vtkAppendPolyData.h>
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkIntArray.h>
#include <vtkPolyData.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace lumen
{
namespace path
{

namespace
{
std::vector<std::vector<Eigen::Vector3d>> Polylines(vtkPolyData* data)
{
  std::vector<std::vector<Eigen::Vector3d>> lines;
  if (!data || !data->GetLines())
  {
    return lines;
  }
  auto it = vtk::TakeSmartPointer(data->GetLines()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    std::vector<Eigen::Vector3d> line;
    for (vtkIdType k = 0; k < size; ++k)
    {
      double x[3];
      data->GetPoint(ids[k], x);
      line.emplace_back(x[0], x[1], x[2]);
    }
    if (line.size() >= 2)
    {
      lines.push_back(std::move(line));
    }
  }
  return lines;
}

/// Distance from p to a polyline, and whether the nearest point is one of its two ends.
double DistanceToPolyline(
  const std::vector<Eigen::Vector3d>& line, const Eigen::Vector3d& p, bool& atEnd)
{
  double best = std::numeric_limits<double>::max();
  atEnd = false;
  for (size_t i = 0; i + 1 < line.size(); ++i)
  {
    const Eigen::Vector3d ab = line[i + 1] - line[i];
    const double l2 = ab.squaredNorm();
    double t = l2 > 0.0 ? (p - line[i]).dot(ab) / l2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double d = (line[i] + t * ab - p).norm();
    if (d < best)
    {
      best = d;
      atEnd = (i == 0 && t == 0.0) || (i + 2 == line.size() && t == 1.0);
    }
  }
  return best;
}

double Length(const std::vector<Eigen::Vector3d>& line)
{
  double length = 0.0;
  for (size_t i = 0; i + 1 < line.size(); ++i)
  {
    length += (line[i + 1] - line[i]).norm();
  }
  return length;
}
} // namespace

void PathParameters::ApplyOrgan(const std::string& organ, const std::string& name)
{
  if (organ == "airway" || organ == "duodenum")
  {
    // Bronchi of a few mm and the duodenal C-loop: planes closer than the default 5 mm.
    this->PlaneSpacing = 3.0;
    this->MinimumClearanceRatio = 0.2;
  }
  else if (organ == "esophagus" || organ == "stomach")
  {
    this->PlaneSpacing = 5.0;
    this->MinimumClearanceRatio = 0.3;
  }
  else if (organ == "colon")
  {
    // Haustral folds narrow the lumen locally: a path at 0.1 of the radius is still inside.
    this->PlaneSpacing = 5.0;
    this->MinimumClearanceRatio = 0.1;
    // Where a collapsed stretch narrows the lumen abruptly, the wide part ends in a dome whose
    // planes give no direction: the march arrives leaning from the last bend and its tilted
    // planes put the centroids up to 4.5 mm off the axis. The distance map's route runs along
    // the middle of the dome into the narrow channel, and its planes are cut across it.
    this->Planes = "route";
  }
  else
  {
    throw lumen::ParameterError(name + ": unknown organ '" + Excerpt(organ) +
      "' (organs: esophagus, stomach, duodenum, airway, colon)");
  }
}

void PathParameters::Validate() const
{
  if (this->Planes != "adaptive" && this->Planes != "axis" && this->Planes != "route")
  {
    throw lumen::ParameterError(
      "planes", "must be 'adaptive', 'route' or 'axis', got '" + Excerpt(this->Planes) + "'");
  }
  if (!(this->PlaneSpacing >= MinimumPlaneSpacing && this->PlaneSpacing <= MaximumPlaneSpacing))
  {
    throw lumen::ParameterError("plane_spacing", "must be in [0.01, 1000] mm");
  }
  if (this->Degree < MinimumDegree || this->Degree > MaximumDegree)
  {
    throw lumen::ParameterError("degree", "must be 1..7, got " + std::to_string(this->Degree));
  }
  if (this->NumberOfControlPoints != 0 &&
    (this->NumberOfControlPoints < this->Degree + 1 ||
      this->NumberOfControlPoints > MaximumControlPoints))
  {
    throw lumen::ParameterError("control_points",
      "must be 0 (automatic) or at least degree + 1 (" + std::to_string(this->Degree + 1) +
        ") and at most " + std::to_string(MaximumControlPoints) + ", got " +
        std::to_string(this->NumberOfControlPoints));
  }
  if (!(this->Step >= MinimumStep && this->Step <= MaximumStep))
  {
    throw lumen::ParameterError("step", "must be in [0.001, 1000] mm");
  }
  if (!(this->MinimumClearanceRatio >= path::MinimumClearanceRatio &&
        this->MinimumClearanceRatio <= path::MaximumClearanceRatio))
  {
    throw lumen::ParameterError("clearance", "must be in [0, 1]");
  }
  if (this->MaximumRefinements < 0 || this->MaximumRefinements > path::MaximumRefinements)
  {
    throw lumen::ParameterError("refinements", "must be 0..1000");
  }
  for (const auto& [key, point] :
    { std::make_pair("start", this->Start), std::make_pair("end", this->End),
      std::make_pair("target", this->Target), std::make_pair("seed", this->Seed) })
  {
    if (point &&
      !std::all_of(point->begin(), point->end(), [](double v) { return std::isfinite(v); }))
    {
      throw lumen::ParameterError(key, "the point is not finite");
    }
  }
}

Json PathParameters::ToJson() const
{
  Json j{ { "planes", this->Planes }, { "plane_spacing", this->PlaneSpacing },
    { "degree", this->Degree }, { "control_points", this->NumberOfControlPoints },
    { "step", this->Step }, { "clearance", this->MinimumClearanceRatio },
    { "refinements", this->MaximumRefinements }, { "allow_outside", this->AllowOutside },
    { "all_branches", this->AllBranches }, { "strict", this->Strict } };
  if (this->Start)
  {
    j["start"] = *this->Start;
  }
  if (this->End)
  {
    j["end"] = *this->End;
  }
  if (this->Target)
  {
    j["target"] = *this->Target;
  }
  if (this->Seed)
  {
    j["seed"] = *this->Seed;
  }
  return j;
}

PathParameters PathParameters::FromJson(const Json& json, const std::string& context)
{
  CheckKnownKeys(json,
    { "planes", "plane_spacing", "degree", "control_points", "step", "clearance", "refinements",
      "allow_outside", "start", "end", "target", "seed", "all_branches", "strict" },
    context);
  PathParameters p;
  ReadIfPresent(json, "planes", p.Planes, context);
  ReadIfPresent(json, "plane_spacing", p.PlaneSpacing, context);
  ReadIfPresent(json, "degree", p.Degree, context);
  ReadIfPresent(json, "control_points", p.NumberOfControlPoints, context);
  ReadIfPresent(json, "step", p.Step, context);
  ReadIfPresent(json, "clearance", p.MinimumClearanceRatio, context);
  ReadIfPresent(json, "refinements", p.MaximumRefinements, context);
  ReadIfPresent(json, "allow_outside", p.AllowOutside, context);
  ReadIfPresent(json, "all_branches", p.AllBranches, context);
  ReadIfPresent(json, "strict", p.Strict, context);
  std::array<double, 3> point{};
  if (json.contains("start"))
  {
    ReadIfPresent(json, "start", point, context);
    p.Start = point;
  }
  if (json.contains("end"))
  {
    ReadIfPresent(json, "end", point, context);
    p.End = point;
  }
  if (json.contains("target"))
  {
    ReadIfPresent(json, "target", point, context);
    p.Target = point;
  }
  if (json.contains("seed"))
  {
    ReadIfPresent(json, "seed", point, context);
    p.Seed = point;
  }
  ValidateFromFile(p, context);
  return p;
}

namespace
{
/// The B-spline through `centroids` with the clearance check (vtkLumenBSplinePath); adds its
/// warnings to `result` and sets its report. Throws lumen::Error with the filter's message.
/// `clearance`, when given, is the surface's, shared by the paths of several branches.
vtkSmartPointer<vtkPolyData> FitPath(vtkPolyData* centroids, vtkPolyData* surface,
  const PathParameters& parameters, const Progress& progress, PathResult& result,
  std::shared_ptr<const LumenClearance> clearance = nullptr)
{
  vtkNew<vtkLumenBSplinePath> spline;
  spline->SetInputData(centroids);
  spline->SetSurfaceData(surface);
  spline->SetClearance(std::move(clearance));
  spline->SetDegree(parameters.Degree);
  spline->SetNumberOfControlPoints(parameters.NumberOfControlPoints);
  spline->SetStep(parameters.Step);
  spline->SetMinimumClearanceRatio(parameters.MinimumClearanceRatio);
  spline->SetMaximumNumberOfRefinements(parameters.MaximumRefinements);
  spline->SetAllowOutside(parameters.AllowOutside);
  spline->SetStrict(parameters.Strict);
  const io::VTKFilterMessages messages = io::RunVTKFilter(spline, progress, "path");
  result.Warnings.insert(result.Warnings.end(), messages.Warnings.begin(), messages.Warnings.end());
  result.Report = spline->GetRefinementReport();
  auto path = vtkSmartPointer<vtkPolyData>::New();
  path->DeepCopy(spline->GetOutput());
  return path;
}

void CheckCentroidCount(vtkPolyData* centroids, int degree, const std::string& detail)
{
  if (centroids->GetNumberOfPoints() < degree + 1)
  {
    throw lumen::Error("path: only " + std::to_string(centroids->GetNumberOfPoints()) +
      " slice centroids were found, a degree " + std::to_string(degree) + " B-spline needs " +
      std::to_string(degree + 1) + (detail.empty() ? std::string() : " (" + detail + ")"));
  }
}

/// Polylines appended in order, each line's cell data "BranchId" its branch.
vtkSmartPointer<vtkPolyData> AppendBranches(
  const std::vector<vtkSmartPointer<vtkPolyData>>& parts, const std::vector<int>& branches)
{
  vtkNew<vtkAppendPolyData> append;
  for (const auto& part : parts)
  {
    append->AddInputData(part);
  }
  append->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(append->GetOutput());
  vtkNew<vtkIntArray> ids;
  ids->SetName("BranchId");
  for (size_t i = 0; i < parts.size(); ++i)
  {
    for (vtkIdType c = 0; c < parts[i]->GetNumberOfLines(); ++c)
    {
      ids->InsertNextValue(branches[i]);
    }
  }
  out->GetCellData()->AddArray(ids);
  return out;
}

/// The routes the parameters ask for on a branching lumen, each with its branch id (the tip's
/// index in graph.GetTips(), -1 for a route to a given end or target's branch).
std::vector<std::pair<std::vector<Eigen::Vector3d>, int>> Routes(const LumenRouteGraph& graph,
  const PathParameters& parameters, const LumenClearance& clearance, PathResult& result)
{
  std::vector<std::pair<std::vector<Eigen::Vector3d>, int>> routes;
  const auto& tips = graph.GetTips();
  const bool trimStart = !parameters.Start;
  if (parameters.Target)
  {
    const Eigen::Vector3d target(parameters.Target->data());
    if (clearance.SignedDistance(target) <= 0.0)
    {
      throw lumen::ParameterError("target", "the point is inside the lumen");
    }
    double wall = 0.0;
    const int facing = graph.VoxelFacing(target, wall);
    routes.emplace_back(graph.RouteToVoxel(facing, trimStart), -1);
    result.TargetWallDistance = std::max(0.0, wall);
  }
  else if (parameters.AllBranches)
  {
    for (size_t t = 0; t < tips.size(); ++t)
    {
      routes.emplace_back(graph.RouteToVoxel(tips[t].Voxel, trimStart), static_cast<int>(t));
    }
  }
  else if (parameters.End)
  {
    auto route = graph.RouteTo(Eigen::Vector3d(parameters.End->data()), trimStart);
    route.emplace_back(parameters.End->data());
    routes.emplace_back(std::move(route), -1);
  }
  else
  {
    routes.emplace_back(graph.RouteToVoxel(tips.front().Voxel, trimStart), 0);
  }
  if (parameters.Start)
  {
    for (auto& route : routes)
    {
      route.first.insert(route.first.begin(), Eigen::Vector3d(parameters.Start->data()));
    }
  }
  return routes;
}

/// The path along the route on a branching lumen (lumenBranchPath.h). Returns false, leaving
/// `result` alone, when the lumen is one tube and neither a target nor all branches are asked
/// for: then the adaptive march is used as before.
bool RoutePath(vtkPolyData* surface, const PathParameters& parameters, const Progress& progress,
  PathResult& result)
{
  // One clearance for the ends' check, the target's and every branch's refinement.
  const auto clearance = std::make_shared<const LumenClearance>(surface);
  for (const auto& [given, name] :
    { std::make_pair(parameters.Start, "start"), std::make_pair(parameters.End, "end") })
  {
    if (given && clearance->SignedDistance(Eigen::Vector3d(given->data())) >= 0.0)
    {
      throw lumen::Error("path: the " + std::string(name) + " point (" +
        std::to_string((*given)[0]) + ", " + std::to_string((*given)[1]) + ", " +
        std::to_string((*given)[2]) + ") is outside the lumen surface");
    }
  }
  // Rooted at an end of the lumen, a tube has one tip and a tree two or more.
  LumenRouteGraph graph(surface, RouteOptions(), progress.Sub(0.0, 0.1, "route"));
  graph.SetRootAtWidestTip(progress.Sub(0.1, 0.2, "route"));
  const size_t ends = graph.GetTips().size();
  const bool routeAlways = parameters.Planes == "route";
  if ((ends < 2 && !parameters.Target && !parameters.AllBranches && !routeAlways) || ends == 0)
  {
    return false;
  }
  if (parameters.Start)
  {
    graph.SetRoot(Eigen::Vector3d(parameters.Start->data()), progress.Sub(0.2, 0.25, "route"));
  }
  else if (parameters.Seed &&
    clearance->SignedDistance(Eigen::Vector3d(parameters.Seed->data())) < 0.0)
  {
    graph.SetRootAtEndNearest(
      Eigen::Vector3d(parameters.Seed->data()), progress.Sub(0.2, 0.25, "route"));
  }
  const auto& tips = graph.GetTips();
  if (tips.empty())
  {
    throw lumen::Error("path: no branch tip is reached from the start");
  }
  result.Method = "route";
  result.BranchTips = static_cast<int>(tips.size());
  const auto routes = Routes(graph, parameters, *clearance, result);
  std::vector<double> points;
  std::vector<std::array<int, 3>> triangles;
  size_t degenerate = 0;
  size_t nonTriangles = 0;
  ExtractTriangles(surface, points, triangles, degenerate, nonTriangles);
  const MeshSliceIndex index(std::move(points), std::move(triangles));
  std::vector<vtkSmartPointer<vtkPolyData>> paths;
  std::vector<vtkSmartPointer<vtkPolyData>> centroids;
  std::vector<int> branches;
  for (size_t r = 0; r < routes.size(); ++r)
  {
    const double begin = 0.2 + 0.8 * r / routes.size();
    const Progress part = progress.Sub(begin, begin + 0.8 / routes.size(), "route planes");
    CentroidReport report;
    auto data = vtkSmartPointer<vtkPolyData>::New();
    WriteCentroids(RouteCentroids(index, graph, routes[r].first, parameters.PlaneSpacing, report,
                     part.Sub(0.0, 0.5)),
      data);
    result.PlanesCut += report.Planes;
    try
    {
      CheckCentroidCount(data, parameters.Degree, "");
      paths.push_back(FitPath(data, surface, parameters, part.Sub(0.5, 1.0), result, clearance));
      centroids.push_back(data);
      branches.push_back(routes[r].second);
    }
    catch (const lumen::Error& e)
    {
      if (!parameters.AllBranches)
      {
        throw;
      }
      result.Warnings.push_back("branch " + std::to_string(routes[r].second) + ": " + e.what());
    }
  }
  if (paths.empty())
  {
    throw lumen::Error("path: no branch gave a path that stays inside the lumen");
  }
  result.Paths = static_cast<int>(paths.size());
  result.Path = AppendBranches(paths, branches);
  result.Centroids = AppendBranches(centroids, branches);
  if (parameters.Target)
  {
    double last[3];
    result.Path->GetPoint(result.Path->GetNumberOfPoints() - 1, last);
    result.TargetEndDistance =
      (Eigen::Vector3d(last) - Eigen::Vector3d(parameters.Target->data())).norm();
  }
  if (parameters.AllBranches || routes.size() > 1)
  {
    result.Report = std::to_string(result.Paths) + " of " + std::to_string(routes.size()) +
      " branch paths; last: " + result.Report;
  }
  return true;
}
} // namespace

namespace
{
/// One tube: the adaptive march (or the axis planes) from end to end, then the B-spline.
void MarchPath(vtkPolyData* surface, const PathParameters& parameters, const Progress& progress,
  PathResult& result)
{
  vtkNew<vtkLumenSliceCentroids> centroids;
  centroids->SetInputData(surface);
  centroids->SetMode(
    parameters.Planes == "axis" ? vtkLumenSliceCentroids::AXIS : vtkLumenSliceCentroids::ADAPTIVE);
  centroids->SetPlaneSpacing(parameters.PlaneSpacing);
  if (parameters.Start)
  {
    centroids->SetStartPoint(parameters.Start->data());
    centroids->UseStartPointOn();
  }
  if (parameters.End)
  {
    centroids->SetEndPoint(parameters.End->data());
    centroids->UseEndPointOn();
  }
  const io::VTKFilterMessages centroidMessages =
    io::RunVTKFilter(centroids, progress.Sub(0.0, 0.7, "slice centroids"), "path");
  result.PlanesCut = centroids->GetNumberOfPlanesCut();
  result.Warnings = centroidMessages.Warnings;
  result.Centroids = vtkSmartPointer<vtkPolyData>::New();
  result.Centroids->DeepCopy(centroids->GetOutput());
  CheckCentroidCount(result.Centroids, parameters.Degree,
    centroidMessages.Warnings.empty() ? std::string() : centroidMessages.Warnings.front());
  result.Path =
    FitPath(result.Centroids, surface, parameters, progress.Sub(0.7, 1.0, "B-spline"), result);
}
} // namespace

PathResult ComputePath(
  vtkPolyData* surface, const PathParameters& parameters, const Progress& progress)
{
  parameters.Validate();
  if (!surface || surface->GetNumberOfPolys() == 0)
  {
    throw lumen::Error("path: the lumen surface has no triangles");
  }
  PathResult result;
  const bool routed =
    parameters.Planes != "axis" && RoutePath(surface, parameters, progress.Sub(0.0, 0.95), result);
  if (!routed)
  {
    if (parameters.Target || parameters.AllBranches)
    {
      throw lumen::ParameterError(
        parameters.Target ? "target" : "all_branches", "needs adaptive planes");
    }
    MarchPath(surface, parameters, progress, result);
  }
  for (const std::string& w : result.Warnings)
  {
    lumen::log::Warning("path: " + w);
  }
  progress.Report(1.0);
  return result;
}

Json PathEvaluation::ToJson() const
{
  Json j{ { "mean_distance", this->MeanDistance }, { "p95_distance", this->P95Distance },
    { "max_distance", this->MaxDistance }, { "coverage", this->Coverage },
    { "coverage_tolerance", this->Tolerance }, { "reference_line", this->ReferenceLine },
    { "samples", this->Samples }, { "samples_in_common_span", this->SamplesInCommonSpan },
    { "path_length", this->PathLength }, { "reference_length", this->ReferenceLength } };
  if (this->HasMesh)
  {
    j["inside_fraction"] = this->InsideFraction;
    j["minimum_clearance"] = this->MinimumClearance;
  }
  return j;
}

namespace
{
PathEvaluation Evaluate(
  vtkPolyData* path, vtkPolyData* reference, const LumenClearance* clearance, double tolerance)
{
  const auto pathLines = Polylines(path);
  const auto referenceLines = Polylines(reference);
  if (pathLines.empty())
  {
    throw lumen::Error("evaluate: the path has no polyline");
  }
  if (referenceLines.empty())
  {
    throw lumen::Error("evaluate: the reference centreline has no polyline");
  }
  const std::vector<Eigen::Vector3d>& samples = pathLines.front();
  PathEvaluation e;
  e.Tolerance = tolerance;
  e.Samples = static_cast<int>(samples.size());
  e.PathLength = Length(samples);
  // The branch that matches: the smallest mean distance.
  double bestMean = std::numeric_limits<double>::max();
  for (size_t r = 0; r < referenceLines.size(); ++r)
  {
    double sum = 0.0;
    for (const auto& p : samples)
    {
      bool atEnd = false;
      sum += DistanceToPolyline(referenceLines[r], p, atEnd);
    }
    if (sum / samples.size() < bestMean)
    {
      bestMean = sum / samples.size();
      e.ReferenceLine = static_cast<int>(r);
    }
  }
  const auto& line = referenceLines[static_cast<size_t>(e.ReferenceLine)];
  e.ReferenceLength = Length(line);
  std::vector<double> distances;
  double arcLength = 0.0;
  for (size_t i = 0; i < samples.size(); ++i)
  {
    const Eigen::Vector3d& p = samples[i];
    arcLength += i > 0 ? (p - samples[i - 1]).norm() : 0.0;
    bool atEnd = false;
    const double d = DistanceToPolyline(line, p, atEnd);
    if (atEnd)
    {
      continue;
    }
    if (distances.empty() || d > e.MaxDistance)
    {
      e.MaxDistance = d;
      e.MaxDistancePoint = { p.x(), p.y(), p.z() };
      e.MaxDistanceArcLength = arcLength;
    }
    distances.push_back(d);
  }
  e.SamplesInCommonSpan = static_cast<int>(distances.size());
  if (!distances.empty())
  {
    double sum = 0.0;
    for (double d : distances)
    {
      sum += d;
    }
    e.MeanDistance = sum / distances.size();
    std::sort(distances.begin(), distances.end());
    e.P95Distance = distances[std::min(
      distances.size() - 1, static_cast<size_t>(std::ceil(0.95 * distances.size())) - 1)];
  }
  // Coverage: reference segments whose midpoint lies within the tolerance of the path.
  double covered = 0.0;
  for (size_t i = 0; i + 1 < line.size(); ++i)
  {
    bool atEnd = false;
    if (DistanceToPolyline(samples, 0.5 * (line[i] + line[i + 1]), atEnd) <= tolerance)
    {
      covered += (line[i + 1] - line[i]).norm();
    }
  }
  e.Coverage = e.ReferenceLength > 0.0 ? covered / e.ReferenceLength : 0.0;
  if (clearance)
  {
    e.HasMesh = true;
    int inside = 0;
    e.MinimumClearance = std::numeric_limits<double>::max();
    for (const auto& p : samples)
    {
      const double c = -clearance->SignedDistance(p);
      inside += c > 0.0;
      e.MinimumClearance = std::min(e.MinimumClearance, c);
    }
    e.InsideFraction = static_cast<double>(inside) / samples.size();
  }
  return e;
}

} // namespace

PathEvaluation EvaluatePath(
  vtkPolyData* path, vtkPolyData* reference, vtkPolyData* mesh, double tolerance)
{
  if (!mesh)
  {
    return Evaluate(path, reference, nullptr, tolerance);
  }
  const LumenClearance clearance(mesh);
  return Evaluate(path, reference, &clearance, tolerance);
}

PathEvaluation EvaluatePath(
  vtkPolyData* path, vtkPolyData* reference, const LumenClearance& clearance, double tolerance)
{
  return Evaluate(path, reference, &clearance, tolerance);
}

} // namespace path
} // namespace lumen
