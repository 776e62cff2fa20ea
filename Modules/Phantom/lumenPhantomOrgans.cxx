// Rasterising the airway and colon trees (lumenPhantomTubes.h) into a CT volume, the truth mask
// and the centrelines, as lumenPhantom.cxx does for the upper-GI anatomy: each slice on its own
// (threads give the same bytes), every round cone whose box reaches the slice updates the signed
// distance in its box, the tissues follow from that distance (lumen, wall, fat) and from the
// organ's surroundings, each boundary blended over the voxel's width along its normal.
#include "lumenPhantom.h"
#include "lumenPhantomInternal.h"
#include "lumenPhantomTubes.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyLine.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace lumen
{
namespace phantom
{
namespace detail
{
namespace
{

constexpr double ColonFat = 10.0; ///< pericolic fat around the colon's wall (mm)
constexpr double CTSoftTissue = 40.0;
constexpr double CTAir = -1000.0;
constexpr double CTFat = -100.0;
constexpr double CTLung = -850.0;    ///< parenchyma's mean
constexpr double CTLungSlope = 40.0; ///< HU denser from anterior to posterior (dependent lung)
constexpr double MediastinumMargin = 10.0; ///< soft tissue around the trachea above the carina

struct Cone
{
  int Branch, Node;
  Eigen::Vector3d Lo, Hi; ///< box of the cone, its wall, fat and blending band
};

struct TubeRasteriser
{
  const TubeTree& Tree;
  ImageGeometry Grid;
  Eigen::Vector3d Centre;
  bool Airway = false;
  double Noise = 0.0;
  std::uint64_t SeedKey = 0;
  short* CT = nullptr;
  unsigned char* Mask = nullptr;
  std::vector<Cone> Cones;
  double Fat = 0.0;
  double HalfHeight = 1.0; ///< half the field of view along y (the lung's density gradient)

  void Prepare()
  {
    this->Fat = this->Airway ? 0.0 : ColonFat;
    const double blur = *std::max_element(this->Grid.Spacing.begin(), this->Grid.Spacing.end());
    for (size_t b = 0; b < this->Tree.Branches.size(); ++b)
    {
      const TubeBranch& branch = this->Tree.Branches[b];
      const double band = branch.Wall + this->Fat + blur;
      for (size_t i = 0; i + 1 < branch.Nodes.size(); ++i)
      {
        const TubeNode& n0 = branch.Nodes[i];
        const TubeNode& n1 = branch.Nodes[i + 1];
        const Eigen::Vector3d r0 = Eigen::Vector3d::Constant(n0.Radius + band);
        const Eigen::Vector3d r1 = Eigen::Vector3d::Constant(n1.Radius + band);
        this->Cones.push_back({ static_cast<int>(b), static_cast<int>(i),
          (n0.Point - r0).cwiseMin(n1.Point - r1), (n0.Point + r0).cwiseMax(n1.Point + r1) });
      }
    }
  }

  /// The tissue outside the organ's wall (and fat): lung parenchyma, denser posteriorly, with
  /// the mediastinum's soft tissue around the trachea; soft tissue around the colon.
  double Surroundings(const Eigen::Vector3d& x) const
  {
    if (!this->Airway)
    {
      return CTSoftTissue;
    }
    const TubeBranch& trachea = this->Tree.Branches.front();
    const Eigen::Vector3d& top = trachea.Nodes.front().Point;
    const double carina = trachea.Nodes.back().Point.z();
    const double r = trachea.Nodes.front().Radius + trachea.Wall + MediastinumMargin;
    if (x.z() > carina + 2.0 * r && (x - top).head<2>().norm() < r)
    {
      return CTSoftTissue;
    }
    return CTLung + CTLungSlope * std::clamp(x.y() / this->HalfHeight, -1.0, 1.0);
  }

  void Fill(
    int k, std::vector<float>& distance, std::vector<float>& wall, std::vector<float>& width) const
  {
    const int nx = this->Grid.Size[0];
    const int ny = this->Grid.Size[1];
    const Eigen::Vector3d spacing(
      this->Grid.Spacing[0], this->Grid.Spacing[1], this->Grid.Spacing[2]);
    const Eigen::Vector3d origin =
      Eigen::Vector3d(this->Grid.Origin[0], this->Grid.Origin[1], this->Grid.Origin[2]) -
      this->Centre;
    const double z = origin.z() + k * spacing.z();
    std::fill(distance.begin(), distance.end(), std::numeric_limits<float>::infinity());
    for (const Cone& cone : this->Cones)
    {
      if (z < cone.Lo.z() || z > cone.Hi.z())
      {
        continue;
      }
      const TubeBranch& b = this->Tree.Branches[static_cast<size_t>(cone.Branch)];
      const TubeNode& n0 = b.Nodes[static_cast<size_t>(cone.Node)];
      const TubeNode& n1 = b.Nodes[static_cast<size_t>(cone.Node) + 1];
      const int i0 =
        std::max(0, static_cast<int>(std::ceil((cone.Lo.x() - origin.x()) / spacing.x())));
      const int i1 =
        std::min(nx - 1, static_cast<int>(std::floor((cone.Hi.x() - origin.x()) / spacing.x())));
      const int j0 =
        std::max(0, static_cast<int>(std::ceil((cone.Lo.y() - origin.y()) / spacing.y())));
      const int j1 =
        std::min(ny - 1, static_cast<int>(std::floor((cone.Hi.y() - origin.y()) / spacing.y())));
      for (int j = j0; j <= j1; ++j)
      {
        for (int i = i0; i <= i1; ++i)
        {
          const Eigen::Vector3d x(origin.x() + i * spacing.x(), origin.y() + j * spacing.y(), z);
          double t = 0.0;
          const double d = RoundConeDistance(x, n0.Point, n1.Point, n0.Radius, n1.Radius, t);
          const size_t index = static_cast<size_t>(j) * nx + i;
          if (d < distance[index])
          {
            const Eigen::Vector3d away = x - (n0.Point + t * (n1.Point - n0.Point));
            const double norm = std::max(away.norm(), 1e-12);
            distance[index] = static_cast<float>(d);
            wall[index] = static_cast<float>(b.Wall);
            width[index] = static_cast<float>(away.cwiseAbs().dot(spacing) / norm);
          }
        }
      }
    }
    const size_t sliceOffset = static_cast<size_t>(k) * nx * ny;
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const size_t index = static_cast<size_t>(j) * nx + i;
        const Eigen::Vector3d x(origin.x() + i * spacing.x(), origin.y() + j * spacing.y(), z);
        Value v{ { static_cast<float>(this->Surroundings(x)), 0.f, 0.f } };
        const double d = distance[index];
        unsigned char inside = 0;
        if (std::isfinite(d))
        {
          const double w = std::max<double>(width[index], 1e-6);
          if (this->Fat > 0.0)
          {
            Blend(v, { { static_cast<float>(CTFat), 0.f, 0.f } },
              Inside(d - wall[index] - this->Fat, w));
          }
          Blend(v, { { static_cast<float>(CTSoftTissue), 0.f, 0.f } }, Inside(d - wall[index], w));
          Blend(v, { { static_cast<float>(CTAir), 0.f, 0.f } }, Inside(d, w));
          inside = d < 0.0 ? 1 : 0;
        }
        const size_t voxel = sliceOffset + index;
        this->Mask[voxel] = inside;
        double value = v.C[0];
        if (this->Noise > 0.0)
        {
          value += this->Noise * Gaussian(this->SeedKey, voxel);
        }
        this->CT[voxel] = static_cast<short>(std::lround(std::clamp(value, -32768.0, 32767.0)));
      }
    }
  }
};

/// One polyline per branch, sampled every 0.5 mm or less (a child's first point is its parent's
/// last), in the volume's frame: point data Radius (the largest ball there inside the lumen,
/// exact), ArcLength (from the root's start along the route) and BranchId; cell data BranchId
/// and Generation.
vtkSmartPointer<vtkPolyData> TreeCenterline(const TubeTree& tree, const Eigen::Vector3d& centre)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("Radius");
  vtkNew<vtkDoubleArray> arcLength;
  arcLength->SetName("ArcLength");
  vtkNew<vtkIntArray> pointBranch;
  pointBranch->SetName("BranchId");
  vtkNew<vtkIntArray> cellBranch;
  cellBranch->SetName("BranchId");
  vtkNew<vtkIntArray> generation;
  generation->SetName("Generation");
  vtkNew<vtkCellArray> lines;
  std::vector<double> startS(tree.Branches.size(), 0.0);
  for (size_t b = 0; b < tree.Branches.size(); ++b)
  {
    const TubeBranch& branch = tree.Branches[b];
    if (branch.Parent >= 0)
    {
      const size_t parent = static_cast<size_t>(branch.Parent);
      startS[b] = startS[parent] + tree.Branches[parent].Length();
    }
    vtkNew<vtkPolyLine> line;
    const auto add = [&](const Eigen::Vector3d& p, double s)
    {
      const double r = -tree.Evaluate(p).Distance;
      const Eigen::Vector3d q = centre + p;
      line->GetPointIds()->InsertNextId(points->InsertNextPoint(q.data()));
      radius->InsertNextValue(r);
      arcLength->InsertNextValue(startS[b] + s);
      pointBranch->InsertNextValue(static_cast<int>(b));
    };
    add(branch.Nodes.front().Point, 0.0);
    for (size_t i = 0; i + 1 < branch.Nodes.size(); ++i)
    {
      const TubeNode& n0 = branch.Nodes[i];
      const TubeNode& n1 = branch.Nodes[i + 1];
      const int steps = std::max(1, static_cast<int>(std::ceil((n1.S - n0.S) / 0.5)));
      for (int k = 1; k <= steps; ++k)
      {
        const double u = static_cast<double>(k) / steps;
        add(n0.Point + u * (n1.Point - n0.Point), n0.S + u * (n1.S - n0.S));
      }
    }
    lines->InsertNextCell(line);
    cellBranch->InsertNextValue(static_cast<int>(b));
    generation->InsertNextValue(branch.Generation);
  }
  auto centerline = vtkSmartPointer<vtkPolyData>::New();
  centerline->SetPoints(points);
  centerline->SetLines(lines);
  centerline->GetPointData()->AddArray(radius);
  centerline->GetPointData()->AddArray(arcLength);
  centerline->GetPointData()->AddArray(pointBranch);
  centerline->GetCellData()->AddArray(cellBranch);
  centerline->GetCellData()->AddArray(generation);
  return centerline;
}

/// The point at arc length s along a branch and the radius there.
TubeNode BranchPoint(const TubeBranch& branch, double s)
{
  for (size_t i = 0; i + 1 < branch.Nodes.size(); ++i)
  {
    const TubeNode& n0 = branch.Nodes[i];
    const TubeNode& n1 = branch.Nodes[i + 1];
    if (s <= n1.S || i + 2 == branch.Nodes.size())
    {
      const double u = n1.S > n0.S ? std::clamp((s - n0.S) / (n1.S - n0.S), 0.0, 1.0) : 0.0;
      return { n0.Point + u * (n1.Point - n0.Point), n0.Radius + u * (n1.Radius - n0.Radius), s };
    }
  }
  return branch.Nodes.front();
}

Json TreeSeeds(
  const TubeTree& tree, bool airway, const Eigen::Vector3d& centre, const ImageGeometry& grid)
{
  Json seeds;
  seeds["frame"] = "LPS, mm";
  const TubeBranch& root = tree.Branches.front();
  seeds["start"] =
    PointJson("start", centre + root.Nodes.front().Point, root.Nodes.front().Radius, 0.0, grid);
  // The end: the tip farthest along its route from the start.
  int farthest = 0;
  double farthestS = -1.0;
  std::vector<double> tipS(tree.Branches.size(), 0.0);
  for (size_t b = 0; b < tree.Branches.size(); ++b)
  {
    const int parent = tree.Branches[b].Parent;
    tipS[b] = (parent >= 0 ? tipS[static_cast<size_t>(parent)] : 0.0) + tree.Branches[b].Length();
    if (tree.Branches[b].Children.empty() && tipS[b] > farthestS)
    {
      farthestS = tipS[b];
      farthest = static_cast<int>(b);
    }
  }
  const TubeNode& tip = tree.Branches[static_cast<size_t>(farthest)].Nodes.back();
  seeds["end"] = PointJson("end", centre + tip.Point, tip.Radius, farthestS, grid);
  seeds["end"]["branch"] = farthest;
  seeds["seeds"] = Json::array();
  seeds["segments"] = Json::array();
  if (airway)
  {
    // A bubble in the trachea, each main and each lobar bronchus; the front finds the rest.
    seeds["branches"] = Json::array();
    for (size_t b = 0; b < tree.Branches.size(); ++b)
    {
      const TubeBranch& branch = tree.Branches[b];
      const double length = branch.Length();
      const double s0 = tipS[b] - length;
      if (branch.Generation <= 2)
      {
        const TubeNode mid = BranchPoint(branch, 0.5 * length);
        seeds["seeds"].push_back(
          PointJson(branch.Name, centre + mid.Point, 0.5 * mid.Radius, s0 + 0.5 * length, grid));
      }
      const Eigen::Vector3d a = centre + branch.Nodes.front().Point;
      const Eigen::Vector3d e = centre + branch.Nodes.back().Point;
      seeds["branches"].push_back(
        { { "id", b }, { "name", branch.Name }, { "parent", branch.Parent },
          { "generation", branch.Generation }, { "radius", branch.Nodes.front().Radius },
          { "wall", branch.Wall }, { "length", length }, { "begin", { a.x(), a.y(), a.z() } },
          { "end", { e.x(), e.y(), e.z() } }, { "children", branch.Children } });
    }
  }
  for (const TubeSegment& segment : tree.Segments)
  {
    const TubeNode mid = BranchPoint(
      tree.Branches[static_cast<size_t>(segment.Branch)], 0.5 * (segment.Begin + segment.End));
    seeds["seeds"].push_back(
      PointJson(segment.Name, centre + mid.Point, 0.5 * mid.Radius, mid.S, grid));
    seeds["segments"].push_back(
      { { "name", segment.Name }, { "begin", segment.Begin }, { "end", segment.End } });
  }
  seeds["centerline_length"] = tree.TotalLength();
  seeds["generations"] = tree.Generations();
  return seeds;
}

} // namespace
} // namespace detail

const TubeTree& OrganTree(const std::string& organ, bool collapsed)
{
  static const TubeTree airway = MakeAirwayTree(4);
  static const TubeTree colon = MakeColon(false);
  static const TubeTree collapsedColon = MakeColon(true);
  if (organ == "airway")
  {
    return airway;
  }
  return collapsed ? collapsedColon : colon;
}

namespace detail
{

Phantom GenerateTubePhantom(
  const PhantomParameters& parameters, const Progress& progress, unsigned int threads)
{
  const bool airway = parameters.Organ == "airway";
  const TubeTree& tree = OrganTree(parameters.Organ, parameters.Collapsed);
  const ImageGeometry grid = GetGrid(parameters);
  const Eigen::Vector3d centre(FieldOfViewCentre[0], FieldOfViewCentre[1], FieldOfViewCentre[2]);

  Phantom result;
  result.Parameters = parameters;
  result.Volume = NewImage(grid, VTK_SHORT, 1);
  result.Volume->GetPointData()->GetScalars()->SetName("HU");
  result.Mask = NewImage(grid, VTK_UNSIGNED_CHAR, 1);
  result.Mask->GetPointData()->GetScalars()->SetName("Lumen");

  TubeRasteriser rasteriser{ tree, grid, centre };
  rasteriser.Airway = airway;
  rasteriser.Noise = parameters.NoiseHU;
  rasteriser.SeedKey = SplitMix(0x6C756D656E000000ull ^ parameters.Seed);
  rasteriser.CT = static_cast<short*>(result.Volume->GetScalarPointer());
  rasteriser.Mask = static_cast<unsigned char*>(result.Mask->GetScalarPointer());
  rasteriser.HalfHeight = 0.5 * FieldOfViewOf(parameters.Organ)[1];
  rasteriser.Prepare();
  FillSlices(rasteriser, grid, progress, threads);

  result.Centerline = TreeCenterline(tree, centre);
  result.Seeds = TreeSeeds(tree, airway, centre, grid);
  result.Seeds["organ"] = parameters.Organ;
  // The union of the round cones has no closed-form volume: the exact mask's.
  const auto* mask = rasteriser.Mask;
  const size_t voxels = static_cast<size_t>(grid.Size[0]) * grid.Size[1] * grid.Size[2];
  result.AnalyticLumenVolumeMl = static_cast<double>(std::count(mask, mask + voxels, 1)) *
    grid.Spacing[0] * grid.Spacing[1] * grid.Spacing[2] / 1000.0;
  result.Seeds["lumen_volume_ml"] = result.AnalyticLumenVolumeMl;
  progress.Report(1.0);
  return result;
}

} // namespace detail
} // namespace phantom
} // namespace lumen
