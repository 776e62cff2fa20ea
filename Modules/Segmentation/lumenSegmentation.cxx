// Segment(): checks the input, picks the working box around the seeds, computes the speed image
// and evolves the front there, grows the box when the front reaches one of its sides, and pastes
// the result back into the full grid. Working in the box is what keeps a 512 x 512 x 400 CT from
// paying whole-volume preprocessing and level-set setup for a small organ.
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenSegmentationInternal.h"
#include "lumenVolumeIO.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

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

void CheckFinite(vtkDataArray* scalars)
{
  long long bad = 0;
  switch (scalars->GetDataType())
  {
    case VTK_FLOAT:
    case VTK_DOUBLE:
    {
      const vtkIdType n = scalars->GetNumberOfValues();
      for (vtkIdType i = 0; i < n; ++i)
      {
        bad += std::isfinite(scalars->GetVariantValue(i).ToDouble()) ? 0 : 1;
      }
      break;
    }
    default:
      return;
  }
  if (bad > 0)
  {
    throw Error("segmentation: the volume has " + std::to_string(bad) +
      " NaN/infinite voxels, so its speed image is undefined (replace them first, e.g. with "
      "'lumen convert')");
  }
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

/// Number of inside voxels (phi <= 0) within Band voxels of each face of a level-set image.
std::array<long long, 6> FaceCounts(const float* phi, const std::array<int, 3>& size)
{
  std::array<long long, 6> counts{};
  for (int k = 0; k < size[2]; ++k)
  {
    for (int j = 0; j < size[1]; ++j)
    {
      for (int i = 0; i < size[0]; ++i)
      {
        if (phi[i + static_cast<size_t>(size[0]) * (j + static_cast<size_t>(size[1]) * k)] > 0.0f)
        {
          continue;
        }
        const int index[3] = { i, j, k };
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

/// Block average of `volume` over `factor` voxels per axis (float, the same components); a
/// partial block at a far side averages what it holds. `coarse` gets its grid: voxel c is the
/// centre of fine voxels factor * c .. factor * c + factor - 1.
vtkSmartPointer<vtkImageData> Downsample(vtkImageData* volume, const ImageGeometry& g,
  const std::array<int, 3>& factor, ImageGeometry& coarse)
{
  coarse = g;
  for (int a = 0; a < 3; ++a)
  {
    coarse.Size[a] = (g.Size[a] + factor[a] - 1) / factor[a];
    coarse.Spacing[a] = g.Spacing[a] * factor[a];
  }
  const Eigen::Vector3d first = g.IndexToPhysical(
    Eigen::Vector3d((factor[0] - 1) / 2.0, (factor[1] - 1) / 2.0, (factor[2] - 1) / 2.0));
  coarse.Origin = { first[0], first[1], first[2] };
  vtkDataArray* scalars = volume->GetPointData()->GetScalars();
  const int nc = scalars->GetNumberOfComponents();
  const size_t n = static_cast<size_t>(coarse.NumberOfVoxels());
  std::vector<double> sum(n * nc, 0.0);
  std::vector<int> count(n, 0);
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro({
      const auto* in = static_cast<const VTK_TT*>(scalars->GetVoidPointer(0));
      size_t v = 0;
      for (int k = 0; k < g.Size[2]; ++k)
      {
        for (int j = 0; j < g.Size[1]; ++j)
        {
          const size_t row = static_cast<size_t>(coarse.Size[0]) *
            (static_cast<size_t>(j / factor[1]) +
              static_cast<size_t>(coarse.Size[1]) * (k / factor[2]));
          for (int i = 0; i < g.Size[0]; ++i, ++v)
          {
            const size_t c = row + i / factor[0];
            ++count[c];
            for (int d = 0; d < nc; ++d)
            {
              sum[c * nc + d] += static_cast<double>(in[v * nc + d]);
            }
          }
        }
      }
    });
    default:
      throw Error(
        "segmentation: unsupported voxel type " + std::string(scalars->GetDataTypeAsString()));
  }
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetDimensions(coarse.Size[0], coarse.Size[1], coarse.Size[2]);
  out->AllocateScalars(VTK_FLOAT, nc);
  io::SetGeometry(out, coarse);
  auto* values = static_cast<float*>(out->GetScalarPointer());
  for (size_t c = 0; c < n; ++c)
  {
    for (int d = 0; d < nc; ++d)
    {
      values[c * nc + d] = static_cast<float>(sum[c * nc + d] / std::max(count[c], 1));
    }
  }
  return out;
}

/// Pastes a box's level set into a grid-sized one (outside the box: the box's largest value,
/// which is outside); optionally also the mask. Counts the inside voxels and their extent.
vtkSmartPointer<vtkImageData> PasteIntoGrid(vtkImageData* boxPhi, const Box& box,
  const ImageGeometry& g, vtkSmartPointer<vtkImageData>* maskOut, long long& inside, Box& extent)
{
  const std::array<int, 3> size{ box[3] - box[0] + 1, box[4] - box[1] + 1, box[5] - box[2] + 1 };
  const float* phi = static_cast<const float*>(boxPhi->GetScalarPointer());
  float outside = 1.0f;
  for (size_t i = 0, n = static_cast<size_t>(size[0]) * size[1] * size[2]; i < n; ++i)
  {
    outside = std::max(outside, phi[i]);
  }
  auto levelSet = vtkSmartPointer<vtkImageData>::New();
  levelSet->SetDimensions(g.Size[0], g.Size[1], g.Size[2]);
  levelSet->AllocateScalars(VTK_FLOAT, 1);
  io::SetGeometry(levelSet, g);
  auto* ls = static_cast<float*>(levelSet->GetScalarPointer());
  std::fill_n(ls, g.NumberOfVoxels(), outside);
  unsigned char* mask = nullptr;
  if (maskOut)
  {
    *maskOut = vtkSmartPointer<vtkImageData>::New();
    (*maskOut)->SetDimensions(g.Size[0], g.Size[1], g.Size[2]);
    (*maskOut)->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
    io::SetGeometry(*maskOut, g);
    mask = static_cast<unsigned char*>((*maskOut)->GetScalarPointer());
    std::fill_n(mask, g.NumberOfVoxels(), static_cast<unsigned char>(0));
  }
  inside = 0;
  extent = { g.Size[0], g.Size[1], g.Size[2], -1, -1, -1 };
  for (int k = 0; k < size[2]; ++k)
  {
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
        if (v <= 0.0f)
        {
          ++inside;
          const int index[3] = { i + box[0], j + box[1], k + box[2] };
          for (int a = 0; a < 3; ++a)
          {
            extent[a] = std::min(extent[a], index[a]);
            extent[a + 3] = std::max(extent[a + 3], index[a]);
          }
          if (mask)
          {
            mask[target] = 1;
          }
        }
      }
    }
  }
  return levelSet;
}

/// The coarse level set sampled (trilinear) on the fine grid's `box`, in fine voxel units.
vtkSmartPointer<vtkImageData> Upsample(vtkImageData* coarsePhi, const ImageGeometry& cg,
  const std::array<int, 3>& factor, const ImageGeometry& g, const Box& box)
{
  ImageGeometry fine = g;
  for (int a = 0; a < 3; ++a)
  {
    fine.Size[a] = box[a + 3] - box[a] + 1;
  }
  const Eigen::Vector3d first = g.IndexToPhysical(Eigen::Vector3d(box[0], box[1], box[2]));
  fine.Origin = { first[0], first[1], first[2] };
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetDimensions(fine.Size[0], fine.Size[1], fine.Size[2]);
  out->AllocateScalars(VTK_FLOAT, 1);
  io::SetGeometry(out, fine);
  const float* c = static_cast<const float*>(coarsePhi->GetScalarPointer());
  float* v = static_cast<float*>(out->GetScalarPointer());
  const double scale = std::min({ factor[0], factor[1], factor[2] });
  // Per axis: the two coarse neighbours of each fine index and the weight of the upper one.
  std::array<std::vector<int>, 3> lower;
  std::array<std::vector<double>, 3> weight;
  for (int a = 0; a < 3; ++a)
  {
    for (int i = box[a]; i <= box[a + 3]; ++i)
    {
      const double x = std::clamp(
        (i - (factor[a] - 1) / 2.0) / factor[a], 0.0, static_cast<double>(cg.Size[a] - 1));
      const int l = std::min(static_cast<int>(x), std::max(0, cg.Size[a] - 2));
      lower[a].push_back(l);
      weight[a].push_back(cg.Size[a] > 1 ? x - l : 0.0);
    }
  }
  const size_t sx = 1, sy = static_cast<size_t>(cg.Size[0]),
               sz = static_cast<size_t>(cg.Size[0]) * cg.Size[1];
  const size_t dx = cg.Size[0] > 1 ? sx : 0, dy = cg.Size[1] > 1 ? sy : 0,
               dz = cg.Size[2] > 1 ? sz : 0;
  size_t o = 0;
  for (int k = 0; k < fine.Size[2]; ++k)
  {
    for (int j = 0; j < fine.Size[1]; ++j)
    {
      for (int i = 0; i < fine.Size[0]; ++i, ++o)
      {
        const size_t b = lower[0][i] * sx + lower[1][j] * sy + lower[2][k] * sz;
        const double wx = weight[0][i], wy = weight[1][j], wz = weight[2][k];
        const double c00 = c[b] * (1 - wx) + c[b + dx] * wx;
        const double c10 = c[b + dy] * (1 - wx) + c[b + dy + dx] * wx;
        const double c01 = c[b + dz] * (1 - wx) + c[b + dz + dx] * wx;
        const double c11 = c[b + dz + dy] * (1 - wx) + c[b + dz + dy + dx] * wx;
        const double value =
          (c00 * (1 - wy) + c10 * wy) * (1 - wz) + (c01 * (1 - wy) + c11 * wy) * wz;
        v[o] = static_cast<float>(scale * value);
      }
    }
  }
  return out;
}

/// `phi` of `box` re-framed onto the larger box `grown` (new voxels outside).
vtkSmartPointer<vtkImageData> Reframe(
  vtkImageData* phi, const Box& box, const Box& grown, const ImageGeometry& g)
{
  ImageGeometry big = g;
  for (int a = 0; a < 3; ++a)
  {
    big.Size[a] = grown[a + 3] - grown[a] + 1;
  }
  Box local{ box[0] - grown[0], box[1] - grown[1], box[2] - grown[2], box[3] - grown[0],
    box[4] - grown[1], box[5] - grown[2] };
  long long inside = 0;
  Box extent;
  auto out = PasteIntoGrid(phi, local, big, nullptr, inside, extent);
  const Eigen::Vector3d first = g.IndexToPhysical(Eigen::Vector3d(grown[0], grown[1], grown[2]));
  big.Origin = { first[0], first[1], first[2] };
  io::SetGeometry(out, big);
  return out;
}

struct BoxedRun
{
  Box Region;
  detail::EvolutionOutput Evolution;
};

/// Speed and evolution in `box` of `volume` (grid `g`), from `initial` (on the box, or null for
/// the seeds' bubbles); grows the box, continuing from the level set reached, while the front
/// touches one of its sides.
BoxedRun EvolveInBox(vtkImageData* volume, const ImageGeometry& g, Box box,
  vtkSmartPointer<vtkImageData> initial, vtkImageData* sampleSource,
  const SegmentationParameters& parameters, double intensityRange, bool checkSeeds,
  SegmentationStatistics& stats, const Progress& progress, const RunOptions& options)
{
  BoxedRun run;
  const int maxGrowths = 8;
  // The iteration limit is for the whole evolution: a grown box continues from the level set
  // reached with the iterations left.
  SegmentationParameters remaining = parameters;
  int done = 0;
  for (int attempt = 0;; ++attempt)
  {
    const double begin = attempt == 0 ? 0.0 : 0.6;
    const Progress step = progress.Sub(begin, std::min(0.95, begin + (attempt == 0 ? 0.6 : 0.1)));
    vtkSmartPointer<vtkImageData> region = Crop(volume, g, box);
    auto t0 = std::chrono::steady_clock::now();
    vtkSmartPointer<vtkImageData> speed = detail::ComputeSpeed(
      region, sampleSource, parameters, intensityRange, step.Sub(0.0, 0.2, "speed image"), options);
    stats.SecondsSpeed += Seconds(t0);
    if (checkSeeds && attempt == 0)
    {
      const double minimum = parameters.Mode == "edge" ? 0.1 : 0.0;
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
    t0 = std::chrono::steady_clock::now();
    remaining.Iterations = parameters.Iterations - done;
    run.Evolution =
      detail::Evolve(speed, initial, remaining, step.Sub(0.2, 1.0, "level-set evolution"), options);
    done += run.Evolution.Iterations;
    run.Evolution.Iterations = done;
    stats.SecondsEvolution += Seconds(t0);
    run.Region = box;
    const std::array<int, 3> size{ box[3] - box[0] + 1, box[4] - box[1] + 1, box[5] - box[2] + 1 };
    const auto counts =
      FaceCounts(static_cast<const float*>(run.Evolution.LevelSet->GetScalarPointer()), size);
    Box grown = box;
    bool grow = false;
    for (int face = 0; face < 6; ++face)
    {
      const int a = face % 3;
      const bool atBorder = face < 3 ? box[a] == 0 : box[a + 3] == g.Size[a] - 1;
      if (counts[face] == 0 || atBorder)
      {
        continue;
      }
      const int by =
        std::max(static_cast<int>(std::ceil(parameters.RoiMargin / g.Spacing[a])), size[a] / 2);
      if (face < 3)
      {
        grown[a] = std::max(0, box[a] - by);
      }
      else
      {
        grown[a + 3] = std::min(g.Size[a] - 1, box[a + 3] + by);
      }
      grow = true;
    }
    if (!grow || !parameters.RoiGrow || attempt >= maxGrowths || done >= parameters.Iterations)
    {
      return run;
    }
    log::Debug("segmentation: the front reached the working box's side; growing it");
    initial = Reframe(run.Evolution.LevelSet, box, grown, g);
    box = grown;
    ++stats.RoiGrowths;
  }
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
  CheckFinite(scalars);
  double range[2];
  scalars->GetRange(range, 0);
  return detail::ComputeSpeed(volume, volume, parameters, range[1] - range[0], progress, options);
}

SegmentationResult Segment(vtkImageData* volume, const SegmentationParameters& parameters,
  const Progress& progress, const RunOptions& options)
{
  const auto start = std::chrono::steady_clock::now();
  parameters.Validate();
  vtkDataArray* scalars = volume ? volume->GetPointData()->GetScalars() : nullptr;
  if (!scalars || scalars->GetNumberOfTuples() == 0)
  {
    throw Error("segmentation: the volume has no voxel values");
  }
  if (parameters.Mode != "cluster" && scalars->GetNumberOfComponents() != 1)
  {
    throw ParameterError("--mode " + parameters.Mode +
      " needs a scalar (grey) volume, this one has " +
      std::to_string(scalars->GetNumberOfComponents()) +
      " components per voxel (use --mode cluster for colour)");
  }
  CheckFinite(scalars);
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
  double range[2];
  scalars->GetRange(range, 0);

  if (parameters.Roi)
  {
    const Box& r = *parameters.Roi;
    for (int a = 0; a < 3; ++a)
    {
      if (r[a] < 0 || r[a + 3] >= g.Size[a])
      {
        throw ParameterError("--roi: the box exceeds the volume (size " +
          std::to_string(g.Size[0]) + " x " + std::to_string(g.Size[1]) + " x " +
          std::to_string(g.Size[2]) + ")");
      }
    }
  }
  SegmentationResult result;
  SegmentationStatistics& stats = result.Statistics;
  std::array<int, 3> factor{ 1, 1, 1 };
  if (parameters.CoarseSpacing > 0.0)
  {
    for (int a = 0; a < 3; ++a)
    {
      factor[a] =
        std::max(1, static_cast<int>(std::floor(parameters.CoarseSpacing / g.Spacing[a] + 1e-6)));
      // A coarse grid needs room for the front: keep at least 16 voxels per axis.
      while (factor[a] > 1 && g.Size[a] / factor[a] < 16)
      {
        --factor[a];
      }
    }
  }
  const bool coarse = factor[0] * factor[1] * factor[2] > 1;
  stats.CoarseFactor = factor;

  vtkSmartPointer<vtkImageData> initial;
  Box box;
  if (coarse)
  {
    ImageGeometry cg;
    auto t0 = std::chrono::steady_clock::now();
    vtkSmartPointer<vtkImageData> small = Downsample(volume, g, factor, cg);
    stats.SecondsSpeed += Seconds(t0);
    Box coarseBox;
    if (parameters.Roi)
    {
      for (int a = 0; a < 3; ++a)
      {
        coarseBox[a] = (*parameters.Roi)[a] / factor[a];
        coarseBox[a + 3] = std::min(cg.Size[a] - 1, (*parameters.Roi)[a + 3] / factor[a]);
      }
    }
    else
    {
      coarseBox = SeedBox(cg, parameters.Seeds, parameters.RoiMargin);
    }
    const BoxedRun first = EvolveInBox(small, cg, coarseBox, nullptr, volume, parameters,
      range[1] - range[0], true, stats, progress.Sub(0.0, 0.6, "coarse pass"), options);
    stats.CoarseIterations = first.Evolution.Iterations;
    long long inside = 0;
    Box extent;
    const vtkSmartPointer<vtkImageData> coarsePhi =
      PasteIntoGrid(first.Evolution.LevelSet, first.Region, cg, nullptr, inside, extent);
    if (inside == 0)
    {
      throw Error("segmentation: the result is empty (the front collapsed after " +
        std::to_string(first.Evolution.Iterations) +
        " coarse iterations); raise the propagation, lower the curvature or check the seeds");
    }
    // The fine box: the coarse result's extent with a margin of two coarse voxels and the band.
    for (int a = 0; a < 3; ++a)
    {
      const int margin = 2 * factor[a] + Band + 2;
      box[a] = std::max(0, extent[a] * factor[a] - margin);
      box[a + 3] = std::min(g.Size[a] - 1, extent[a + 3] * factor[a] + factor[a] - 1 + margin);
      if (parameters.Roi && !parameters.RoiGrow)
      {
        box[a] = std::max(box[a], (*parameters.Roi)[a]);
        box[a + 3] = std::min(box[a + 3], (*parameters.Roi)[a + 3]);
      }
    }
    initial = Upsample(coarsePhi, cg, factor, g, box);
  }
  else if (parameters.Roi)
  {
    box = *parameters.Roi;
  }
  else
  {
    box = SeedBox(g, parameters.Seeds, parameters.RoiMargin);
  }
  const BoxedRun fine =
    EvolveInBox(volume, g, box, initial, volume, parameters, range[1] - range[0], !coarse, stats,
      coarse ? progress.Sub(0.6, 0.97, "fine pass") : progress.Sub(0.0, 0.97), options);
  const detail::EvolutionOutput& evolution = fine.Evolution;
  box = fine.Region;

  // Paste the box's level set into the full grid.
  long long inside = 0;
  Box extent;
  result.Mask = vtkSmartPointer<vtkImageData>::New();
  result.LevelSet = PasteIntoGrid(evolution.LevelSet, box, g, &result.Mask, inside, extent);
  const float* ls = static_cast<const float*>(result.LevelSet->GetScalarPointer());
  stats.Voxels = inside;
  stats.VolumeMl = inside * g.Spacing[0] * g.Spacing[1] * g.Spacing[2] / 1000.0;
  stats.Iterations = evolution.Iterations;
  stats.RmsChange = evolution.RmsChange;
  stats.Converged = evolution.Iterations < parameters.Iterations;
  stats.Roi = box;
  if (inside == 0)
  {
    throw Error("segmentation: the result is empty (the front collapsed after " +
      std::to_string(evolution.Iterations) +
      " iterations); raise the propagation, lower the curvature or check the seeds");
  }
  // Inside voxels on the volume's own faces: the front may have leaked out of the organ.
  const auto counts = FaceCounts(ls, g.Size);
  std::string faces;
  for (int face = 0; face < 6; ++face)
  {
    if (counts[face] > 0)
    {
      faces += std::string(faces.empty() ? "" : ", ") + FaceName(face) + " face (" +
        std::to_string(counts[face]) + " voxels)";
    }
  }
  if (!faces.empty())
  {
    stats.TouchesVolumeBorder = true;
    log::Warning("segmentation reaches the volume's border at the " + faces +
      ": it may have leaked out of the organ");
  }
  stats.SecondsTotal = Seconds(start);
  progress.Report(1.0);
  return result;
}

} // namespace segmentation
} // namespace lumen
