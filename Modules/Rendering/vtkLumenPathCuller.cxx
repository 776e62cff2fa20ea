#include "vtkLumenPathCuller.h"

#include "lumenWallLocator.h"
#include "vtkLumenReducedResolutionPass.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkMapper.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <limits>
#include <unordered_map>

vtkStandardNewMacro(vtkLumenPathCuller);

vtkLumenPathCuller::vtkLumenPathCuller() = default;
vtkLumenPathCuller::~vtkLumenPathCuller() = default;

void vtkLumenPathCuller::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Surface: " << this->Surface.Get() << "\n";
  os << indent << "Path: " << this->Path.Get() << "\n";
  os << indent << "Actors: " << this->Actors.size() << "\n";
  os << indent << "MarginRadii: " << this->MarginRadii << "\n";
  os << indent << "Built: " << this->Built << "\n";
  os << indent << "Samples: " << this->Samples.size() << "\n";
  os << indent << "Parts: " << this->Parts.size() << "\n";
  os << indent << "NumberOfCulled: " << this->NumberOfCulled << "\n";
}

namespace
{

/// The last sample in direction `step` (+1 or -1) from `i` that a straight segment from sample
/// `i` reaches without meeting the wall: the reach is doubled while clear, then bisected.
int LastClear(
  const lumen::rendering::WallLocator& wall, const std::vector<Eigen::Vector3d>& x, int i, int step)
{
  const int n = static_cast<int>(x.size());
  const auto clear = [&](int j)
  {
    double t = 0.0;
    return !wall.IntersectSegment(x[i], x[j] - x[i], 1.0, t);
  };
  int last = i;
  int blocked = -1;
  for (int reach = 1;; reach *= 2)
  {
    const int j = i + step * reach;
    if (j < 0 || j >= n)
    {
      const int end = step > 0 ? n - 1 : 0;
      if (end != last && clear(end))
      {
        return end;
      }
      blocked = end;
      break;
    }
    if (!clear(j))
    {
      blocked = j;
      break;
    }
    last = j;
  }
  while (std::abs(blocked - last) > 1)
  {
    const int middle = (last + blocked) / 2;
    (clear(middle) ? last : blocked) = middle;
  }
  return last;
}

} // namespace

void vtkLumenPathCuller::SetInput(vtkPolyData* surface, vtkPolyData* path,
  const std::vector<vtkSmartPointer<vtkActor>>& actors, double marginRadii)
{
  this->Surface = surface;
  this->Path = path;
  this->Actors = actors;
  this->MarginRadii = std::max(0.0, marginRadii);
  this->Built = false;
  this->Modified();
}

void vtkLumenPathCuller::Build()
{
  this->Built = true;
  this->Samples.clear();
  this->Windows.clear();
  this->Parts.clear();
  vtkPolyData* surface = this->Surface;
  vtkPolyData* path = this->Path;
  if (!surface || surface->GetNumberOfPolys() == 0 || !path || path->GetNumberOfPoints() < 2)
  {
    return;
  }
  const int n = static_cast<int>(path->GetNumberOfPoints());
  std::vector<double> arc(static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i)
  {
    Eigen::Vector3d x;
    path->GetPoint(i, x.data());
    this->Samples.push_back(x);
    if (i > 0)
    {
      arc[i] = arc[i - 1] + (x - this->Samples[i - 1]).norm();
    }
  }
  const lumen::rendering::WallLocator wall(surface);
  double radius = 0.0; // the lumen's largest local radius along the path (every 8th sample)
  for (int i = 0; i < n; i += 8)
  {
    radius = std::max(radius, wall.FindClosestPoint(this->Samples[i]).Distance);
  }
  const double margin = this->MarginRadii * radius;
  for (int i = 0; i < n; ++i)
  {
    int first = LastClear(wall, this->Samples, i, -1);
    int last = LastClear(wall, this->Samples, i, +1);
    // Beyond the farthest sample in sight the line of sight still reaches the wall around it.
    const double reachBack = arc[first] - margin;
    const double reachAhead = arc[last] + margin;
    while (first > 0 && arc[first - 1] >= reachBack)
    {
      --first;
    }
    while (last + 1 < n && arc[last + 1] <= reachAhead)
    {
      ++last;
    }
    this->Windows.emplace_back(first, last);
  }
  for (const auto& actor : this->Actors)
  {
    auto* mesh = actor && actor->GetMapper()
      ? vtkPolyData::SafeDownCast(actor->GetMapper()->GetInputDataObject(0, 0))
      : nullptr;
    if (!mesh || mesh->GetNumberOfPoints() == 0)
    {
      continue;
    }
    Part part{ actor, n, -1 };
    const vtkIdType count = mesh->GetNumberOfPoints();
    const vtkIdType stride = std::max<vtkIdType>(1, count / 4000);
    for (vtkIdType p = 0; p < count; p += stride)
    {
      Eigen::Vector3d x;
      mesh->GetPoint(p, x.data());
      const int nearest = this->NearestSample(x);
      part.First = std::min(part.First, nearest);
      part.Last = std::max(part.Last, nearest);
    }
    this->Parts.push_back(part);
  }
}

int vtkLumenPathCuller::NearestSample(const Eigen::Vector3d& x) const
{
  int nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < this->Samples.size(); ++i)
  {
    const double d2 = (this->Samples[i] - x).squaredNorm();
    if (d2 < best)
    {
      best = d2;
      nearest = static_cast<int>(i);
    }
  }
  return nearest;
}

double vtkLumenPathCuller::Cull(vtkRenderer* ren, vtkProp** propList, int& listLength, int&)
{
  this->NumberOfCulled = 0;
  if (!lumen::rendering::IsMoving(ren) || !ren->GetActiveCamera())
  {
    return 0.0;
  }
  if (!this->Built)
  {
    this->Build();
  }
  if (this->Samples.empty())
  {
    return 0.0;
  }
  Eigen::Vector3d camera;
  ren->GetActiveCamera()->GetPosition(camera.data());
  const auto [first, last] = this->Windows[static_cast<size_t>(this->NearestSample(camera))];
  std::unordered_map<const vtkProp*, const Part*> parts;
  for (const Part& part : this->Parts)
  {
    parts.emplace(part.Actor, &part);
  }
  int kept = 0;
  for (int i = 0; i < listLength; ++i)
  {
    const auto found = parts.find(propList[i]);
    const bool visible =
      found == parts.end() || (found->second->Last >= first && found->second->First <= last);
    if (visible)
    {
      propList[kept++] = propList[i];
    }
    else
    {
      ++this->NumberOfCulled;
    }
  }
  listLength = kept;
  return 0.0;
}
