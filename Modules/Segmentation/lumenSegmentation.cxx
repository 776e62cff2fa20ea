// Segment(): checks the input, picks the working box around the seeds, computes the speed image
// and evolves the front there, grows the box when the front reaches one of its sides, and pastes
// the result back into the full grid. Working in the box is what keeps a 512 x 512 x 400 CT from
// paying whole-volume preprocessing and level-set setup for a small organ. A flooded edge front
// (the organ's lumen filled up to its wall before any evolution) sets the box itself: the speed
// image covers a coarse guess of the flood, and the front evolves in the flood's box and a margin.
#include "lumenError.h"
#include "lumenLeakTexture.h"
#include "lumenLog.h"
#include "lumenPartialVolume.h"
#include "lumenSegmentationInternal.h"
#include "lumenSegmentationResample.h"
#include "lumenVolumeIO.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

namespace lumen
{
namespace segmentation
{

namespace
{
using Box = std::array<int, 6>; // i0, j0, k0, i1, j1, k1 inclusive

double Seconds(std::chrono::steady_clock::time_point since)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string PointText(const std::array<double, 3>& p)
{
  std::ostringstream s;
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ") mm";
  return s.str();
}

/// Copies the voxels of `box` into a new image with the same spacing and direction whose origin
/// is the box's first voxel.
vtkSmartPointer<vtkImageData> Crop(vtkImageData* volume, const ImageGeometry& g, const Box& box)
{
  ImageGeometry cropped = g;
  for (int a = 0; a < 3; ++a)
  {
    cropped.Size[a] = box[a + 3] - box[a] + 1;
  }
  const Eigen::Vector3d first = g.IndexToPhysical(Eigen::Vector3d(box[0], box[1], box[2]));
  cropped.Origin = { first[0], first[1], first[2] };
  vtkDataArray* scalars = volume->GetPointData()->GetScalars();
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetDimensions(cropped.Size[0], cropped.Size[1], cropped.Size[2]);
  out->AllocateScalars(scalars->GetDataType(), scalars->GetNumberOfComponents());
  io::SetGeometry(out, cropped);
  const size_t voxelBytes =
    static_cast<size_t>(scalars->GetDataTypeSize()) * scalars->GetNumberOfComponents();
  const auto* in = static_cast<const unsigned char*>(scalars->GetVoidPointer(0));
  auto* target = static_cast<unsigned char*>(out->GetScalarPointer());
  const size_t row = voxelBytes * cropped.Size[0];
  for (int k = box[2]; k <= box[5]; ++k)
  {
    for (int j = box[1]; j <= box[4]; ++j)
    {
      const size_t source = static_cast<size_t>(box[0]) +
        static_cast<size_t>(g.Size[0]) *
          (static_cast<size_t>(j) + static_cast<size_t>(g.Size[1]) * k);
      std::memcpy(target, in + source * voxelBytes, row);
      target += row;
    }
  }
  return out;
}

/// The range of the first component, read straight from the voxels. vtkDataArray::GetRange
/// would cache it in the array, a write: two threads segmenting one volume (lumen sweep, a
/// viewer's worker beside its renderer) would race on that cache. Throws on NaN or infinite
/// voxels, which leave the speed image undefined. Reports progress every 2^20 voxels.
std::array<double, 2> CheckedRange(vtkDataArray* scalars, const Progress& progress)
{
  std::array<double, 2> range{ std::numeric_limits<double>::max(),
    std::numeric_limits<double>::lowest() };
  long long bad = 0;
  const vtkIdType tuples = scalars->GetNumberOfTuples();
  const int components = scalars->GetNumberOfComponents();
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro({
      const auto* v = static_cast<const VTK_TT*>(scalars->GetVoidPointer(0));
      for (vtkIdType i = 0; i < tuples; ++i)
      {
        if (i % (vtkIdType(1) << 20) == 0)
        {
          progress.Report(static_cast<double>(i) / tuples);
        }
        const VTK_TT* tuple = v + i * components;
        const double x = static_cast<double>(tuple[0]);
        if (std::isfinite(x))
        {
          range[0] = std::min(range[0], x);
          range[1] = std::max(range[1], x);
        }
        for (int c = 0; c < components; ++c)
        {
          bad += std::isfinite(static_cast<double>(tuple[c])) ? 0 : 1;
        }
      }
    });
    default:
      throw Error("segmentation: the volume's voxel type (" +
        std::string(scalars->GetDataTypeAsString()) + ") is not supported");
  }
  if (bad > 0)
  {
    throw Error("segmentation: the volume has " + std::to_string(bad) +
      " NaN/infinite voxels, so its speed image is undefined (replace them with a value first; "
      "'lumen info' counts them)");
  }
  if (range[0] > range[1])
  {
    range = { 0.0, 0.0 };
  }
  return range;
}

Box SeedBox(const ImageGeometry& g, const std::vector<Seed>& seeds, double margin)
{
  Box box{ g.Size[0], g.Size[1], g.Size[2], -1, -1, -1 };
  for (const Seed& seed : seeds)
  {
    const double reach = seed.Radius + margin;
    for (int corner = 0; corner < 8; ++corner)
    {
      const Eigen::Vector3d p(seed.Point[0] + ((corner & 1) ? reach : -reach),
        seed.Point[1] + ((corner & 2) ? reach : -reach),
        seed.Point[2] + ((corner & 4) ? reach : -reach));
      const Eigen::Vector3d index = g.PhysicalToIndex(p);
      for (int a = 0; a < 3; ++a)
      {
        box[a] = std::min(box[a], static_cast<int>(std::floor(index[a])));
        box[a + 3] = std::max(box[a + 3], static_cast<int>(std::ceil(index[a])));
      }
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    box[a] = std::clamp(box[a], 0, g.Size[a] - 1);
    box[a + 3] = std::clamp(box[a + 3], 0, g.Size[a] - 1);
  }
  return box;
}

const char* FaceName(int face)
{
  static const char* names[6] = { "i-min", "j-min", "k-min", "i-max", "j-max", "k-max" };
  return names[face];
}

/// The sparse-field level set keeps its layers off the image's edge (zero-flux boundary), so a
/// front that reached a side stops this many voxels short of it.
constexpr int Band = 3;

/// Margin (mm) of the evolution's box around a flooded initial front (at least Band + 4 voxels).
constexpr double FloodMarginMm = 6.0;

/// Number of inside voxels (phi <= 0) within Band voxels of each face of a grid of `size`, for a
/// level-set image of `boxSize` voxels whose first voxel is at `first` on that grid (the rest of
/// the grid being outside).
std::array<long long, 6> FaceCounts(const float* phi, const std::array<int, 3>& boxSize,
  const std::array<int, 3>& first, const std::array<int, 3>& size)
{
  std::array<long long, 6> counts{};
  for (int k = 0; k < boxSize[2]; ++k)
  {
    for (int j = 0; j < boxSize[1]; ++j)
    {
      for (int i = 0; i < boxSize[0]; ++i)
      {
        if (phi[i + static_cast<size_t>(boxSize[0]) * (j + static_cast<size_t>(boxSize[1]) * k)] >
          0.0f)
        {
          continue;
        }
        const int index[3] = { i + first[0], j + first[1], k + first[2] };
        for (int a = 0; a < 3; ++a)
        {
          counts[a] += index[a] < Band ? 1 : 0;
          counts[a + 3] += index[a] >= size[a] - Band ? 1 : 0;
        }
      }
    }
  }
  return counts;
}

/// Mean speed over the voxels of a bubble (its centre voxel when the bubble holds none).
double BubbleSpeed(vtkImageData* speed, const Seed& seed)
{
  const ImageGeometry g = io::GetGeometry(speed);
  const Eigen::Vector3d centre(seed.Point[0], seed.Point[1], seed.Point[2]);
  const Eigen::Vector3d c = g.PhysicalToIndex(centre);
  const float* values = static_cast<const float*>(speed->GetScalarPointer());
  double sum = 0.0;
  long long n = 0;
  int reach[3];
  for (int a = 0; a < 3; ++a)
  {
    reach[a] = 1 + static_cast<int>(seed.Radius / g.Spacing[a]);
  }
  for (int dk = -reach[2]; dk <= reach[2]; ++dk)
    for (int dj = -reach[1]; dj <= reach[1]; ++dj)
      for (int di = -reach[0]; di <= reach[0]; ++di)
      {
        const Eigen::Vector3d index(
          std::round(c[0]) + di, std::round(c[1]) + dj, std::round(c[2]) + dk);
        const bool centreVoxel = di == 0 && dj == 0 && dk == 0;
        if (!g.ContainsIndex(index) ||
          (!centreVoxel && (g.IndexToPhysical(index) - centre).norm() > seed.Radius))
        {
          continue;
        }
        sum += values[static_cast<size_t>(index[0]) +
          g.Size[0] * (static_cast<size_t>(index[1]) + g.Size[1] * static_cast<size_t>(index[2]))];
        ++n;
      }
  return n > 0 ? sum / n : 0.0;
}
} // namespace

vtkSmartPointer<vtkImageData> ComputeSpeedImage(vtkImageData* volume,
  const SegmentationParameters& parameters, const Progress& progress, const RunOptions& options)
{
  vtkDataArray* scalars = volume ? volume->GetPointData()->GetScalars() : nullptr;
  if (!scalars)
  {
    throw Error("segmentation: the volume has no voxel values");
  }
  const std::array<double, 2> range = CheckedRange(scalars, progress.Sub(0.0, 0.0));
  return detail::ComputeSpeed(volume, volume, parameters, range[1] - range[0], progress, options);
}

namespace
{
/// The partial-volume step (lumenPartialVolume.h) on a result on the volume's grid, `inside`
/// voxels before it; returns the voxels inside after it.
long long HalfWayEdge(vtkImageData* volume, SegmentationResult& result, long long inside)
{
  // A wall is a step of at least 100 HU above the lumen (air to soft tissue is about 1000). The
  // band's bound with its ramp and the pre-smoothing leave the converged front up to about
  // two voxels inside the half-way edge: two passes.
  const detail::PartialVolumeChange change =
    detail::MoveFrontToHalfWay(volume, result.Mask, result.LevelSet, 100.0, 2);
  log::Info("segmentation: the front moved to the half-way value between the lumen (median " +
    std::to_string(static_cast<int>(std::lround(change.LumenValue))) + ") and its wall: " +
    std::to_string(change.Added) + " voxels added, " + std::to_string(change.Removed) + " removed");
  return inside + change.Added - change.Removed;
}
} // namespace

namespace
{
/// Segment() on the volume resampled to parameters.ResampleMm, the level set brought back onto
/// the input's grid and the mask made from it there.
SegmentationResult SegmentResampled(vtkImageData* volume, const SegmentationParameters& parameters,
  const Progress& progress, const RunOptions& options, std::chrono::steady_clock::time_point start)
{
  vtkSmartPointer<vtkImageData> resampled = ResampleIsotropic(volume, parameters.ResampleMm, true);
  SegmentationParameters coarse = parameters;
  coarse.ResampleMm = 0.0;
  coarse.PartialVolume = false; // on the input's grid, below
  SegmentationResult result =
    detail::SegmentWithoutJoining(resampled, coarse, progress.Sub(0.0, 0.95), options);
  double levelRange[2];
  result.LevelSet->GetPointData()->GetScalars()->GetRange(levelRange, 0);
  vtkSmartPointer<vtkImageData> fine =
    ResampleOntoGrid(result.LevelSet, volume, std::max(1.0, levelRange[1]));
  const ImageGeometry g = io::GetGeometry(volume);
  auto levelSet = vtkSmartPointer<vtkImageData>::New();
  levelSet->SetDimensions(g.Size.data());
  io::SetGeometry(levelSet, g);
  levelSet->AllocateScalars(VTK_FLOAT, 1);
  auto mask = vtkSmartPointer<vtkImageData>::New();
  mask->SetDimensions(g.Size.data());
  io::SetGeometry(mask, g);
  mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  vtkDataArray* values = fine->GetPointData()->GetScalars();
  float* ls = static_cast<float*>(levelSet->GetScalarPointer());
  unsigned char* m = static_cast<unsigned char*>(mask->GetScalarPointer());
  const vtkIdType n = values->GetNumberOfTuples();
  long long inside = 0;
  const Progress output = progress.Sub(0.95, 1.0, "output");
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (i % (vtkIdType(1) << 20) == 0)
    {
      output.Report(static_cast<double>(i) / n);
    }
    ls[i] = static_cast<float>(values->GetComponent(i, 0));
    m[i] = ls[i] <= 0.0f ? 1 : 0;
    inside += m[i];
  }
  progress.Report(1.0);
  if (inside == 0)
  {
    throw Error("segmentation: the result is empty on the input's grid after resampling to " +
      std::to_string(parameters.ResampleMm) + " mm; use a finer resample_mm");
  }
  result.LevelSet = levelSet;
  result.Mask = mask;
  if (parameters.PartialVolume)
  {
    inside = HalfWayEdge(volume, result, inside);
  }
  SegmentationStatistics& stats = result.Statistics;
  stats.Voxels = inside;
  stats.VolumeMl = inside * g.Spacing[0] * g.Spacing[1] * g.Spacing[2] / 1000.0;
  stats.SecondsTotal =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}
} // namespace

namespace
{
/// The box grows at most this many times (the flood's growths and the front's together).
constexpr int MaxGrowths = 8;

/// Checks the volume and the seeds against it (the parameters are validated already) and returns
/// the range of the first component.
std::array<double, 2> CheckVolumeAndSeeds(
  vtkImageData* volume, const SegmentationParameters& parameters, const Progress& progress)
{
  vtkDataArray* scalars = volume ? volume->GetPointData()->GetScalars() : nullptr;
  if (!scalars || scalars->GetNumberOfTuples() == 0)
  {
    throw Error("segmentation: the volume has no voxel values");
  }
  if (parameters.Mode != "cluster" && scalars->GetNumberOfComponents() != 1)
  {
    throw ParameterError("segmentation parameter 'mode' = '" + parameters.Mode +
      "' needs a scalar (grey) volume, this one has " +
      std::to_string(scalars->GetNumberOfComponents()) +
      " components per voxel (use mode 'cluster' for colour)");
  }
  const std::array<double, 2> range = CheckedRange(scalars, progress);
  const ImageGeometry g = io::GetGeometry(volume);
  for (size_t i = 0; i < parameters.Seeds.size(); ++i)
  {
    const Seed& seed = parameters.Seeds[i];
    const Eigen::Vector3d index =
      g.PhysicalToIndex(Eigen::Vector3d(seed.Point[0], seed.Point[1], seed.Point[2]));
    if (!g.ContainsIndex(index))
    {
      std::ostringstream s;
      s << "seed " << i + 1 << " at " << PointText(seed.Point) << " is outside the volume (voxel "
        << index[0] << ", " << index[1] << ", " << index[2] << "; size " << g.Size[0] << " x "
        << g.Size[1] << " x " << g.Size[2] << ")";
      throw ParameterError(s.str());
    }
  }
  return range;
}

/// The first working box: the explicit one, checked against the volume, or the seeds' bubbles
/// with the margin.
Box FirstBox(const ImageGeometry& g, const SegmentationParameters& parameters)
{
  if (!parameters.Roi)
  {
    return SeedBox(g, parameters.Seeds, parameters.RoiMargin);
  }
  const Box box = *parameters.Roi;
  for (int a = 0; a < 3; ++a)
  {
    if (box[a] < 0 || box[a + 3] >= g.Size[a])
    {
      throw ParameterError("segmentation parameter 'roi': the box exceeds the volume (size " +
        std::to_string(g.Size[0]) + " x " + std::to_string(g.Size[1]) + " x " +
        std::to_string(g.Size[2]) + ")");
    }
  }
  return box;
}

long long NumberOfVoxels(const Box& box)
{
  long long voxels = 1;
  for (int a = 0; a < 3; ++a)
  {
    voxels *= box[a + 3] - box[a] + 1;
  }
  return voxels;
}

bool Within(const Box& inner, const Box& outer)
{
  for (int a = 0; a < 3; ++a)
  {
    if (inner[a] < outer[a] || inner[a + 3] > outer[a + 3])
    {
      return false;
    }
  }
  return true;
}

/// Throws when the speed over a seed's bubble is too low for the front to start there.
void CheckSeedSpeeds(vtkImageData* speed, const SegmentationParameters& parameters)
{
  const double minimum = parameters.UsesEdgeSpeed() ? 0.1 : 0.0;
  for (size_t i = 0; i < parameters.Seeds.size(); ++i)
  {
    const double v = BubbleSpeed(speed, parameters.Seeds[i]);
    if (v <= minimum)
    {
      std::ostringstream s;
      s << "seed " << i + 1 << " at " << PointText(parameters.Seeds[i].Point)
        << " lies where the speed is " << v << " (at most " << minimum
        << "): it is in the wall, on an edge or outside the chosen intensity class; move it "
           "into the lumen";
      throw Error(s.str());
    }
  }
}

/// `box` grown on every side where `phi` (on the box) has inside voxels near it, unless that
/// side is the volume's border; false when no side needs it or the box may not grow.
bool GrowBox(const float* phi, const Box& box, const ImageGeometry& g,
  const SegmentationParameters& parameters, Box& grown)
{
  const std::array<int, 3> size{ box[3] - box[0] + 1, box[4] - box[1] + 1, box[5] - box[2] + 1 };
  const auto counts = FaceCounts(phi, size, { 0, 0, 0 }, size);
  grown = box;
  bool any = false;
  for (int face = 0; face < 6; ++face)
  {
    const int a = face % 3;
    const bool atBorder = face < 3 ? box[a] == 0 : box[a + 3] == g.Size[a] - 1;
    if (counts[face] == 0 || atBorder)
    {
      continue;
    }
    const int step =
      std::max(static_cast<int>(std::ceil(parameters.RoiMargin / g.Spacing[a])), size[a] / 2);
    if (face < 3)
    {
      grown[a] = std::max(0, box[a] - step);
    }
    else
    {
      grown[a + 3] = std::min(g.Size[a] - 1, box[a + 3] + step);
    }
    any = true;
  }
  return any && parameters.RoiGrow;
}

/// Segment() on the input's own grid: the working box, its speed image, the flood of the lumen
/// and the front's evolution in the box while the box grows.
class BoxedSegmentation
{
public:
  BoxedSegmentation(vtkImageData* volume, const SegmentationParameters& parameters,
    double intensityRange, vtkImageData* givenSpeed, const Progress& progress,
    const RunOptions& options, SegmentationStatistics& stats)
    : Volume(volume)
    , G(io::GetGeometry(volume))
    , Parameters(parameters)
    , IntensityRange(intensityRange)
    , Reporter(progress)
    , Options(options)
    , Stats(stats)
    , WorkingBox(FirstBox(this->G, parameters))
    , SeedsBox(this->WorkingBox)
    , Flooded(detail::FloodsInitialFront(parameters))
    , Guessed(!(this->Flooded && parameters.RoiGrow && !parameters.Roi))
    , GivenSpeed(givenSpeed)
  {
  }

  /// Evolves the front until it no longer reaches a side of the box that may grow; returns the
  /// last evolution (on GetBox()).
  detail::EvolutionOutput Run();
  const Box& GetBox() const { return this->WorkingBox; }

private:
  enum class FloodOutcome
  {
    Restart, ///< the box changed: compute its speed and flood again (or start from the bubbles)
    Evolve   ///< the flood is done (or there is none): evolve in the box
  };

  vtkSmartPointer<vtkImageData> SpeedOf(const Box& wanted, const Progress& progress);
  vtkSmartPointer<vtkImageData> TimedSpeedOf(const Box& wanted, const Progress& progress);
  bool GuessBox();
  FloodOutcome FloodFront(const Progress& step, vtkSmartPointer<vtkImageData>& speed);
  /// The margin (voxels) of the evolution's box around a flooded front along axis a.
  int FloodMargin(int a) const
  {
    return std::max(Band + 4, static_cast<int>(std::ceil(FloodMarginMm / this->G.Spacing[a])));
  }

  vtkImageData* Volume;
  const ImageGeometry G;
  const SegmentationParameters& Parameters;
  const double IntensityRange;
  const Progress Reporter;
  const RunOptions& Options;
  SegmentationStatistics& Stats;
  Box WorkingBox;
  const Box SeedsBox;
  bool Flooded;
  // The speed image is computed once for a box and cropped from it for the boxes inside it (a
  // grown box, the seeds' box again after a leaked flood). A box of more than half the volume
  // gets the whole volume's speed: growing it would cost a second computation of about the same
  // size (the medium phantom's seeds span half of it, and its flood grows the box to the border).
  vtkSmartPointer<vtkImageData> SpeedImage;
  Box SpeedBox{};
  // The flood's box guessed on a coarse grid (a pass over the volume, about a twentieth of the
  // cost of its speed image), so that the speed image covers it with the evolution's margin and
  // four voxels more (for the guess's error and the speed's smoothing) rather than the volume up
  // to its border on the sides the flood runs out of the seeds' box. Guessed once: before any
  // speed image when the seeds' box is more than half the volume (its speed image would be the
  // whole volume's), else when the flood first runs out of the seeds' box, so a small organ does
  // not pay for it. On the medium phantom (the guess is one to three voxels larger than the
  // flood) the speed image covers 45 % of the volume. An explicit box is never guessed. The
  // guessed box gets its own speed image however large it is.
  bool Guessed;
  Box GuessedBox{ 0, 0, 0, -1, -1, -1 };
  // The flood through the lumen, once it no longer reaches a side of the region it ran in: the
  // evolution's box grows around it and it is not run again.
  std::optional<detail::Flood> Lumen;
  // The speed image read from parameters.SpeedImage, on the volume's whole grid (else null):
  // every box's speed is cropped from it.
  vtkSmartPointer<vtkImageData> GivenSpeed;
};

vtkSmartPointer<vtkImageData> BoxedSegmentation::SpeedOf(
  const Box& wanted, const Progress& progress)
{
  const ImageGeometry& g = this->G;
  if (!this->SpeedImage || !Within(wanted, this->SpeedBox))
  {
    const Box whole{ 0, 0, 0, g.Size[0] - 1, g.Size[1] - 1, g.Size[2] - 1 };
    if (this->GivenSpeed)
    {
      this->SpeedImage = this->GivenSpeed;
      this->SpeedBox = whole;
      return this->SpeedOf(wanted, progress);
    }
    this->SpeedBox = 2 * NumberOfVoxels(wanted) > g.NumberOfVoxels() && wanted != this->GuessedBox
      ? whole
      : wanted;
    auto t = std::chrono::steady_clock::now();
    vtkSmartPointer<vtkImageData> region = this->SpeedBox == whole
      ? vtkSmartPointer<vtkImageData>(this->Volume)
      : Crop(this->Volume, g, this->SpeedBox);
    detail::AddPhaseSeconds(&this->Stats.PhaseSeconds, "conversion", t);
    t = std::chrono::steady_clock::now();
    this->SpeedImage = detail::ComputeSpeed(
      region, this->Volume, this->Parameters, this->IntensityRange, progress, this->Options);
    detail::AddPhaseSeconds(&this->Stats.PhaseSeconds, "speed", t);
  }
  if (wanted == this->SpeedBox)
  {
    return this->SpeedImage;
  }
  Box relative;
  for (int a = 0; a < 3; ++a)
  {
    relative[a] = wanted[a] - this->SpeedBox[a];
    relative[a + 3] = wanted[a + 3] - this->SpeedBox[a];
  }
  const auto t = std::chrono::steady_clock::now();
  vtkSmartPointer<vtkImageData> cropped =
    Crop(this->SpeedImage, io::GetGeometry(this->SpeedImage), relative);
  detail::AddPhaseSeconds(&this->Stats.PhaseSeconds, "conversion", t);
  return cropped;
}

vtkSmartPointer<vtkImageData> BoxedSegmentation::TimedSpeedOf(
  const Box& wanted, const Progress& progress)
{
  const auto t0 = std::chrono::steady_clock::now();
  vtkSmartPointer<vtkImageData> speed = this->SpeedOf(wanted, progress);
  this->Stats.SecondsSpeed += Seconds(t0);
  return speed;
}

bool BoxedSegmentation::GuessBox()
{
  this->Guessed = true;
  const auto t0 = std::chrono::steady_clock::now();
  const std::optional<Box> guess = detail::PredictFloodExtent(
    this->Volume, this->Parameters, this->IntensityRange, this->Reporter.Sub(0.0, 0.0));
  detail::AddPhaseSeconds(&this->Stats.PhaseSeconds, "flood_guess", t0);
  if (!guess)
  {
    return false;
  }
  const Box bubbles = SeedBox(this->G, this->Parameters.Seeds, 0.0);
  for (int a = 0; a < 3; ++a)
  {
    const int margin = this->FloodMargin(a) + 4;
    this->WorkingBox[a] = std::max(0, std::min((*guess)[a], bubbles[a]) - margin);
    this->WorkingBox[a + 3] =
      std::min(this->G.Size[a] - 1, std::max((*guess)[a + 3], bubbles[a + 3]) + margin);
  }
  this->GuessedBox = this->WorkingBox;
  return true;
}

BoxedSegmentation::FloodOutcome BoxedSegmentation::FloodFront(
  const Progress& step, vtkSmartPointer<vtkImageData>& speed)
{
  const ImageGeometry& g = this->G;
  const SegmentationParameters& parameters = this->Parameters;
  Box& box = this->WorkingBox;
  // The flood runs over all the speed image there is when the box may grow (it can cover more
  // than the box), else over the box.
  const Box region = parameters.RoiGrow ? this->SpeedBox : box;
  const auto t0 = std::chrono::steady_clock::now();
  detail::Flood flooded =
    detail::FloodLumen(parameters.RoiGrow ? this->SpeedImage.Get() : speed.Get(), region,
      parameters.Seeds, step.Sub(0.2, 0.2));
  detail::AddPhaseSeconds(&this->Stats.PhaseSeconds, "flood", t0);
  this->Stats.SecondsEvolution += Seconds(t0);
  // A flood that reaches the volume's border has leaked out of the organ through a weak wall
  // (from the trachea into the lungs, say), where the front itself would need many iterations
  // to follow: start again from the bubbles in the seeds' box, and let the evolution decide. One
  // that reaches another side of its region needs the speed beyond: grow the box to the volume's
  // border there and flood again.
  bool leaked = false;
  bool reachesSide = false;
  Box grown = region;
  for (int face = 0; face < 6 && !flooded.Labels.empty(); ++face)
  {
    const int a = face % 3;
    const bool atBorder = face < 3 ? region[a] == 0 : region[a + 3] == g.Size[a] - 1;
    // Near a side: within the box's margin of it, or of the front's layers at the border.
    const int reach = atBorder ? Band : this->FloodMargin(a);
    const bool near = face < 3 ? flooded.Extent[a] - region[a] < reach
                               : region[a + 3] - flooded.Extent[a + 3] < reach;
    if (near && atBorder)
    {
      leaked = true;
    }
    else if (near)
    {
      grown[face < 3 ? a : a + 3] = face < 3 ? 0 : g.Size[a] - 1;
      reachesSide = true;
    }
  }
  if (leaked)
  {
    log::Info("segmentation: the flooded initial front reaches the volume's border; starting "
              "from the seeds' bubbles instead");
    this->Flooded = false;
    box = this->SeedsBox;
    this->Stats.RoiGrowths = 0;
    return FloodOutcome::Restart;
  }
  if (reachesSide && parameters.RoiGrow && this->Stats.RoiGrowths < MaxGrowths)
  {
    log::Debug("segmentation: the flooded initial front reaches the working box's side; "
               "growing it");
    if (this->Guessed || !this->GuessBox())
    {
      box = grown;
    }
    ++this->Stats.RoiGrowths;
    return FloodOutcome::Restart;
  }
  if (!flooded.Labels.empty() && parameters.RoiGrow)
  {
    // The front starts at the wall and moves a few voxels from there, so the evolution needs
    // the flood's box (with the bubbles) and a margin, not the whole region: on the medium
    // phantom that is the setup and the iterations of a fraction of the volume.
    Box fitted = flooded.Extent;
    const Box bubbles = SeedBox(g, parameters.Seeds, 0.0);
    for (int a = 0; a < 3; ++a)
    {
      const int margin = this->FloodMargin(a);
      fitted[a] = std::max(region[a], std::min(fitted[a], bubbles[a]) - margin);
      fitted[a + 3] = std::min(region[a + 3], std::max(fitted[a + 3], bubbles[a + 3]) + margin);
    }
    if (fitted != box)
    {
      box = fitted;
      speed = this->TimedSpeedOf(box, step.Sub(0.0, 0.2, "speed image"));
    }
  }
  this->Lumen = std::move(flooded);
  return FloodOutcome::Evolve;
}

detail::EvolutionOutput BoxedSegmentation::Run()
{
  if (!this->Guessed && 2 * NumberOfVoxels(this->WorkingBox) > this->G.NumberOfVoxels())
  {
    this->GuessBox();
  }
  detail::EvolutionOutput evolution;
  for (int attempt = 0;; ++attempt)
  {
    const double begin = attempt == 0 ? 0.0 : 0.5;
    const Progress step =
      this->Reporter.Sub(begin, std::min(0.95, begin + (attempt == 0 ? 0.5 : 0.1)));
    vtkSmartPointer<vtkImageData> speed =
      this->TimedSpeedOf(this->WorkingBox, step.Sub(0.0, 0.2, "speed image"));
    if (attempt == 0)
    {
      CheckSeedSpeeds(speed, this->Parameters);
    }
    if (this->Flooded && !this->Lumen && this->FloodFront(step, speed) == FloodOutcome::Restart)
    {
      continue;
    }
    const Box& box = this->WorkingBox;
    auto t0 = std::chrono::steady_clock::now();
    vtkSmartPointer<vtkImageData> initial =
      detail::InitialLevelSet(speed, { box[0], box[1], box[2] }, this->Parameters.Seeds,
        this->Flooded ? &*this->Lumen : nullptr, step.Sub(0.2, 0.2), &this->Stats.PhaseSeconds);
    this->Stats.SecondsEvolution += Seconds(t0);
    t0 = std::chrono::steady_clock::now();
    // The texture rule needs a speed whose sign says where the front may go: not the edge speed.
    std::optional<detail::TextureMap> texture;
    if (this->Parameters.LeakTexture > 0.0 && !this->Parameters.UsesEdgeSpeed())
    {
      texture = detail::MapTexture(Crop(this->Volume, this->G, box), speed, this->Parameters.Seeds,
        this->Parameters.LeakTexture, step.Sub(0.2, 0.2));
      detail::AddPhaseSeconds(&this->Stats.PhaseSeconds, "leak_texture", t0);
    }
    evolution =
      detail::Evolve(speed, initial, this->Parameters, step.Sub(0.2, 1.0, "level-set evolution"),
        this->Options, &this->Stats.PhaseSeconds, texture ? &*texture : nullptr);
    this->Stats.SecondsEvolution += Seconds(t0);
    Box grown;
    // A leaked front is not followed into a larger box: it would only leak further.
    if (evolution.Leak || this->Stats.RoiGrowths >= MaxGrowths ||
      !GrowBox(static_cast<const float*>(evolution.LevelSet->GetScalarPointer()), box, this->G,
        this->Parameters, grown))
    {
      break;
    }
    log::Debug("segmentation: the front reached the working box's side; growing it");
    this->WorkingBox = grown;
    ++this->Stats.RoiGrowths;
  }
  return evolution;
}

/// The box's level set `phi` pasted into a mask and a level set on the whole grid (outside the
/// box: the level set's largest value, at least 1); returns the number of inside voxels. Reports
/// progress once per slice.
long long PasteIntoGrid(const float* phi, const Box& box, const ImageGeometry& g,
  SegmentationResult& result, const Progress& progress)
{
  const std::array<int, 3> size{ box[3] - box[0] + 1, box[4] - box[1] + 1, box[5] - box[2] + 1 };
  float outside = 1.0f;
  for (size_t i = 0, n = static_cast<size_t>(size[0]) * size[1] * size[2]; i < n; ++i)
  {
    outside = std::max(outside, phi[i]);
  }
  result.Mask = vtkSmartPointer<vtkImageData>::New();
  result.Mask->SetDimensions(g.Size[0], g.Size[1], g.Size[2]);
  result.Mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  io::SetGeometry(result.Mask, g);
  result.LevelSet = vtkSmartPointer<vtkImageData>::New();
  result.LevelSet->SetDimensions(g.Size[0], g.Size[1], g.Size[2]);
  result.LevelSet->AllocateScalars(VTK_FLOAT, 1);
  io::SetGeometry(result.LevelSet, g);
  auto* mask = static_cast<unsigned char*>(result.Mask->GetScalarPointer());
  auto* ls = static_cast<float*>(result.LevelSet->GetScalarPointer());
  // The fill touches the new images' pages first, which costs as much as the copy below.
  const size_t voxels = static_cast<size_t>(g.NumberOfVoxels());
  for (size_t at = 0, chunk = size_t(1) << 21; at < voxels; at += chunk)
  {
    progress.Report(0.5 * at / voxels);
    std::fill_n(mask + at, std::min(chunk, voxels - at), static_cast<unsigned char>(0));
    std::fill_n(ls + at, std::min(chunk, voxels - at), outside);
  }
  long long inside = 0;
  for (int k = 0; k < size[2]; ++k)
  {
    progress.Report(0.5 + 0.5 * k / size[2]);
    for (int j = 0; j < size[1]; ++j)
    {
      for (int i = 0; i < size[0]; ++i)
      {
        const float v =
          phi[i + static_cast<size_t>(size[0]) * (j + static_cast<size_t>(size[1]) * k)];
        const size_t target = static_cast<size_t>(i + box[0]) +
          static_cast<size_t>(g.Size[0]) *
            (static_cast<size_t>(j + box[1]) + static_cast<size_t>(g.Size[1]) * (k + box[2]));
        ls[target] = v;
        mask[target] = v <= 0.0f ? 1 : 0;
        inside += v <= 0.0f ? 1 : 0;
      }
    }
  }
  return inside;
}

/// What to change when the front leaked, by the rule that saw it and the speed's mode.
std::string LeakAdvice(const SegmentationParameters& p, detail::LeakRule rule)
{
  std::string advice;
  if (!p.SpeedImage.empty())
  {
    advice = "lower the speed image's values outside the organ (speed_image, --speed-image)";
  }
  else if (p.Mode == "threshold")
  {
    advice = "narrow the intensity band (threshold_upper, --upper; threshold_bands, --band)";
  }
  else if (p.Mode == "edge")
  {
    advice = "lower the edge contrast (edge_contrast) or the propagation (propagation)";
  }
  else
  {
    advice = "choose another class (cluster, --cluster) or more classes (cluster_count)";
  }
  advice += " or raise the curvature (curvature, --curvature)";
  switch (rule)
  {
    case detail::LeakRule::Bound:
      return advice + "; raise maximum_volume_ml (--max-volume) if the organ is really that large";
    case detail::LeakRule::Texture:
      return advice +
        "; raise leak_texture (--leak-texture, 0: off) if that tissue is the organ's own lumen";
    default:
      return advice +
        "; raise leak_growth (--leak-growth, 0: off) if the growth is the organ's own";
  }
}

/// The leak of `evolution` in `stats`, then a warning (the last front before it is the result)
/// or, with on_leak "fail" or no front before it, an error naming what to change.
void ReportLeak(const detail::EvolutionOutput& evolution, const SegmentationParameters& p,
  const ImageGeometry& g, SegmentationStatistics& stats)
{
  const detail::LeakEvent& leak = *evolution.Leak;
  const double voxelMl = g.Spacing[0] * g.Spacing[1] * g.Spacing[2] / 1000.0;
  SegmentationStatistics::Leak found;
  found.Iteration = leak.Iteration;
  found.VolumeBeforeMl = leak.VoxelsBefore * voxelMl;
  found.VolumeAfterMl = leak.VoxelsAfter * voxelMl;
  found.DetectedIteration = leak.DetectedIteration;
  found.Rule = leak.Rule == detail::LeakRule::Bound ? "maximum_volume"
    : leak.Rule == detail::LeakRule::Texture        ? "texture"
                                                    : "growth";
  stats.LeakFound = found;
  stats.Converged = false;
  std::ostringstream s;
  s << std::setprecision(4) << "segmentation: the front leaked after iteration " << leak.Iteration
    << " (" << found.VolumeBeforeMl << " mL, then " << found.VolumeAfterMl << " mL at iteration "
    << leak.DetectedIteration << ", ";
  if (leak.Rule == detail::LeakRule::Bound)
  {
    s << "more than maximum_volume_ml " << p.MaximumVolumeMl << " mL";
  }
  else if (leak.Rule == detail::LeakRule::Texture)
  {
    s << "adding tissue whose intensities are more than leak_texture " << p.LeakTexture
      << " spreads from the lumen's";
  }
  else
  {
    s << "growing more than leak_growth " << p.LeakGrowth << " times faster";
  }
  s << ")";
  if (p.OnLeak == "fail" || leak.Iteration == 0)
  {
    throw Error(s.str() + "; " + LeakAdvice(p, leak.Rule));
  }
  log::Warning(s.str() + ": the result is the front before the leak; " + LeakAdvice(p, leak.Rule));
}

/// Inside voxels on the volume's own faces: the front may have leaked out of the organ. Warns
/// and returns true when there are any.
bool WarnAtVolumeBorder(const float* phi, const Box& box, const ImageGeometry& g)
{
  const std::array<int, 3> size{ box[3] - box[0] + 1, box[4] - box[1] + 1, box[5] - box[2] + 1 };
  const auto counts = FaceCounts(phi, size, { box[0], box[1], box[2] }, g.Size);
  std::string faces;
  for (int face = 0; face < 6; ++face)
  {
    if (counts[face] > 0)
    {
      faces += std::string(faces.empty() ? "" : ", ") + FaceName(face) + " face (" +
        std::to_string(counts[face]) + " voxels)";
    }
  }
  if (faces.empty())
  {
    return false;
  }
  log::Warning("segmentation reaches the volume's border at the " + faces +
    ": it may have leaked out of "
    "the organ");
  return true;
}
} // namespace

void CheckSegmentableSize(vtkImageData* volume, const std::string& name)
{
  int dims[3];
  volume->GetDimensions(dims);
  if (std::min({ dims[0], dims[1], dims[2] }) < MinimumSegmentationSize)
  {
    throw Error(name + ": the volume is " + std::to_string(dims[0]) + " x " +
      std::to_string(dims[1]) + " x " + std::to_string(dims[2]) +
      " voxels; segmentation needs at least " + std::to_string(MinimumSegmentationSize) +
      " along each axis");
  }
}

SegmentationResult detail::SegmentWithoutJoining(vtkImageData* volume,
  const SegmentationParameters& parameters, const Progress& progress, const RunOptions& options)
{
  const auto start = std::chrono::steady_clock::now();
  parameters.Validate();
  // The checks and (in Run) the flood's guess have no share of the progress, but report it.
  const std::array<double, 2> range =
    CheckVolumeAndSeeds(volume, parameters, progress.Sub(0.0, 0.0));
  if (parameters.ResampleMm > 0.0)
  {
    return SegmentResampled(volume, parameters, progress, options, start);
  }
  const ImageGeometry g = io::GetGeometry(volume);
  SegmentationResult result;
  SegmentationStatistics& stats = result.Statistics;
  vtkSmartPointer<vtkImageData> givenSpeed;
  if (!parameters.SpeedImage.empty())
  {
    const auto t = std::chrono::steady_clock::now();
    givenSpeed = ReadSpeedImage(parameters.SpeedImage, volume, progress.Sub(0.0, 0.0));
    detail::AddPhaseSeconds(&stats.PhaseSeconds, "speed", t);
    stats.SecondsSpeed += Seconds(t);
  }
  BoxedSegmentation run(
    volume, parameters, range[1] - range[0], givenSpeed, progress, options, stats);
  const detail::EvolutionOutput evolution = run.Run();
  const Box& box = run.GetBox();

  const auto pasteStart = std::chrono::steady_clock::now();
  const float* phi = static_cast<const float*>(evolution.LevelSet->GetScalarPointer());
  long long inside = PasteIntoGrid(phi, box, g, result, progress.Sub(0.95, 1.0, "output"));
  detail::AddPhaseSeconds(&stats.PhaseSeconds, "output", pasteStart);
  stats.Voxels = inside;
  stats.VolumeMl = inside * g.Spacing[0] * g.Spacing[1] * g.Spacing[2] / 1000.0;
  stats.Iterations = evolution.Iterations;
  stats.RmsChange = evolution.RmsChange;
  stats.Converged = evolution.Iterations < parameters.Iterations;
  stats.Roi = box;
  if (evolution.Leak)
  {
    ReportLeak(evolution, parameters, g, stats);
  }
  if (parameters.PartialVolume && inside > 0)
  {
    const auto pvStart = std::chrono::steady_clock::now();
    stats.Voxels = inside = HalfWayEdge(volume, result, inside);
    stats.VolumeMl = inside * g.Spacing[0] * g.Spacing[1] * g.Spacing[2] / 1000.0;
    detail::AddPhaseSeconds(&stats.PhaseSeconds, "partial volume", pvStart);
  }
  if (inside == 0)
  {
    throw Error("segmentation: the result is empty (the front collapsed after " +
      std::to_string(evolution.Iterations) +
      " iterations); raise the propagation, lower the curvature or check the seeds");
  }
  stats.TouchesVolumeBorder = WarnAtVolumeBorder(phi, box, g);
  stats.SecondsTotal = Seconds(start);
  progress.Report(1.0);
  return result;
}

} // namespace segmentation
} // namespace lumen
