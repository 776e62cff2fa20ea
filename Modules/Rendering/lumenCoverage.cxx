#include "lumenCoverage.h"

#include "lumenError.h"
#include "lumenParse.h"
#include "lumenRayCaster.h"
#include "lumenWallLocator.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIdList.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSMPTools.h>
#include <vtkStaticPointLocator.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace lumen
{
namespace rendering
{

void CoverageParameters::Validate() const
{
  if (!(this->FieldOfView >= 30.0 && this->FieldOfView <= 170.0))
  {
    throw ParameterError("fov",
      "the field of view must be in [30, 170] degrees, got " + FormatNumber(this->FieldOfView));
  }
  if (!(this->ViewingDistance > 0.0) || !std::isfinite(this->ViewingDistance))
  {
    throw ParameterError("distance",
      "the viewing distance must be > 0 mm, got " + FormatNumber(this->ViewingDistance));
  }
  if (this->ImageSize < 64 || this->ImageSize > 4096)
  {
    throw ParameterError(
      "image_size", "must be in [64, 4096] pixels, got " + std::to_string(this->ImageSize));
  }
}

namespace
{
using Vec3 = std::array<double, 3>;

Vec3 Sub(const Vec3& a, const Vec3& b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}

double Dot(const Vec3& a, const Vec3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// The pose's unit view direction; throws when position and focal point coincide.
Vec3 ViewDirection(const ViewPose& pose)
{
  Vec3 d = Sub(pose.FocalPoint, pose.Position);
  if (vtkMath::Normalize(d.data()) <= 0.0)
  {
    throw ParameterError("pose", "the focal point equals the position");
  }
  return d;
}
} // namespace

struct Coverage::Internals
{
  vtkSmartPointer<vtkPolyData> Surface;
  CoverageParameters Parameters;
  VisibilityMethod Method = VisibilityMethod::RayCast;
  std::vector<double> Areas;
  std::vector<Vec3> Centroids;
  std::vector<Vec3> Normals;
  std::vector<unsigned char> Seen;
  vtkIdType Triangles = 0;
  double TotalArea = 0.0;
  // The triangles in cubes, each with the sphere around its centroids and how many of them are
  // unseen: a pose tests only the cubes in reach and in view, and Update only those with a
  // triangle left to see (along a fly-through most cubes in view have been seen whole).
  struct Block
  {
    std::vector<vtkIdType> Cells;
    Vec3 Centre{ 0.0, 0.0, 0.0 };
    double Radius = 0.0;
    vtkIdType Unseen = 0;
  };
  std::vector<Block> Blocks;
  std::vector<int> BlockOf; // per cell, -1 for a cell that is not a triangle
  std::unique_ptr<RayCaster> Caster;
  std::unique_ptr<WallLocator> Wall; // the ray cast's line-of-sight tests
  std::vector<std::vector<vtkIdType>> Neighbours;

  // Depth-buffer method.
  vtkSmartPointer<vtkRenderWindow> Window;
  // Made when a window is set: the ray cast needs no rendering classes.
  vtkSmartPointer<vtkRenderer> Renderer;
  struct DepthBin
  {
    vtkSmartPointer<vtkActor> Actor;
    std::array<double, 6> Bounds{};
  };
  std::vector<DepthBin> Bins;
  std::vector<float> Depth; // the depth buffer read back, [0, 1]
  bool DepthBinsBuilt = false;

  void ComputeGeometry();
  void BuildDepthBins();
  void BuildBlocks();
  /// Recounts each block's unseen triangles (after Reset or SetSeen).
  void CountUnseen();
  void MarkSeen(vtkIdType cell);
  /// Shows the bins within the viewing distance of `position`, hides the others.
  void ShowBinsNear(const Vec3& position);
  /// The triangles that pass the distance, field-of-view and facing tests (unsorted).
  std::vector<vtkIdType> Candidates(const ViewPose& pose, bool skipSeen) const;
  bool Passes(vtkIdType cell, const Vec3& position, const Vec3& view, double cosHalf) const;
  /// With `skipSeen`, triangles seen before are not cast again (and not listed).
  std::vector<vtkIdType> RayCastVisible(const ViewPose& pose, bool skipSeen) const;
  std::vector<vtkIdType> DepthBufferVisible(const ViewPose& pose, bool skipSeen);
};

void Coverage::Internals::ComputeGeometry()
{
  const vtkIdType n = this->Surface->GetNumberOfCells();
  this->Areas.assign(n, 0.0);
  this->Centroids.assign(n, Vec3{ 0.0, 0.0, 0.0 });
  this->Normals.assign(n, Vec3{ 0.0, 0.0, 0.0 });
  this->Seen.assign(n, 0);
  vtkPoints* points = this->Surface->GetPoints();
  double signedVolume = 0.0;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < n; ++c)
  {
    if (this->Surface->GetCellType(c) != VTK_TRIANGLE)
    {
      continue;
    }
    this->Surface->GetCellPoints(c, ids);
    Vec3 p[3];
    for (int k = 0; k < 3; ++k)
    {
      points->GetPoint(ids->GetId(k), p[k].data());
    }
    const Vec3 e1 = Sub(p[1], p[0]);
    const Vec3 e2 = Sub(p[2], p[0]);
    Vec3 normal;
    vtkMath::Cross(e1.data(), e2.data(), normal.data());
    const double twiceArea = vtkMath::Normalize(normal.data());
    this->Areas[c] = 0.5 * twiceArea;
    this->Normals[c] = normal;
    for (int k = 0; k < 3; ++k)
    {
      this->Centroids[c][k] = (p[0][k] + p[1][k] + p[2][k]) / 3.0;
    }
    Vec3 cross;
    vtkMath::Cross(p[1].data(), p[2].data(), cross.data());
    signedVolume += Dot(p[0], cross) / 6.0;
    this->TotalArea += this->Areas[c];
    ++this->Triangles;
  }
  // A closed surface whose triangles wind clockwise seen from outside has a negative volume:
  // flip its normals so that they point outward either way.
  if (signedVolume < 0.0)
  {
    for (Vec3& normal : this->Normals)
    {
      normal = { -normal[0], -normal[1], -normal[2] };
    }
  }
  this->BuildBlocks();
}

void Coverage::Internals::BuildBlocks()
{
  const vtkIdType n = static_cast<vtkIdType>(this->Areas.size());
  double bounds[6];
  this->Surface->GetBounds(bounds);
  // A tenth of the viewing distance: small enough for the cone test to discard most of a
  // sphere of that radius, large enough that there are few cubes to test.
  const double side = 0.1 * this->Parameters.ViewingDistance;
  int bins[3];
  for (int k = 0; k < 3; ++k)
  {
    bins[k] = std::max(
      1, std::min(1024, static_cast<int>(std::ceil((bounds[2 * k + 1] - bounds[2 * k]) / side))));
  }
  std::unordered_map<size_t, int> index;
  this->BlockOf.assign(n, -1);
  for (vtkIdType c = 0; c < n; ++c)
  {
    if (this->Areas[c] <= 0.0)
    {
      continue;
    }
    size_t key = 0;
    for (int k = 2; k >= 0; --k)
    {
      const int i = std::min(
        bins[k] - 1, std::max(0, static_cast<int>((this->Centroids[c][k] - bounds[2 * k]) / side)));
      key = key * static_cast<size_t>(bins[k]) + static_cast<size_t>(i);
    }
    const auto found = index.emplace(key, static_cast<int>(this->Blocks.size()));
    if (found.second)
    {
      this->Blocks.emplace_back();
    }
    this->BlockOf[c] = found.first->second;
    this->Blocks[found.first->second].Cells.push_back(c);
  }
  for (Block& block : this->Blocks)
  {
    double box[6] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN,
      VTK_DOUBLE_MAX, VTK_DOUBLE_MIN };
    for (vtkIdType c : block.Cells)
    {
      for (int k = 0; k < 3; ++k)
      {
        box[2 * k] = std::min(box[2 * k], this->Centroids[c][k]);
        box[2 * k + 1] = std::max(box[2 * k + 1], this->Centroids[c][k]);
      }
    }
    block.Centre = { 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.5 * (box[4] + box[5]) };
    for (vtkIdType c : block.Cells)
    {
      const Vec3 d = Sub(this->Centroids[c], block.Centre);
      block.Radius = std::max(block.Radius, std::sqrt(Dot(d, d)));
    }
    block.Unseen = static_cast<vtkIdType>(block.Cells.size());
  }
}

void Coverage::Internals::CountUnseen()
{
  for (Block& block : this->Blocks)
  {
    block.Unseen = 0;
    for (vtkIdType c : block.Cells)
    {
      block.Unseen += this->Seen[c] == 0;
    }
  }
}

void Coverage::Internals::MarkSeen(vtkIdType cell)
{
  if (!this->Seen[cell])
  {
    this->Seen[cell] = 1;
    --this->Blocks[this->BlockOf[cell]].Unseen;
  }
}

bool Coverage::Internals::Passes(
  vtkIdType cell, const Vec3& position, const Vec3& view, double cosHalf) const
{
  if (this->Areas[cell] <= 0.0)
  {
    return false;
  }
  const Vec3 d = Sub(this->Centroids[cell], position);
  const double distance = std::sqrt(Dot(d, d));
  if (distance > this->Parameters.ViewingDistance || distance <= 0.0)
  {
    return false;
  }
  // Inside the cone and looking at the wall's inner side (outward normal away from the camera).
  return Dot(d, view) >= cosHalf * distance && Dot(d, this->Normals[cell]) > 0.0;
}

std::vector<vtkIdType> Coverage::Internals::Candidates(const ViewPose& pose, bool skipSeen) const
{
  const Vec3 view = ViewDirection(pose);
  const double half = vtkMath::RadiansFromDegrees(0.5 * this->Parameters.FieldOfView);
  const double cosHalf = std::cos(half);
  std::vector<vtkIdType> result;
  for (const Block& block : this->Blocks)
  {
    if (skipSeen && block.Unseen == 0)
    {
      continue;
    }
    // The block's sphere beyond the distance, or wholly outside the cone, holds no candidate.
    const Vec3 d = Sub(block.Centre, pose.Position);
    const double distance = std::sqrt(Dot(d, d));
    if (distance - block.Radius > this->Parameters.ViewingDistance)
    {
      continue;
    }
    if (distance > block.Radius)
    {
      const double angle = std::acos(std::max(-1.0, std::min(1.0, Dot(d, view) / distance)));
      if (angle - std::asin(block.Radius / distance) > half)
      {
        continue;
      }
    }
    for (vtkIdType cell : block.Cells)
    {
      if (!(skipSeen && this->Seen[cell]) && this->Passes(cell, pose.Position, view, cosHalf))
      {
        result.push_back(cell);
      }
    }
  }
  return result;
}

std::vector<vtkIdType> Coverage::Internals::RayCastVisible(
  const ViewPose& pose, bool skipSeen) const
{
  const std::vector<vtkIdType> candidates = this->Candidates(pose, skipSeen);
  std::vector<unsigned char> visible(candidates.size(), 0);
  const Eigen::Vector3d p(pose.Position[0], pose.Position[1], pose.Position[2]);
  vtkSMPTools::For(0, static_cast<vtkIdType>(candidates.size()),
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType i = begin; i < end; ++i)
      {
        const Vec3& c = this->Centroids[candidates[i]];
        const Eigen::Vector3d d = Eigen::Vector3d(c[0], c[1], c[2]) - p;
        // Seen when no wall crosses the line of sight before the centroid: the segment stops
        // 1e-4 of its length short of it, where the triangle's own plane is (a neighbour met
        // that close to the centroid does not hide it).
        visible[i] = !this->Wall->HitsSegment(p, d, 1.0 - 1e-4);
      }
    });
  std::vector<vtkIdType> result;
  for (size_t i = 0; i < candidates.size(); ++i)
  {
    if (visible[i])
    {
      result.push_back(candidates[i]);
    }
  }
  std::sort(result.begin(), result.end());
  return result;
}

void Coverage::Internals::BuildDepthBins()
{
  // The triangles in cubes of half the viewing distance, one unlit actor each (only the depth
  // they leave behind is read): a frame draws only the cubes within the viewing distance, a
  // small part of a whole colon, and VTK's frustum culling drops those behind the camera.
  double bounds[6];
  this->Surface->GetBounds(bounds);
  const double side = 0.5 * this->Parameters.ViewingDistance;
  int bins[3];
  for (int k = 0; k < 3; ++k)
  {
    bins[k] = std::max(1, static_cast<int>(std::ceil((bounds[2 * k + 1] - bounds[2 * k]) / side)));
  }
  std::vector<std::vector<vtkIdType>> members(static_cast<size_t>(bins[0]) * bins[1] * bins[2]);
  for (vtkIdType c = 0; c < this->Surface->GetNumberOfCells(); ++c)
  {
    if (this->Areas[c] <= 0.0)
    {
      continue;
    }
    int ijk[3];
    for (int k = 0; k < 3; ++k)
    {
      ijk[k] = std::min(
        bins[k] - 1, std::max(0, static_cast<int>((this->Centroids[c][k] - bounds[2 * k]) / side)));
    }
    members[(static_cast<size_t>(ijk[2]) * bins[1] + ijk[1]) * bins[0] + ijk[0]].push_back(c);
  }
  this->Renderer = vtkSmartPointer<vtkRenderer>::New();
  this->Renderer->SetBackground(0.0, 0.0, 0.0);
  this->Renderer->UseFXAAOff();
  this->Renderer->AutomaticLightCreationOff();
  vtkPoints* points = this->Surface->GetPoints();
  vtkNew<vtkIdList> ids;
  for (const std::vector<vtkIdType>& cells : members)
  {
    if (cells.empty())
    {
      continue;
    }
    // The bin's own points only: each mapper uploads all the points of its input.
    std::unordered_map<vtkIdType, vtkIdType> local;
    vtkNew<vtkPoints> binPoints;
    vtkNew<vtkCellArray> polys;
    for (vtkIdType c : cells)
    {
      this->Surface->GetCellPoints(c, ids);
      vtkIdType triangle[3];
      for (int k = 0; k < 3; ++k)
      {
        const auto inserted = local.emplace(ids->GetId(k), binPoints->GetNumberOfPoints());
        if (inserted.second)
        {
          binPoints->InsertNextPoint(points->GetPoint(ids->GetId(k)));
        }
        triangle[k] = inserted.first->second;
      }
      polys->InsertNextCell(3, triangle);
    }
    vtkNew<vtkPolyData> mesh;
    mesh->SetPoints(binPoints);
    mesh->SetPolys(polys);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(mesh);
    mapper->ScalarVisibilityOff();
    mapper->StaticOn();
    DepthBin bin;
    bin.Actor = vtkSmartPointer<vtkActor>::New();
    bin.Actor->SetMapper(mapper);
    bin.Actor->GetProperty()->LightingOff();
    bin.Actor->GetProperty()->BackfaceCullingOff();
    mesh->GetBounds(bin.Bounds.data());
    this->Renderer->AddActor(bin.Actor);
    this->Bins.push_back(bin);
  }
}

void Coverage::Internals::ShowBinsNear(const Vec3& position)
{
  const double reach2 = this->Parameters.ViewingDistance * this->Parameters.ViewingDistance;
  for (DepthBin& bin : this->Bins)
  {
    // Distance from the camera to the bin's box: a bin farther than the viewing distance holds
    // no triangle that is seen or that hides one that is.
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      const double below = bin.Bounds[2 * k] - position[k];
      const double above = position[k] - bin.Bounds[2 * k + 1];
      const double outside = std::max(0.0, std::max(below, above));
      d2 += outside * outside;
    }
    bin.Actor->SetVisibility(d2 <= reach2);
  }
}

std::vector<vtkIdType> Coverage::Internals::DepthBufferVisible(const ViewPose& pose, bool skipSeen)
{
  if (!this->Window)
  {
    throw Error("coverage: the depth-buffer method needs a render window (SetRenderWindow)");
  }
  const Vec3 view = ViewDirection(pose);
  // The camera's frame: up made perpendicular to the view (any perpendicular when parallel: the
  // field of view is round), right = view x up as in OpenGL's eye coordinates.
  Vec3 up = pose.ViewUp;
  const double along = Dot(up, view);
  for (int k = 0; k < 3; ++k)
  {
    up[k] -= along * view[k];
  }
  if (vtkMath::Normalize(up.data()) < 1e-6)
  {
    Vec3 v = view;
    Vec3 other;
    vtkMath::Perpendiculars(v.data(), up.data(), other.data(), 0.0);
  }
  Vec3 right;
  vtkMath::Cross(view.data(), up.data(), right.data());
  vtkCamera* camera = this->Renderer->GetActiveCamera();
  camera->SetPosition(pose.Position.data());
  camera->SetFocalPoint(
    pose.Position[0] + view[0], pose.Position[1] + view[1], pose.Position[2] + view[2]);
  camera->SetViewUp(up.data());
  camera->SetViewAngle(this->Parameters.FieldOfView);
  // Far enough for a triangle whose centroid is at the viewing distance to be drawn whole.
  const double nearPlane = 1e-3 * this->Parameters.ViewingDistance;
  const double farPlane = 1.5 * this->Parameters.ViewingDistance;
  camera->SetClippingRange(nearPlane, farPlane);
  this->ShowBinsNear(pose.Position);
  this->Window->Render();
  const int size = this->Parameters.ImageSize;
  this->Depth.resize(static_cast<size_t>(size) * size);
  this->Window->GetZbufferData(0, 0, size - 1, size - 1, this->Depth.data());

  // A candidate is seen when its centroid is no deeper than the nearest wall drawn around its
  // pixel: the deepest of the 3 x 3 pixels around it, since at grazing angles the depth changes
  // by more than a millimetre from one pixel to the next.
  const double tanHalf = std::tan(vtkMath::RadiansFromDegrees(0.5 * this->Parameters.FieldOfView));
  const auto eyeDepth = [&](float z)
  {
    const double ndc = 2.0 * z - 1.0;
    return 2.0 * nearPlane * farPlane / (farPlane + nearPlane - ndc * (farPlane - nearPlane));
  };
  std::vector<vtkIdType> result;
  for (vtkIdType cell : this->Candidates(pose, skipSeen))
  {
    const Vec3 d = Sub(this->Centroids[cell], pose.Position);
    const double ze = Dot(d, view);
    const int px =
      static_cast<int>(std::floor((Dot(d, right) / (ze * tanHalf) + 1.0) * 0.5 * size));
    const int py = static_cast<int>(std::floor((Dot(d, up) / (ze * tanHalf) + 1.0) * 0.5 * size));
    float deepest = 0.0f;
    for (int y = std::max(0, py - 1); y <= std::min(size - 1, py + 1); ++y)
    {
      for (int x = std::max(0, px - 1); x <= std::min(size - 1, px + 1); ++x)
      {
        deepest = std::max(deepest, this->Depth[static_cast<size_t>(y) * size + x]);
      }
    }
    if (ze <= eyeDepth(deepest) * 1.002)
    {
      result.push_back(cell);
    }
  }
  std::sort(result.begin(), result.end());
  return result;
}

Coverage::Coverage(vtkPolyData* surface, const CoverageParameters& parameters)
  : I(new Internals)
{
  parameters.Validate();
  if (!surface || surface->GetNumberOfCells() == 0)
  {
    throw Error("coverage: the surface has no triangles");
  }
  this->I->Parameters = parameters;
  this->I->Surface = vtkSmartPointer<vtkPolyData>::New();
  this->I->Surface->ShallowCopy(surface);
  this->I->ComputeGeometry();
  if (this->I->Triangles == 0 || this->I->TotalArea <= 0.0)
  {
    throw Error("coverage: the surface has no triangles (of non-zero area)");
  }
  this->I->Caster = std::make_unique<RayCaster>(this->I->Surface);
  this->I->Wall = std::make_unique<WallLocator>(this->I->Surface);
}

Coverage::~Coverage()
{
  if (this->I->Window)
  {
    this->I->Window->RemoveRenderer(this->I->Renderer);
  }
}

void Coverage::SetMethod(VisibilityMethod method)
{
  this->I->Method = method;
}

VisibilityMethod Coverage::GetMethod() const
{
  return this->I->Method;
}

void Coverage::SetRenderWindow(vtkRenderWindow* window)
{
  if (this->I->Window)
  {
    this->I->Window->RemoveRenderer(this->I->Renderer);
  }
  this->I->Window = window;
  if (!window)
  {
    return;
  }
  if (!this->I->DepthBinsBuilt)
  {
    this->I->BuildDepthBins();
    this->I->DepthBinsBuilt = true;
  }
  window->SetSize(this->I->Parameters.ImageSize, this->I->Parameters.ImageSize);
  window->AddRenderer(this->I->Renderer);
}

std::vector<vtkIdType> Coverage::Visible(const ViewPose& pose)
{
  return this->I->Method == VisibilityMethod::RayCast ? this->I->RayCastVisible(pose, false)
                                                      : this->I->DepthBufferVisible(pose, false);
}

std::vector<vtkIdType> Coverage::VisibleUnseen(const ViewPose& pose)
{
  // A ray per triangle is the cost of the ray cast: triangles seen already need none.
  return this->I->Method == VisibilityMethod::RayCast ? this->I->RayCastVisible(pose, true)
                                                      : this->I->DepthBufferVisible(pose, true);
}

vtkIdType Coverage::Update(const ViewPose& pose)
{
  vtkIdType added = 0;
  for (vtkIdType cell : this->VisibleUnseen(pose))
  {
    added += this->I->Seen[cell] == 0;
    this->I->MarkSeen(cell);
  }
  return added;
}

void Coverage::Update(const std::vector<ViewPose>& poses, const Progress& progress)
{
  for (size_t i = 0; i < poses.size(); ++i)
  {
    this->Update(poses[i]);
    progress.Report(double(i + 1) / double(poses.size()));
  }
}

void Coverage::Reset()
{
  std::fill(this->I->Seen.begin(), this->I->Seen.end(), 0);
  this->I->CountUnseen();
}

const std::vector<unsigned char>& Coverage::GetSeen() const
{
  return this->I->Seen;
}

void Coverage::SetSeen(const std::vector<unsigned char>& seen)
{
  if (seen.size() != this->I->Seen.size())
  {
    throw Error("coverage: " + std::to_string(seen.size()) + " seen flags for a surface of " +
      std::to_string(this->I->Seen.size()) + " cells");
  }
  for (size_t c = 0; c < seen.size(); ++c)
  {
    this->I->Seen[c] = seen[c] && this->I->Areas[c] > 0.0;
  }
  this->I->CountUnseen();
}

CoverageFigures Coverage::GetFigures() const
{
  CoverageFigures figures;
  figures.TotalArea = this->I->TotalArea;
  figures.Triangles = this->I->Triangles;
  for (size_t c = 0; c < this->I->Seen.size(); ++c)
  {
    if (this->I->Seen[c])
    {
      figures.SeenArea += this->I->Areas[c];
      ++figures.SeenTriangles;
    }
  }
  return figures;
}

vtkSmartPointer<vtkPolyData> Coverage::GetSeenSurface() const
{
  auto result = vtkSmartPointer<vtkPolyData>::New();
  result->ShallowCopy(this->I->Surface);
  vtkNew<vtkUnsignedCharArray> seen;
  seen->SetName("Seen");
  seen->SetNumberOfTuples(static_cast<vtkIdType>(this->I->Seen.size()));
  std::copy(this->I->Seen.begin(), this->I->Seen.end(), seen->GetPointer(0));
  result->GetCellData()->AddArray(seen);
  return result;
}

vtkPolyData* Coverage::GetSurface() const
{
  return this->I->Surface;
}

const CoverageParameters& Coverage::GetParameters() const
{
  return this->I->Parameters;
}

const std::vector<double>& Coverage::GetAreas() const
{
  return this->I->Areas;
}

const std::vector<std::array<double, 3>>& Coverage::GetCentroids() const
{
  return this->I->Centroids;
}

const std::vector<std::array<double, 3>>& Coverage::GetNormals() const
{
  return this->I->Normals;
}

const std::vector<vtkIdType>& Coverage::GetEdgeNeighbours(vtkIdType cell)
{
  if (this->I->Neighbours.empty())
  {
    // Every triangle edge as (smaller point, larger point, cell), sorted: equal keys share an
    // edge.
    struct Edge
    {
      vtkIdType A, B, Cell;
      bool operator<(const Edge& o) const { return A != o.A ? A < o.A : B < o.B; }
    };
    std::vector<Edge> edges;
    vtkPolyData* surface = this->I->Surface;
    const vtkIdType n = surface->GetNumberOfCells();
    edges.reserve(3 * n);
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < n; ++c)
    {
      if (this->I->Areas[c] <= 0.0)
      {
        continue;
      }
      surface->GetCellPoints(c, ids);
      for (int k = 0; k < 3; ++k)
      {
        const vtkIdType a = ids->GetId(k);
        const vtkIdType b = ids->GetId((k + 1) % 3);
        edges.push_back({ std::min(a, b), std::max(a, b), c });
      }
    }
    std::sort(edges.begin(), edges.end());
    this->I->Neighbours.assign(n, {});
    for (size_t i = 0; i < edges.size();)
    {
      size_t j = i + 1;
      while (j < edges.size() && edges[j].A == edges[i].A && edges[j].B == edges[i].B)
      {
        ++j;
      }
      for (size_t u = i; u < j; ++u)
      {
        for (size_t v = i; v < j; ++v)
        {
          if (u != v)
          {
            this->I->Neighbours[edges[u].Cell].push_back(edges[v].Cell);
          }
        }
      }
      i = j;
    }
  }
  return this->I->Neighbours[cell];
}

vtkIdType Coverage::CastRay(const std::array<double, 3>& from, const std::array<double, 3>& to,
  std::array<double, 3>* hit) const
{
  return this->I->Caster->Cast(from, to, hit);
}

} // namespace rendering
} // namespace lumen
