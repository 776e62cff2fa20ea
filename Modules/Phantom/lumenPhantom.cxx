// Rasterising the analytic anatomy (lumenPhantomAnatomy.h) into a CT or colour volume, the
// ground-truth mask and the centreline. Each slice is filled independently (so threads give the
// same bytes as one thread): every centreline piece whose bounding sphere reaches the slice
// updates, in the disc of voxels it can reach, the signed distance to the lumen wall; the
// tissues then follow from that distance (lumen, wall, fat) and from the body outline and
// vertebrae, each boundary blended over the voxel's width along its normal (partial volume).
// Noise is a hash of the seed and the voxel index, so it does not depend on the thread count.
#include "lumenPhantom.h"

#include "lumenError.h"
#include "lumenMeshIO.h"
#include "lumenOutput.h"
#include "lumenPhantomAnatomy.h"
#include "lumenPhantomInternal.h"
#include "lumenPhantomTubes.h"
#include "lumenVolumeIO.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyLine.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

namespace lumen
{
namespace phantom
{
using namespace detail;

namespace
{

std::string Number(double value)
{
  std::ostringstream s;
  s << value;
  return s.str();
}

// ---- tissues -------------------------------------------------------------------------------

struct Palette
{
  Value Air, Skin, SubcutaneousFat, Muscle, Disc, Bone, Fat, Muscularis, Mucosa, Lumen, Fluid;
};

Palette CTPalette()
{
  Palette p;
  p.Air = { { -1000.f, 0.f, 0.f } };
  p.Skin = { { 40.f, 0.f, 0.f } };
  p.SubcutaneousFat = { { -100.f, 0.f, 0.f } };
  p.Muscle = { { 40.f, 0.f, 0.f } };
  p.Disc = { { 90.f, 0.f, 0.f } };
  p.Bone = { { 700.f, 0.f, 0.f } };
  p.Fat = { { -100.f, 0.f, 0.f } };
  p.Muscularis = { { 40.f, 0.f, 0.f } };
  p.Mucosa = { { 40.f, 0.f, 0.f } };
  p.Lumen = { { -1000.f, 0.f, 0.f } };
  p.Fluid = { { 10.f, 0.f, 0.f } };
  return p;
}

/// Colours like a Visible Human cryosection: blue-grey gel, pink mucosa, yellow fat, dark red
/// muscle, pale bone.
Palette RGBPalette()
{
  Palette p;
  p.Air = { { 38.f, 52.f, 96.f } };
  p.Skin = { { 196.f, 150.f, 128.f } };
  p.SubcutaneousFat = { { 226.f, 196.f, 118.f } };
  p.Muscle = { { 128.f, 44.f, 40.f } };
  p.Disc = { { 200.f, 196.f, 180.f } };
  p.Bone = { { 228.f, 216.f, 186.f } };
  p.Fat = { { 232.f, 204.f, 122.f } };
  p.Muscularis = { { 150.f, 62.f, 58.f } };
  p.Mucosa = { { 214.f, 128.f, 134.f } };
  p.Lumen = { { 52.f, 62.f, 84.f } };
  p.Fluid = { { 126.f, 116.f, 70.f } };
  return p;
}

/// Distance to an ellipse (first order: (g - 1) / |grad g|) and its outward normal.
double EllipseDistance(double x, double y, double a, double b, double& nx, double& ny)
{
  const double g = std::sqrt((x / a) * (x / a) + (y / b) * (y / b));
  const double gx = x / (a * a);
  const double gy = y / (b * b);
  const double grad = std::sqrt(gx * gx + gy * gy);
  if (g < 1e-12 || grad < 1e-12)
  {
    nx = 1.0;
    ny = 0.0;
    return -std::min(a, b);
  }
  nx = gx / grad;
  ny = gy / grad;
  return (g - 1.0) * g / grad;
}

// ---- rasterising -----------------------------------------------------------------------------

struct SliceRasteriser
{
  const Anatomy& Shape;
  ImageGeometry Grid;
  Eigen::Vector3d Centre;
  Palette Colours;
  bool Colour = false;
  bool Fluid = false;
  double Noise = 0.0;
  std::uint64_t SeedKey = 0;
  short* CT = nullptr;
  unsigned char* RGB = nullptr;
  unsigned char* Mask = nullptr;

  /// How far outside the wall a piece must look: wall, fat, and the blending width.
  double Band() const
  {
    const auto& body = this->Shape.GetBody();
    return body.WallThickness + body.FatThickness +
      *std::max_element(this->Grid.Spacing.begin(), this->Grid.Spacing.end());
  }

  void Fill(
    int k, std::vector<float>& distance, std::vector<float>& arc, std::vector<float>& width) const
  {
    const int nx = this->Grid.Size[0];
    const int ny = this->Grid.Size[1];
    const double sx = this->Grid.Spacing[0];
    const double sy = this->Grid.Spacing[1];
    const double sz = this->Grid.Spacing[2];
    const double ox = this->Grid.Origin[0] - this->Centre.x();
    const double oy = this->Grid.Origin[1] - this->Centre.y();
    const double z = this->Grid.Origin[2] + k * sz - this->Centre.z();
    const double band = this->Band();
    std::fill(distance.begin(), distance.end(), std::numeric_limits<float>::infinity());

    for (const CurvePiece& piece : this->Shape.GetPieces())
    {
      const double reach = piece.Length / 2.0 + piece.MaxRadius + band;
      const double dz = z - piece.Middle.z();
      if (std::abs(dz) >= reach)
      {
        continue;
      }
      const double rr = std::sqrt(reach * reach - dz * dz);
      const int j0 = std::max(0, static_cast<int>(std::ceil((piece.Middle.y() - rr - oy) / sy)));
      const int j1 =
        std::min(ny - 1, static_cast<int>(std::floor((piece.Middle.y() + rr - oy) / sy)));
      for (int j = j0; j <= j1; ++j)
      {
        const double y = oy + j * sy;
        const double dy = y - piece.Middle.y();
        const double half = std::sqrt(std::max(0.0, rr * rr - dy * dy));
        const int i0 =
          std::max(0, static_cast<int>(std::ceil((piece.Middle.x() - half - ox) / sx)));
        const int i1 =
          std::min(nx - 1, static_cast<int>(std::floor((piece.Middle.x() + half - ox) / sx)));
        for (int i = i0; i <= i1; ++i)
        {
          WallDistance w;
          if (!this->Shape.Evaluate(piece, Eigen::Vector3d(ox + i * sx, y, z), w))
          {
            continue;
          }
          const size_t index = static_cast<size_t>(j) * nx + i;
          if (w.Distance < distance[index])
          {
            distance[index] = static_cast<float>(w.Distance);
            arc[index] = static_cast<float>(w.S);
            width[index] = static_cast<float>(std::abs(w.Normal.x()) * sx +
              std::abs(w.Normal.y()) * sy + std::abs(w.Normal.z()) * sz);
          }
        }
      }
    }

    const auto& body = this->Shape.GetBody();
    const double period = body.VertebraHeight + body.DiscHeight;
    // Fraction of the vertebral body (not disc) at this height; the spine's pattern is fixed in mm.
    const double m = std::fmod(z + 1000.0 * period, period);
    const double inVertebra = Inside(std::abs(m - period / 2.0) - body.VertebraHeight / 2.0, sz);
    const Palette& p = this->Colours;
    const size_t sliceOffset = static_cast<size_t>(k) * nx * ny;
    for (int j = 0; j < ny; ++j)
    {
      const double y = oy + j * sy;
      for (int i = 0; i < nx; ++i)
      {
        const double x = ox + i * sx;
        const size_t index = static_cast<size_t>(j) * nx + i;
        Value v = p.Air;
        double nxv, nyv;
        const double dBody = EllipseDistance(x, y, body.SemiAxisX, body.SemiAxisY, nxv, nyv);
        const double wBody = std::abs(nxv) * sx + std::abs(nyv) * sy;
        if (dBody < wBody)
        {
          Blend(v, p.Skin, Inside(dBody, wBody));
          Blend(v, p.SubcutaneousFat, Inside(dBody + body.Skin, wBody));
          Blend(v, p.Muscle, Inside(dBody + body.Skin + body.SubcutaneousFat, wBody));
          const double dSpine = EllipseDistance(x - body.SpineCenter.x(), y - body.SpineCenter.y(),
            body.SpineSemiAxes.x(), body.SpineSemiAxes.y(), nxv, nyv);
          const double wSpine = std::abs(nxv) * sx + std::abs(nyv) * sy;
          if (dSpine < wSpine)
          {
            const double f = Inside(dSpine, wSpine);
            Blend(v, p.Disc, f);
            Blend(v, p.Bone, f * inVertebra);
          }
          const double dProcess =
            EllipseDistance(x - body.ProcessCenter.x(), y - body.ProcessCenter.y(),
              body.ProcessSemiAxes.x(), body.ProcessSemiAxes.y(), nxv, nyv);
          const double wProcess = std::abs(nxv) * sx + std::abs(nyv) * sy;
          if (dProcess < wProcess)
          {
            Blend(v, p.Bone, Inside(dProcess, wProcess) * inVertebra);
          }
        }
        const double d = distance[index];
        unsigned char inside = 0;
        if (d < band)
        {
          const double w = width[index];
          Blend(v, p.Fat, Inside(d - body.WallThickness - body.FatThickness, w));
          Blend(v, p.Muscularis, Inside(d - body.WallThickness, w));
          Blend(v, p.Mucosa, Inside(d - body.MucosaThickness, w));
          Value content = p.Lumen;
          if (this->Fluid && this->Shape.IsStomach(arc[index]))
          {
            Blend(content, p.Fluid, Inside(this->Shape.GetFluidLevelY() - y, sy));
          }
          Blend(v, content, Inside(d, w));
          inside = d < 0.0 ? 1 : 0;
        }
        const size_t voxel = sliceOffset + index;
        this->Mask[voxel] = inside;
        if (this->Colour)
        {
          for (int c = 0; c < 3; ++c)
          {
            double value = v.C[c];
            if (this->Noise > 0.0)
            {
              value += this->Noise * Gaussian(this->SeedKey, 3 * voxel + c);
            }
            this->RGB[3 * voxel + c] =
              static_cast<unsigned char>(std::lround(std::clamp(value, 0.0, 255.0)));
          }
        }
        else
        {
          double value = v.C[0];
          if (this->Noise > 0.0)
          {
            value += this->Noise * Gaussian(this->SeedKey, voxel);
          }
          this->CT[voxel] = static_cast<short>(std::lround(std::clamp(value, -32768.0, 32767.0)));
        }
      }
    }
  }
};

/// What only one organ has: rgb and the fluid level are the upper GI's, collapsed the colon's.
void CheckOrganOptions(const PhantomParameters& p, const std::string& context)
{
  if (p.Organ != "upper-gi" && p.Modality != "ct")
  {
    throw ParameterError(context + ": the " + p.Organ + " phantom is CT only (modality ct)");
  }
  if (p.Organ != "upper-gi" && p.FluidLevel)
  {
    throw ParameterError(context + ": the fluid level is the upper-GI phantom's (organ upper-gi)");
  }
  if (p.Organ != "colon" && p.Collapsed)
  {
    throw ParameterError(context + ": collapsed segments are the colon phantom's (organ colon)");
  }
}

} // namespace

// ---- parameters ------------------------------------------------------------------------------

void PhantomParameters::CheckOrgan(const std::string& organ, const std::string& name)
{
  if (organ != "upper-gi" && organ != "airway" && organ != "colon")
  {
    throw ParameterError(
      name + ": '" + Excerpt(organ) + "' is not a phantom organ (upper-gi, airway, colon)");
  }
}

void PhantomParameters::CheckSize(const std::string& size, const std::string& name)
{
  if (size != "small" && size != "medium" && size != "large")
  {
    throw ParameterError(
      name + ": '" + Excerpt(size) + "' is not a phantom size (small, medium, large)");
  }
}

void PhantomParameters::CheckModality(const std::string& modality, const std::string& name)
{
  if (modality != "ct" && modality != "rgb")
  {
    throw ParameterError(name + ": '" + modality + "' is not a phantom modality (ct, rgb)");
  }
}

void PhantomParameters::CheckNoise(double noise, const std::string& name)
{
  if (!std::isfinite(noise) || noise < 0.0 || noise > 1000.0)
  {
    throw ParameterError(
      name + ": noise sigma must be a number in [0, 1000], got " + Number(noise));
  }
}

void PhantomParameters::CheckSpacing(
  const std::array<double, 3>& spacing, const std::string& name, const std::string& organ)
{
  const std::array<double, 3> fieldOfView = FieldOfViewOf(organ);
  double voxels = 1.0;
  for (int a = 0; a < 3; ++a)
  {
    if (!std::isfinite(spacing[a]) || spacing[a] < 0.1 || spacing[a] > 10.0)
    {
      throw ParameterError(name + ": each spacing must be in [0.1, 10] mm, got " +
        Number(spacing[0]) + "," + Number(spacing[1]) + "," + Number(spacing[2]));
    }
    voxels *= std::max(1.0, std::round(fieldOfView[a] / spacing[a]));
  }
  if (voxels > MaxVoxels)
  {
    std::ostringstream s;
    s << name << ": a spacing of " << spacing[0] << "," << spacing[1] << "," << spacing[2]
      << " mm gives " << voxels << " voxels over the " << organ
      << " phantom's field of view (at most " << MaxVoxels << ")";
    throw ParameterError(s.str());
  }
}

void PhantomParameters::Validate() const
{
  CheckOrgan(this->Organ, "phantom organ");
  CheckSize(this->Size, "phantom size");
  CheckModality(this->Modality, "phantom modality");
  CheckNoise(this->NoiseHU, "phantom noise");
  if (this->Spacing)
  {
    CheckSpacing(*this->Spacing, "phantom spacing", this->Organ);
  }
  CheckOrganOptions(*this, "phantom");
}

Json PhantomParameters::ToJson() const
{
  Json j;
  // The upper-GI phantom's file is as it was before the other organs (its digests hold).
  if (this->Organ != "upper-gi")
  {
    j["organ"] = this->Organ;
  }
  j["size"] = this->Size;
  j["modality"] = this->Modality;
  j["seed"] = this->Seed;
  j["noise"] = this->NoiseHU;
  j["spacing"] = this->Spacing ? Json(*this->Spacing) : Json(nullptr);
  j["fluid_level"] = this->FluidLevel;
  if (this->Organ == "colon")
  {
    j["collapsed"] = this->Collapsed;
  }
  return j;
}

PhantomParameters PhantomParameters::FromJson(const Json& json, const std::string& context)
{
  CheckKnownKeys(json,
    { "organ", "size", "modality", "seed", "noise", "spacing", "fluid_level", "collapsed" },
    context);
  PhantomParameters p;
  ReadIfPresent(json, "organ", p.Organ, context);
  ReadIfPresent(json, "size", p.Size, context);
  ReadIfPresent(json, "modality", p.Modality, context);
  if (json.contains("seed"))
  {
    const Json& seed = json["seed"];
    constexpr std::int64_t largest = std::numeric_limits<unsigned int>::max();
    const bool valid = seed.is_number_unsigned()
      ? seed.get<std::uint64_t>() <= static_cast<std::uint64_t>(largest)
      : seed.is_number_integer() && seed.get<std::int64_t>() >= 0 &&
        seed.get<std::int64_t>() <= largest;
    if (!valid)
    {
      ThrowKeyError(context, "seed", "must be an integer in [0, 4294967295], got " + seed.dump());
    }
    p.Seed = seed.get<unsigned int>();
  }
  if (json.contains("noise") && !json["noise"].is_number())
  {
    ThrowKeyError(context, "noise", "must be a number, got " + json["noise"].dump());
  }
  ReadIfPresent(json, "noise", p.NoiseHU, context);
  if (json.contains("spacing") && !json["spacing"].is_null())
  {
    const Json& spacing = json["spacing"];
    if (!spacing.is_array() || spacing.size() != 3 ||
      !std::all_of(spacing.begin(), spacing.end(), [](const Json& v) { return v.is_number(); }))
    {
      ThrowKeyError(
        context, "spacing", "must be three numbers (mm) or null, got " + spacing.dump());
    }
    p.Spacing = spacing.get<std::array<double, 3>>();
  }
  ReadIfPresent(json, "fluid_level", p.FluidLevel, context);
  ReadIfPresent(json, "collapsed", p.Collapsed, context);
  try
  {
    CheckOrgan(p.Organ, "'organ'");
    CheckSize(p.Size, "'size'");
    CheckModality(p.Modality, "'modality'");
    CheckNoise(p.NoiseHU, "'noise'");
    if (p.Spacing)
    {
      CheckSpacing(*p.Spacing, "'spacing'", p.Organ);
    }
  }
  catch (const ParameterError& e)
  {
    throw ParameterError(context + ": key " + e.what());
  }
  CheckOrganOptions(p, context);
  return p;
}

// ---- grid ------------------------------------------------------------------------------------

std::array<double, 3> FieldOfViewOf(const std::string& organ)
{
  PhantomParameters::CheckOrgan(organ, "phantom organ");
  if (organ == "upper-gi")
  {
    return FieldOfView;
  }
  const Eigen::Vector3d extent = OrganTree(organ).Extent;
  return { extent.x() + 2.0 * OrganMargin, extent.y() + 2.0 * OrganMargin,
    extent.z() + 2.0 * OrganMargin };
}

std::array<double, 3> DefaultSpacing(const std::string& size, const std::string& organ)
{
  PhantomParameters::CheckSize(size, "phantom size");
  PhantomParameters::CheckOrgan(organ, "phantom organ");
  if (organ != "upper-gi")
  {
    const bool airway = organ == "airway";
    const double s = size == "small"
      ? (airway ? 1.0 : 2.5)
      : (size == "medium" ? (airway ? 0.6 : 1.25) : (airway ? 0.4 : 0.8));
    return { s, s, s };
  }
  if (size == "small")
  {
    return { 2.4, 2.4, 3.125 };
  }
  if (size == "medium")
  {
    return { 0.9, 0.9, 2.0 };
  }
  return { 0.45, 0.45, 1.0 };
}

ImageGeometry GetGrid(const PhantomParameters& parameters)
{
  const std::array<double, 3> spacing =
    parameters.Spacing ? *parameters.Spacing : DefaultSpacing(parameters.Size, parameters.Organ);
  const std::array<double, 3> fieldOfView = FieldOfViewOf(parameters.Organ);
  ImageGeometry grid;
  for (int a = 0; a < 3; ++a)
  {
    grid.Size[a] = static_cast<int>(std::max(1.0, std::round(fieldOfView[a] / spacing[a])));
    grid.Spacing[a] = spacing[a];
    grid.Origin[a] = FieldOfViewCentre[a] - (grid.Size[a] - 1) * spacing[a] / 2.0;
  }
  return grid;
}

// ---- generation ------------------------------------------------------------------------------

namespace
{

/// The analytic centreline, every 0.5 mm, in the volume's physical frame, with its inscribed
/// radius and arc length as point data.
vtkSmartPointer<vtkPolyData> Centerline(const Anatomy& shape, const Eigen::Vector3d& centre)
{
  const double length = shape.GetLength();
  const int samples = static_cast<int>(std::ceil(length / 0.5)) + 1;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("Radius");
  vtkNew<vtkDoubleArray> arcLength;
  arcLength->SetName("ArcLength");
  vtkNew<vtkPolyLine> line;
  line->GetPointIds()->SetNumberOfIds(samples);
  for (int i = 0; i < samples; ++i)
  {
    const double s = length * i / (samples - 1);
    const Eigen::Vector3d p = centre + shape.Point(s);
    points->InsertNextPoint(p.data());
    radius->InsertNextValue(shape.InscribedRadius(s));
    arcLength->InsertNextValue(s);
    line->GetPointIds()->SetId(i, i);
  }
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(line);
  auto centerline = vtkSmartPointer<vtkPolyData>::New();
  centerline->SetPoints(points);
  centerline->SetLines(lines);
  centerline->GetPointData()->AddArray(radius);
  centerline->GetPointData()->AddArray(arcLength);
  return centerline;
}

/// A bubble in the gastric fluid: the gas-fluid interface is an edge that stops a front grown
/// from the gas, so (as an ITK-SNAP user would) the fluid gets its own seed. The point is the
/// one, on posterior rays from the stomach's centreline, farthest from both the wall and the
/// fluid's surface. Null when no point is clear of both by more than 1 mm.
Json FluidSeed(const Anatomy& shape, const Eigen::Vector3d& centre, const ImageGeometry& grid)
{
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  double bestClearance = 0.0, bestS = 0.0;
  for (const LumenSegment& segment : shape.GetSegments())
  {
    for (double s = segment.Begin; s < segment.End; s += 2.0)
    {
      if (!shape.IsStomach(s))
      {
        continue;
      }
      const Eigen::Vector3d c = shape.Point(s);
      for (double t = 0.0; t <= shape.NominalRadius(s); t += 1.0)
      {
        const Eigen::Vector3d q = c + Eigen::Vector3d(0.0, t, 0.0);
        const double clearance =
          std::min(-shape.Evaluate(q).Distance, q.y() - shape.GetFluidLevelY());
        if (clearance > bestClearance)
        {
          bestClearance = clearance;
          best = q;
          bestS = s;
        }
      }
    }
  }
  if (bestClearance <= 1.0)
  {
    return nullptr;
  }
  // Half the clearance: the bubble stays clear of the wall and of the gas over the noise.
  return PointJson("gastric fluid", centre + best, 0.5 * bestClearance, bestS, grid);
}

} // namespace

Phantom Generate(
  const PhantomParameters& parameters, const Progress& progress, unsigned int threads)
{
  parameters.Validate();
  if (parameters.Organ != "upper-gi")
  {
    return GenerateTubePhantom(parameters, progress, threads);
  }
  const Anatomy& shape = Anatomy::Get();
  const ImageGeometry grid = GetGrid(parameters);
  const bool colour = parameters.Modality == "rgb";

  Phantom result;
  result.Parameters = parameters;
  result.Volume = NewImage(grid, colour ? VTK_UNSIGNED_CHAR : VTK_SHORT, colour ? 3 : 1);
  result.Volume->GetPointData()->GetScalars()->SetName(colour ? "RGB" : "HU");
  result.Mask = NewImage(grid, VTK_UNSIGNED_CHAR, 1);
  result.Mask->GetPointData()->GetScalars()->SetName("Lumen");

  SliceRasteriser rasteriser{ shape, grid,
    Eigen::Vector3d(FieldOfViewCentre[0], FieldOfViewCentre[1], FieldOfViewCentre[2]),
    colour ? RGBPalette() : CTPalette() };
  rasteriser.Colour = colour;
  rasteriser.Fluid = parameters.FluidLevel;
  rasteriser.Noise = parameters.NoiseHU;
  rasteriser.SeedKey = SplitMix(0x6C756D656E000000ull ^ parameters.Seed);
  rasteriser.Mask = static_cast<unsigned char*>(result.Mask->GetScalarPointer());
  if (colour)
  {
    rasteriser.RGB = static_cast<unsigned char*>(result.Volume->GetScalarPointer());
  }
  else
  {
    rasteriser.CT = static_cast<short*>(result.Volume->GetScalarPointer());
  }

  detail::FillSlices(rasteriser, grid, progress, threads);

  const Eigen::Vector3d centre(FieldOfViewCentre[0], FieldOfViewCentre[1], FieldOfViewCentre[2]);
  const double length = shape.GetLength();
  result.Centerline = Centerline(shape, centre);
  result.AnalyticLumenVolumeMl = shape.VolumeMm3() / 1000.0;

  // Seeds: the path's two ends and one point in the middle of each main segment.
  Json seeds;
  seeds["frame"] = "LPS, mm";
  seeds["start"] =
    PointJson("start", centre + shape.Point(0.0), shape.InscribedRadius(0.0), 0.0, grid);
  seeds["end"] =
    PointJson("end", centre + shape.Point(length), shape.InscribedRadius(length), length, grid);
  seeds["seeds"] = Json::array();
  for (const auto& [segment, name] :
    std::vector<std::pair<std::string, std::string>>{ { "esophagus", "esophagus" },
      { "body", "stomach body" }, { "antrum", "antrum" }, { "duodenum", "duodenum" } })
  {
    const LumenSegment& stretch = shape.GetSegment(segment);
    const double s = 0.5 * (stretch.Begin + stretch.End);
    seeds["seeds"].push_back(
      PointJson(name, centre + shape.Point(s), shape.InscribedRadius(s), s, grid));
  }
  if (parameters.FluidLevel)
  {
    const Json fluid = FluidSeed(shape, centre, grid);
    if (!fluid.is_null())
    {
      seeds["seeds"].push_back(fluid);
    }
  }
  seeds["segments"] = Json::array();
  for (const LumenSegment& segment : shape.GetSegments())
  {
    seeds["segments"].push_back(
      { { "name", segment.Name }, { "begin", segment.Begin }, { "end", segment.End } });
  }
  seeds["centerline_length"] = length;
  seeds["analytic_lumen_volume_ml"] = result.AnalyticLumenVolumeMl;
  result.Seeds = seeds;
  progress.Report(1.0);
  return result;
}

void WritePhantom(const Phantom& phantom, const std::filesystem::path& folder)
{
  if (!phantom.Volume || !phantom.Mask || !phantom.Centerline)
  {
    throw Error("phantom: nothing to write to '" + folder.string() + "' (not generated)");
  }
  OutputTransaction transaction(folder);
  io::WriteVolume(phantom.Volume, transaction.Stage("volume.nrrd"));
  io::WriteVolume(phantom.Mask, transaction.Stage("truth-mask.nrrd"));
  io::WriteMesh(phantom.Centerline, transaction.Stage("truth-centerline.vtp"));
  WriteJsonFile(transaction.Stage("seeds.json"), phantom.Seeds);
  WriteJsonFile(transaction.Stage("phantom.json"), phantom.Parameters.ToJson());
  transaction.Commit();
}

} // namespace phantom
} // namespace lumen
