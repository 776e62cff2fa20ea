// The three speed images of ITK-SNAP's preprocessing: edge (g = 1 / (1 + (|grad I| / kappa)^nu)
// on the Gaussian-smoothed gradient magnitude), threshold (a smooth band in [-1, 1]) and cluster
// (2p - 1 for the posterior p of one class of a Gaussian mixture initialised by k-means). The
// k-means is a few lines over at most ClusterSamples samples of 1 or 3 components, which is
// simpler and far quicker to build than ITK's statistics framework for this size.
#include "lumenError.h"
#include "lumenGeometry.h"
#include "lumenITKProgress.h"
#include "lumenITKVTKBridge.h"
#include "lumenSegmentationInternal.h"
#include "lumenVolumeIO.h"

#include <itkGradientMagnitudeRecursiveGaussianImageFilter.h>
#include <itkSmoothingRecursiveGaussianImageFilter.h>

#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace lumen
{
namespace segmentation
{

namespace
{
using FloatImage = itk::Image<float, 3>;

/// The voxel loops report progress every this many voxels (a few milliseconds of work), so a
/// cancel is seen within that.
constexpr size_t ReportEvery = size_t(1) << 20;

/// One component of a VTK volume as an ITK float image with the same frame.
FloatImage::Pointer ComponentToITK(vtkImageData* input, int component, const Progress& progress)
{
  vtkDataArray* scalars = input->GetPointData()->GetScalars();
  auto image = FloatImage::New();
  io::detail::CopyFrameToITK(input, image.GetPointer());
  image->Allocate();
  const vtkIdType n = scalars->GetNumberOfTuples();
  const int nc = scalars->GetNumberOfComponents();
  float* out = image->GetBufferPointer();
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro({
      const auto* in = static_cast<const VTK_TT*>(scalars->GetVoidPointer(0));
      for (vtkIdType i = 0; i < n; ++i)
      {
        if (static_cast<size_t>(i) % ReportEvery == 0)
        {
          progress.Report(static_cast<double>(i) / n);
        }
        out[i] = static_cast<float>(in[i * nc + component]);
      }
    });
    default:
      throw Error(
        "segmentation: unsupported voxel type " + std::string(scalars->GetDataTypeAsString()));
  }
  return image;
}

vtkSmartPointer<vtkImageData> ToVTK(const FloatImage* image)
{
  return io::ITKToVTK<float>(image);
}

vtkSmartPointer<vtkImageData> EdgeSpeed(vtkImageData* region, const SegmentationParameters& p,
  double intensityRange, const Progress& progress, const RunOptions& options)
{
  auto input = ComponentToITK(region, 0, progress.Sub(0.0, 0.05));
  using Gradient = itk::GradientMagnitudeRecursiveGaussianImageFilter<FloatImage, FloatImage>;
  auto gradient = Gradient::New();
  gradient->SetInput(input);
  gradient->SetSigma(p.EdgeSigma);
  detail::RunITKFilter(
    gradient.GetPointer(), progress.Sub(0.05, 0.9), options, "edge speed (gradient magnitude)");
  const Progress last = progress.Sub(0.9, 1.0);
  FloatImage::Pointer g = gradient->GetOutput();
  const double kappa = std::max(p.EdgeContrast * intensityRange, 1e-12);
  float* values = g->GetBufferPointer();
  const size_t n = g->GetBufferedRegion().GetNumberOfPixels();
  const float inverseKappa = static_cast<float>(1.0 / kappa);
  if (p.EdgeExponent == 3.0)
  {
    // ITK-SNAP's default exponent: a cube is far cheaper than pow over a whole volume.
    for (size_t i = 0; i < n; ++i)
    {
      if (i % ReportEvery == 0)
      {
        last.Report(static_cast<double>(i) / n);
      }
      const float x = values[i] * inverseKappa;
      values[i] = 1.0f / (1.0f + x * x * x);
    }
  }
  else
  {
    for (size_t i = 0; i < n; ++i)
    {
      if (i % ReportEvery == 0)
      {
        last.Report(static_cast<double>(i) / n);
      }
      values[i] = static_cast<float>(1.0 / (1.0 + std::pow(values[i] / kappa, p.EdgeExponent)));
    }
  }
  return ToVTK(g);
}

FloatImage::Pointer Smoothed(vtkImageData* region, int component, double sigma,
  const Progress& progress, const RunOptions& options)
{
  auto input = ComponentToITK(region, component, progress.Sub(0.0, 0.1));
  if (sigma <= 0.0)
  {
    return input;
  }
  using Smoothing = itk::SmoothingRecursiveGaussianImageFilter<FloatImage, FloatImage>;
  auto smoothing = Smoothing::New();
  smoothing->SetInput(input);
  smoothing->SetSigma(sigma);
  detail::RunITKFilter(smoothing.GetPointer(), progress.Sub(0.1, 1.0), options, "smoothing");
  FloatImage::Pointer out = smoothing->GetOutput();
  return out;
}

/// Intensity class of a voxel against the bands sorted by lower bound and merged where they
/// overlap: 2b inside band b, 2b + 1 in the gap between bands b and b + 1, -1 below the first or
/// above the last.
int BandClass(double x, const std::vector<std::array<double, 2>>& merged)
{
  for (size_t b = 0; b < merged.size(); ++b)
  {
    if (x <= merged[b][0])
    {
      return b == 0 ? -1 : static_cast<int>(2 * b - 1);
    }
    if (x < merged[b][1])
    {
      return static_cast<int>(2 * b);
    }
  }
  return -1;
}

/// The partial-volume voxels of an interface between two lumen contents (the gas-fluid level):
/// along one axis, a run of at most maxRun[axis] voxels in the gap between bands b and b + 1 with
/// band b on one side and band b + 1 on the other, each side at least two voxels deep, mixes the
/// two contents. Such a run gets the smaller speed of its two sides. Fat, whose intensity lies in
/// the same gap, is beyond the wall and never in so short a run between the two contents; a lone
/// band voxel in a noisy wall is not two voxels deep.
void FillBandInterfaces(const std::vector<signed char>& cls, float* speed, const int dims[3],
  const int maxRun[3], const Progress& progress)
{
  const size_t stride[3] = { 1, static_cast<size_t>(dims[0]),
    static_cast<size_t>(dims[0]) * static_cast<size_t>(dims[1]) };
  for (int axis = 0; axis < 3; ++axis)
  {
    if (maxRun[axis] < 1)
    {
      continue;
    }
    const int a1 = (axis + 1) % 3;
    const int a2 = (axis + 2) % 3;
    const int length = dims[axis];
    const size_t s = stride[axis];
    for (int u = 0; u < dims[a1]; ++u)
    {
      progress.Report((axis + static_cast<double>(u) / dims[a1]) / 3.0);
      for (int v = 0; v < dims[a2]; ++v)
      {
        const size_t base = u * stride[a1] + v * stride[a2];
        auto at = [&](int t) { return cls[base + t * s]; };
        int t = 2;
        while (t < length - 2)
        {
          const int c = at(t);
          if (c < 0 || c % 2 == 0)
          {
            ++t;
            continue;
          }
          int e = t;
          while (e < length && at(e) == c)
          {
            ++e;
          }
          const int before = at(t - 1);
          const bool sides = e + 1 < length && at(t - 2) == before && at(e + 1) == at(e) &&
            ((before == c - 1 && at(e) == c + 1) || (before == c + 1 && at(e) == c - 1));
          if (sides && e - t <= maxRun[axis])
          {
            const float inside = std::min(speed[base + (t - 1) * s], speed[base + e * s]);
            for (int r = t; r < e; ++r)
            {
              speed[base + r * s] = std::max(speed[base + r * s], inside);
            }
          }
          t = e;
        }
      }
    }
  }
}

vtkSmartPointer<vtkImageData> ThresholdSpeed(vtkImageData* region, const SegmentationParameters& p,
  const Progress& progress, const RunOptions& options)
{
  FloatImage::Pointer image = Smoothed(region, 0, p.RegionSigma, progress.Sub(0.0, 0.5), options);
  const Progress bandsProgress = progress.Sub(0.5, 0.8);
  float* values = image->GetBufferPointer();
  const size_t n = image->GetBufferedRegion().GetNumberOfPixels();
  const double w = p.ThresholdSmoothness;
  std::vector<std::array<double, 2>> bands{ { p.ThresholdLower, p.ThresholdUpper } };
  bands.insert(bands.end(), p.ThresholdBands.begin(), p.ThresholdBands.end());
  std::vector<std::array<double, 2>> merged = bands;
  std::sort(merged.begin(), merged.end());
  size_t m = 0;
  for (size_t b = 1; b < merged.size(); ++b)
  {
    if (merged[b][0] <= merged[m][1])
    {
      merged[m][1] = std::max(merged[m][1], merged[b][1]);
    }
    else
    {
      merged[++m] = merged[b];
    }
  }
  merged.resize(m + 1);
  const bool interfaces = merged.size() > 1 && p.ThresholdInterfaceWidth > 0.0;
  std::vector<signed char> cls(interfaces ? n : 0);
  for (size_t i = 0; i < n; ++i)
  {
    if (i % ReportEvery == 0)
    {
      bandsProgress.Report(static_cast<double>(i) / n);
    }
    const double x = values[i];
    if (interfaces)
    {
      cls[i] = static_cast<signed char>(BandClass(x, merged));
    }
    double best = -1.0;
    for (const auto& band : bands)
    {
      best = std::max(best, std::min(std::tanh((x - band[0]) / w), std::tanh((band[1] - x) / w)));
    }
    values[i] = static_cast<float>(best);
  }
  if (interfaces)
  {
    const auto size = image->GetBufferedRegion().GetSize();
    const auto spacing = image->GetSpacing();
    int dims[3];
    int maxRun[3];
    for (int d = 0; d < 3; ++d)
    {
      dims[d] = static_cast<int>(size[d]);
      maxRun[d] = static_cast<int>(std::floor(p.ThresholdInterfaceWidth / spacing[d] + 1e-6));
    }
    FillBandInterfaces(cls, values, dims, maxRun, progress.Sub(0.8, 1.0));
  }
  return ToVTK(image);
}

struct Mixture
{
  int K = 0;
  int D = 0;
  std::vector<double> Mean;     // K x D
  std::vector<double> Variance; // K x D
  std::vector<double> Weight;   // K

  /// Posterior of every class for sample x (D values) into `post` (K values).
  void Posterior(const float* x, size_t stride, double* post) const
  {
    double best = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < this->K; ++k)
    {
      double l = std::log(this->Weight[k]);
      for (int d = 0; d < this->D; ++d)
      {
        const double v = this->Variance[k * this->D + d];
        const double diff = x[d * stride] - this->Mean[k * this->D + d];
        l -= 0.5 * (diff * diff / v + std::log(v));
      }
      post[k] = l;
      best = std::max(best, l);
    }
    double sum = 0.0;
    for (int k = 0; k < this->K; ++k)
    {
      post[k] = std::exp(post[k] - best);
      sum += post[k];
    }
    for (int k = 0; k < this->K; ++k)
    {
      post[k] /= sum;
    }
  }
};

/// `m` samples (D values each, row by row) of `source`: all its voxels when it has no more than
/// m, else voxels drawn with a fixed seed (deterministic).
std::vector<double> DrawSamples(vtkDataArray* source, int D, size_t& m, int wanted)
{
  const size_t sourceCount = static_cast<size_t>(source->GetNumberOfTuples());
  std::mt19937 random(12345);
  std::uniform_int_distribution<size_t> pick(0, sourceCount - 1);
  m = std::min<size_t>(sourceCount, static_cast<size_t>(wanted));
  std::vector<double> samples(m * D);
  for (size_t s = 0; s < m; ++s)
  {
    const size_t i = (m == sourceCount) ? s : pick(random);
    for (int d = 0; d < D; ++d)
    {
      samples[s * D + d] = source->GetComponent(static_cast<vtkIdType>(i), d);
    }
  }
  return samples;
}

/// k-means of the samples into mixture.K classes, initialised at quantiles of the summed
/// intensity (`order`: the samples sorted by it), so deterministic; sets the mixture's means and
/// returns each sample's class.
std::vector<int> KMeans(
  const std::vector<double>& samples, size_t m, const std::vector<size_t>& order, Mixture& mixture)
{
  const int K = mixture.K;
  const int D = mixture.D;
  for (int k = 0; k < K; ++k)
  {
    const size_t s = order[std::min(m - 1, static_cast<size_t>((k + 0.5) * m / K))];
    for (int d = 0; d < D; ++d)
    {
      mixture.Mean[k * D + d] = samples[s * D + d];
    }
  }
  std::vector<int> label(m, 0);
  for (int iteration = 0; iteration < 50; ++iteration)
  {
    bool changed = false;
    for (size_t s = 0; s < m; ++s)
    {
      int best = 0;
      double bestDistance = std::numeric_limits<double>::infinity();
      for (int k = 0; k < K; ++k)
      {
        double distance = 0.0;
        for (int d = 0; d < D; ++d)
        {
          const double diff = samples[s * D + d] - mixture.Mean[k * D + d];
          distance += diff * diff;
        }
        if (distance < bestDistance)
        {
          bestDistance = distance;
          best = k;
        }
      }
      changed = changed || label[s] != best;
      label[s] = best;
    }
    std::vector<double> sum(K * D, 0.0);
    std::vector<double> count(K, 0.0);
    for (size_t s = 0; s < m; ++s)
    {
      count[label[s]] += 1.0;
      for (int d = 0; d < D; ++d)
      {
        sum[label[s] * D + d] += samples[s * D + d];
      }
    }
    for (int k = 0; k < K; ++k)
    {
      if (count[k] > 0.0)
      {
        for (int d = 0; d < D; ++d)
        {
          mixture.Mean[k * D + d] = sum[k * D + d] / count[k];
        }
      }
    }
    if (!changed && iteration > 0)
    {
      break;
    }
  }
  return label;
}

/// A Gaussian mixture of K classes fitted to the samples (D values each) by k-means: the classes'
/// means, variances (with a floor that keeps a near-constant class usable) and weights.
Mixture FitMixture(const std::vector<double>& samples, size_t m, int D, int K)
{
  std::vector<size_t> order(m);
  std::vector<double> total(m, 0.0);
  for (size_t s = 0; s < m; ++s)
  {
    order[s] = s;
    for (int d = 0; d < D; ++d)
    {
      total[s] += samples[s * D + d];
    }
  }
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return total[a] < total[b]; });
  Mixture mixture;
  mixture.K = K;
  mixture.D = D;
  mixture.Mean.assign(K * D, 0.0);
  mixture.Variance.assign(K * D, 0.0);
  mixture.Weight.assign(K, 1.0 / K);
  const std::vector<int> label = KMeans(samples, m, order, mixture);
  const double spread = total[order[m - 1]] - total[order[0]];
  const double floor = std::max(1e-6, std::pow(1e-3 * spread / D, 2.0));
  std::vector<double> count(K, 0.0);
  for (size_t s = 0; s < m; ++s)
  {
    count[label[s]] += 1.0;
    for (int d = 0; d < D; ++d)
    {
      const double diff = samples[s * D + d] - mixture.Mean[label[s] * D + d];
      mixture.Variance[label[s] * D + d] += diff * diff;
    }
  }
  for (int k = 0; k < K; ++k)
  {
    mixture.Weight[k] = std::max(count[k], 1.0) / static_cast<double>(m);
    for (int d = 0; d < D; ++d)
    {
      mixture.Variance[k * D + d] =
        std::max(floor, mixture.Variance[k * D + d] / std::max(count[k], 1.0));
    }
  }
  return mixture;
}

/// The mixture's class indices sorted by mean summed intensity, so "cluster": 0 is the darkest.
std::vector<int> ClassesByIntensity(const Mixture& mixture)
{
  const int K = mixture.K;
  const int D = mixture.D;
  std::vector<int> rank(K);
  for (int k = 0; k < K; ++k)
  {
    rank[k] = k;
  }
  auto meanSum = [&](int k)
  {
    double s = 0.0;
    for (int d = 0; d < D; ++d)
    {
      s += mixture.Mean[k * D + d];
    }
    return s;
  };
  std::sort(rank.begin(), rank.end(), [&](int a, int b) { return meanSum(a) < meanSum(b); });
  return rank;
}

/// The class that the voxels inside the seeds' bubbles belong to most; `data` holds the region's
/// n voxels per component, one component after the other.
int SeedsClass(vtkImageData* region, const std::vector<Seed>& seeds, const Mixture& mixture,
  const std::vector<float>& data, size_t n)
{
  const ImageGeometry geometry = io::GetGeometry(region);
  std::vector<double> votes(mixture.K, 0.0);
  std::vector<double> post(mixture.K);
  for (const Seed& seed : seeds)
  {
    const Eigen::Vector3d centre(seed.Point[0], seed.Point[1], seed.Point[2]);
    const Eigen::Vector3d c = geometry.PhysicalToIndex(centre);
    const int reach = 1 + static_cast<int>(seed.Radius / geometry.Spacing[0]);
    for (int dk = -reach; dk <= reach; ++dk)
      for (int dj = -reach; dj <= reach; ++dj)
        for (int di = -reach; di <= reach; ++di)
        {
          const Eigen::Vector3d index(
            std::round(c[0]) + di, std::round(c[1]) + dj, std::round(c[2]) + dk);
          if (!geometry.ContainsIndex(index) ||
            (geometry.IndexToPhysical(index) - centre).norm() > seed.Radius)
          {
            continue;
          }
          const size_t i = static_cast<size_t>(index[0]) +
            geometry.Size[0] *
              (static_cast<size_t>(index[1]) + geometry.Size[1] * static_cast<size_t>(index[2]));
          mixture.Posterior(&data[i], n, post.data());
          for (int k = 0; k < mixture.K; ++k)
          {
            votes[k] += post[k];
          }
        }
  }
  return static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
}

vtkSmartPointer<vtkImageData> ClusterSpeed(vtkImageData* region, vtkImageData* sampleSource,
  const SegmentationParameters& p, const Progress& progress, const RunOptions& options)
{
  const int D = region->GetPointData()->GetScalars()->GetNumberOfComponents();
  const int K = p.ClusterCount;
  std::vector<FloatImage::Pointer> channels;
  for (int d = 0; d < D; ++d)
  {
    channels.push_back(
      Smoothed(region, d, p.RegionSigma, progress.Sub(0.3 * d / D, 0.3 * (d + 1) / D), options));
  }
  const size_t n = channels[0]->GetBufferedRegion().GetNumberOfPixels();
  // Planar copy: value of voxel i, component d at data[d * n + i].
  std::vector<float> data(n * D);
  for (int d = 0; d < D; ++d)
  {
    std::copy_n(channels[d]->GetBufferPointer(), n, data.begin() + d * n);
  }
  channels.clear();
  // The mixture is fitted to samples of the whole volume, so the classes do not depend on the
  // working box (a box inside the organ would otherwise split the organ itself into classes).
  size_t m = 0;
  const std::vector<double> samples =
    DrawSamples(sampleSource->GetPointData()->GetScalars(), D, m, p.ClusterSamples);
  const Mixture mixture = FitMixture(samples, m, D, K);
  const std::vector<int> rank = ClassesByIntensity(mixture);
  const int chosen =
    p.Cluster >= 0 ? rank[p.Cluster] : SeedsClass(region, p.Seeds, mixture, data, n);
  progress.Report(0.6);
  auto speed = vtkSmartPointer<vtkImageData>::New();
  speed->CopyStructure(region);
  speed->AllocateScalars(VTK_FLOAT, 1);
  float* out = static_cast<float*>(speed->GetScalarPointer());
  std::vector<double> post(K);
  for (size_t i = 0; i < n; ++i)
  {
    if (i % ReportEvery == 0)
    {
      progress.Report(0.6 + 0.4 * i / n);
    }
    mixture.Posterior(&data[i], n, post.data());
    out[i] = static_cast<float>(2.0 * post[chosen] - 1.0);
  }
  progress.Report(1.0);
  return speed;
}
} // namespace

namespace detail
{
vtkSmartPointer<vtkImageData> ComputeSpeed(vtkImageData* region, vtkImageData* sampleSource,
  const SegmentationParameters& parameters, double intensityRange, const Progress& progress,
  const RunOptions& options)
{
  vtkDataArray* scalars = region ? region->GetPointData()->GetScalars() : nullptr;
  if (!scalars || scalars->GetNumberOfTuples() == 0)
  {
    throw Error("segmentation: the volume has no voxel values");
  }
  const int components = scalars->GetNumberOfComponents();
  if (parameters.Mode != "cluster" && components != 1)
  {
    throw ParameterError("segmentation parameter 'mode' = '" + parameters.Mode +
      "' needs a scalar (grey) volume, this one has " + std::to_string(components) +
      " components per voxel (use mode 'cluster' for colour)");
  }
  if (parameters.Mode == "edge")
  {
    return EdgeSpeed(region, parameters, intensityRange, progress, options);
  }
  if (parameters.Mode == "threshold")
  {
    return ThresholdSpeed(region, parameters, progress, options);
  }
  return ClusterSpeed(region, sampleSource ? sampleSource : region, parameters, progress, options);
}
} // namespace detail

} // namespace segmentation
} // namespace lumen
