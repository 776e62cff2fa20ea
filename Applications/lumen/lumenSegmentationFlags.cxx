#include "lumenSegmentationFlags.h"

#include "lumenError.h"
#include "lumenParse.h"

#include <cmath>

namespace lumen
{
namespace cli
{

SegmentationFlags::SegmentationFlags(CLI::App* app, const std::string& section)
  : Flags(app, section)
{
  const std::string prefix = section.empty() ? "" : section + ".";
  using P = segmentation::SegmentationParameters;
  std::string organs;
  for (const std::string& name : P::OrganNames())
  {
    organs += (organs.empty() ? "" : ", ") + name;
  }
  app->add_option("--organ", this->OrganName,
    "Parameters for an organ (" + organs +
      "): speed, bands, weights, iterations and box margin, and on run the path's plane "
      "spacing and clearance (README: Organ presets); "
      "other flags override it");
  app->add_option("--preset", this->Preset,
    "Weights: report (1, 0.2, 5), itksnap-edge (1, 0.2, 2) or itksnap-region (1, 0.2, 0)");
  auto& flags = this->Flags;
  this->Mode = flags.Add("--mode", &P::Mode, "mode", "Speed image: edge, threshold or cluster");
  flags.Add("--propagation", &P::Propagation, "propagation", "Balloon weight");
  flags.Add("--curvature", &P::Curvature, "curvature", "Curvature weight");
  flags.Add("--advection", &P::Advection, "advection", "Advection weight (edge mode)");
  flags.Add("--iterations", &P::Iterations, "iterations", "Iteration limit (>= 1)");
  flags.Add("--rms", &P::RmsThreshold, "rms_threshold", "RMS-change convergence threshold");
  flags.Add(
    "--lower", &P::ThresholdLower, "threshold_lower", "Threshold mode: lower intensity bound");
  flags.Add(
    "--upper", &P::ThresholdUpper, "threshold_upper", "Threshold mode: upper intensity bound");
  RecordFlag(app, prefix + "threshold_bands",
    app->add_option("--band", this->Bands,
      "Threshold mode: one more band lower,upper that counts as inside (e.g. fluid besides gas); "
      "repeatable"));
  flags.Add("--smoothness", &P::ThresholdSmoothness, "threshold_smoothness",
    "Threshold mode: width of the ramp at each bound");
  flags.Add("--interface-width", &P::ThresholdInterfaceWidth, "threshold_interface_width",
    "Threshold mode: runs of voxels between two bands at most this long (mm, 0: off) with one "
    "band on each side (a gas-fluid level) count as inside");
  flags.Add("--region-sigma", &P::RegionSigma, "region_sigma",
    "Threshold/cluster mode: Gaussian pre-smoothing (mm, 0: none)");
  flags.AddSwitch("--partial-volume", &P::PartialVolume, true, "partial_volume",
    "Move the converged front within one voxel to the value half-way between the lumen and its "
    "wall (the airway preset's default)");
  flags.AddSwitch("--no-partial-volume", &P::PartialVolume, false, "partial_volume",
    "Keep the converged front where the speed put it");
  flags.Add(
    "--clusters", &P::ClusterCount, "cluster_count", "Cluster mode: number of classes (2..10)");
  flags.Add("--cluster", &P::Cluster, "cluster",
    "Cluster mode: class index by brightness (-1: the seeds')");
  RecordFlag(app, prefix + "roi",
    app->add_option("--roi", this->Roi, "Working box i0,j0,k0,i1,j1,k1 (voxels, inclusive)"));
  flags.Add("--roi-margin", &P::RoiMargin, "roi_margin",
    "Margin (mm) of the automatic working box around the seeds' bubbles");
  flags.AddSwitch("--no-roi-grow", &P::RoiGrow, false, "roi_grow", "Keep the working box fixed");
  flags.Add("--resample", &P::ResampleMm, "resample_mm",
    "Segment on an isotropic grid of this spacing (mm, 0.1..20) and bring the result back onto "
    "the input's grid (0: the input's own grid)");
  flags.Add("--leak-growth", &P::LeakGrowth, "leak_growth",
    "Leak: the volume added per 10 iterations growing to more than this factor times the least "
    "added over the 100 before (0: off)");
  flags.Add("--leak-texture", &P::LeakTexture, "leak_texture",
    "Leak: most of the voxels added per 10 iterations lying in tissue whose intensities are more "
    "than this many of the seeds' bubbles' spreads from theirs (1..100, 0: off; threshold, "
    "cluster and speed-image modes)");
  flags.Add("--max-volume", &P::MaximumVolumeMl, "maximum_volume_ml",
    "Leak: the front's volume above this (mL, 0: no bound)");
  flags.Add("--on-leak", &P::OnLeak, "on_leak",
    "What a leak does: keep (the front before it, with a warning) or fail");
  flags.Add("--join-gap", &P::JoinGapMm, "join_gap_mm",
    "Join the pieces the seeds lie in across gaps of up to this many mm with a second front "
    "(a collapsed stretch; 0: off; the colon preset's 20)");
  flags.Add("--speed-image", &P::SpeedImage, "speed_image",
    "Use this speed or probability image (any volume format; e.g. a learned model's organ "
    "probability map) instead of computing the speed; resampled (linear) onto the volume's grid "
    "when its grid differs. Values all in [0, 1]: a probability p, used as speed 2p - 1 "
    "(positive inside, as in ITK-SNAP); else values in [-1, 1]: a speed, used as it is. The "
    "front evolves as region competition");
}

void SegmentationFlags::Apply(segmentation::SegmentationParameters& p) const
{
  if (!this->OrganName.empty())
  {
    p.ApplyOrgan(this->OrganName, "--organ");
  }
  if (!this->Preset.empty())
  {
    p.ApplyPreset(this->Preset, "--preset");
  }
  this->Flags.Apply(p);
  if (!this->Bands.empty())
  {
    p.ThresholdBands.clear();
    for (const std::string& text : this->Bands)
    {
      const std::vector<double> v = ParseNumberList(text, "--band");
      if (v.size() != 2 || !(v[0] < v[1]))
      {
        throw ParameterError(
          "--band '" + text + "': expected lower,upper with the lower below the upper");
      }
      p.ThresholdBands.push_back({ v[0], v[1] });
    }
  }
  if (!this->Roi.empty())
  {
    const std::vector<double> v = ParseNumberList(this->Roi, "--roi");
    if (v.size() != 6)
    {
      throw ParameterError("--roi '" + this->Roi + "': expected i0,j0,k0,i1,j1,k1 (voxels)");
    }
    std::array<int, 6> roi{};
    for (int i = 0; i < 6; ++i)
    {
      roi[i] = static_cast<int>(std::lround(v[i]));
    }
    p.Roi = roi;
  }
}

bool SegmentationFlags::ModeChosen() const
{
  return !this->OrganName.empty() || this->Mode->count() > 0;
}

} // namespace cli
} // namespace lumen
