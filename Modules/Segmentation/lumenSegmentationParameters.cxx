// SegmentationParameters: validation, presets and the strict JSON form saved beside every mask.
#include "lumenError.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <cmath>
#include <sstream>

namespace lumen
{
namespace segmentation
{

namespace
{
void CheckRange(double value, double lo, double hi, const char* name)
{
  if (!std::isfinite(value) || value < lo || value > hi)
  {
    std::ostringstream s;
    s << value << " is out of range [" << lo << ", " << hi << "]";
    throw ParameterError(name, s.str());
  }
}
} // namespace

std::vector<std::string> SegmentationParameters::PresetNames()
{
  return { "report", "itksnap-edge", "itksnap-region" };
}

void SegmentationParameters::ApplyPreset(const std::string& preset, const std::string& name)
{
  if (preset == "report")
  {
    this->Propagation = 1.0;
    this->Curvature = 0.2;
    this->Advection = 5.0;
  }
  else if (preset == "itksnap-edge")
  {
    this->Propagation = 1.0;
    this->Curvature = 0.2;
    this->Advection = 2.0;
  }
  else if (preset == "itksnap-region")
  {
    this->Propagation = 1.0;
    this->Curvature = 0.2;
    this->Advection = 0.0;
  }
  else
  {
    throw ParameterError(name + ": unknown preset '" + Excerpt(preset) +
      "' (presets: report, itksnap-edge, itksnap-region)");
  }
}

std::vector<std::string> SegmentationParameters::OrganNames()
{
  return { "esophagus", "stomach", "duodenum", "airway", "colon" };
}

namespace
{
/// The texture rule of the organs whose band would take in the lung parenchyma next to them: a
/// lumen of air (-1000 HU) with a noise of 15 to 20 HU is unlike the parenchyma (-900 .. -500)
/// at five spreads, 75 to 100 HU.
constexpr double LungLeakTexture = 5.0;
} // namespace

void SegmentationParameters::ApplyOrgan(const std::string& organ, const std::string& name)
{
  // Every organ is a CT lumen found by its intensity (threshold speed, ITK-SNAP's region
  // weights): the gas in it, and for the stomach and duodenum their fluid contents too.
  const auto gas = [this](double upper, double smoothness, double sigma)
  {
    this->Mode = "threshold";
    this->ApplyPreset("itksnap-region");
    this->ThresholdLower = -1100.0;
    this->ThresholdUpper = upper;
    this->ThresholdBands.clear();
    this->ThresholdSmoothness = smoothness;
    this->RegionSigma = sigma;
  };
  // What only some organs set starts from its default, so one organ chosen after another (in
  // the viewer's panel) keeps nothing of the first.
  const SegmentationParameters defaults;
  this->PartialVolume = defaults.PartialVolume;
  this->LeakTexture = defaults.LeakTexture;
  this->JoinGapMm = defaults.JoinGapMm;
  if (organ == "airway")
  {
    // Lumen air is about -1000 .. -940 HU and lung parenchyma -900 .. -500: the bound's ramp
    // (-950 .. -910) stays below the parenchyma, and a little smoothing keeps the front out of
    // the partial volume at the bronchi's tips. Converges after about 800 iterations on the
    // shared chest CT.
    gas(-930.0, 20.0, 0.7);
    // That bound lies inside the edge (a voxel half air, half wall is far above it): the
    // converged front is moved to the half-way value between the air and the wall.
    this->PartialVolume = true;
    // The band's front runs 0.6 to 0.9 mm inside the wall, so in a bronchus of 3.3 mm radius its
    // tip is about 2.5 mm across: with curvature 0.5 it stalled half-way along the airway
    // phantom's thinnest fourth-generation branches (Dice 0.946), with 0.3 it runs on to their
    // tips but for the last (3.1 mm) one's distal third (Dice 0.966).
    this->Curvature = 0.3;
    this->Iterations = 2000;
    this->RoiMargin = 30.0;
    // All the conducting airways hold about 150 mL (the anatomical dead space).
    this->MaximumVolumeMl = 150.0;
    this->LeakTexture = LungLeakTexture;
  }
  else if (organ == "esophagus")
  {
    // Mostly collapsed: the little gas in it, against wall and mediastinal fat (-100 HU).
    gas(-400.0, 30.0, 1.0);
    this->Curvature = 0.4;
    this->Iterations = 1500;
    this->RoiMargin = 20.0;
    // About 25 cm at most 2 cm wide when distended: some 80 mL.
    this->MaximumVolumeMl = 150.0;
    // Its band takes in the lung beside it.
    this->LeakTexture = LungLeakTexture;
  }
  else if (organ == "stomach" || organ == "duodenum")
  {
    // Gas and the fluid contents as two bands, so the fat between them stays outside; a stiffer
    // front squeezes less through contacts with organs of the contents' intensity.
    this->ApplyGasAndFluidBands();
    this->ThresholdBands = { { -15.0, 40.0 } };
    this->Curvature = organ == "stomach" ? 1.0 : 0.5;
    this->Iterations = 1500;
    this->RoiMargin = organ == "stomach" ? 30.0 : 20.0;
    // A stomach holds 1 to 1.5 L, at most about 4 L; the duodenum (25 cm, 3 cm wide) 200 mL.
    this->MaximumVolumeMl = organ == "stomach" ? 4000.0 : 400.0;
  }
  else if (organ == "colon")
  {
    // Distended for CT colonography (room air or CO2): gas well below -700 HU against the wall.
    gas(-700.0, 30.0, 1.0);
    this->Curvature = 0.3;
    this->Iterations = 2000;
    this->RoiMargin = 40.0;
    // A colon distended for CT colonography holds 1.5 to 3 L of gas.
    this->MaximumVolumeMl = 4000.0;
    // A stretch that stayed collapsed (a few mm of gas channel) stops the front; the pieces the
    // seeds lie in are joined across gaps of up to 20 mm (lumenSegmentationJoin.cxx).
    this->JoinGapMm = 20.0;
  }
  else
  {
    throw ParameterError(name + ": unknown organ '" + Excerpt(organ) +
      "' (organs: esophagus, stomach, duodenum, airway, colon)");
  }
}

void SegmentationParameters::ApplyGasAndFluidBands()
{
  this->Mode = "threshold";
  this->ApplyPreset("itksnap-region");
  this->ThresholdLower = -1100.0;
  this->ThresholdUpper = -400.0;
  this->ThresholdBands = { { -15.0, 25.0 } };
  this->ThresholdSmoothness = 8.0;
  this->RegionSigma = 1.5;
}

void SegmentationParameters::Validate() const
{
  if (this->Mode != "edge" && this->Mode != "threshold" && this->Mode != "cluster")
  {
    throw ParameterError(
      "mode", "unknown mode '" + Excerpt(this->Mode) + "' (modes: edge, threshold, cluster)");
  }
  CheckRange(this->Propagation, -100.0, 100.0, "propagation");
  CheckRange(this->Curvature, 0.0, 100.0, "curvature");
  if (this->LeakGrowth != 0.0)
  {
    CheckRange(this->LeakGrowth, 1.0 + 1e-9, 1000.0, "leak_growth");
  }
  if (this->LeakTexture != 0.0)
  {
    CheckRange(this->LeakTexture, 1.0, 100.0, "leak_texture");
  }
  CheckRange(this->MaximumVolumeMl, 0.0, 1e7, "maximum_volume_ml");
  CheckRange(this->JoinGapMm, 0.0, 100.0, "join_gap_mm");
  if (this->OnLeak != "keep" && this->OnLeak != "fail")
  {
    throw ParameterError(
      "on_leak", "must be 'keep' or 'fail', got '" + Excerpt(this->OnLeak) + "'");
  }
  CheckRange(this->Advection, 0.0, 100.0, "advection");
  if (this->Iterations < 1 || this->Iterations > 100000)
  {
    throw ParameterError(
      "iterations", std::to_string(this->Iterations) + " must be in [1, 100000]");
  }
  CheckRange(this->RmsThreshold, 0.0, 1.0, "rms_threshold");
  CheckRange(this->VolumeTolerance, 0.0, 1.0, "volume_tolerance");
  CheckRange(this->EdgeSigma, 0.1, 20.0, "edge_sigma");
  CheckRange(this->EdgeContrast, 1e-6, 1.0, "edge_contrast");
  CheckRange(this->EdgeExponent, 1.0, 10.0, "edge_exponent");
  CheckRange(this->ThresholdLower, -1e9, 1e9, "threshold_lower");
  CheckRange(this->ThresholdUpper, -1e9, 1e9, "threshold_upper");
  if (this->ThresholdUpper <= this->ThresholdLower)
  {
    throw ParameterError("threshold_upper", "must be above threshold_lower");
  }
  for (size_t i = 0; i < this->ThresholdBands.size(); ++i)
  {
    const auto& band = this->ThresholdBands[i];
    if (!std::isfinite(band[0]) || !std::isfinite(band[1]) || band[1] <= band[0])
    {
      std::ostringstream s;
      s << "[" << band[0] << ", " << band[1] << "] needs finite bounds, the lower below the upper";
      throw ParameterError("threshold_bands[" + std::to_string(i) + "]", s.str());
    }
  }
  CheckRange(this->ThresholdSmoothness, 1e-6, 1e9, "threshold_smoothness");
  CheckRange(this->ThresholdInterfaceWidth, 0.0, 50.0, "threshold_interface_width");
  if (this->ClusterCount < 2 || this->ClusterCount > 10)
  {
    throw ParameterError(
      "cluster_count", std::to_string(this->ClusterCount) + " must be in [2, 10]");
  }
  if (this->Cluster < -1 || this->Cluster >= this->ClusterCount)
  {
    throw ParameterError("cluster",
      std::to_string(this->Cluster) +
        " must be -1 (the seeds' class) or in [0, cluster_count - 1]");
  }
  if (this->ClusterSamples < 100 || this->ClusterSamples > 10000000)
  {
    throw ParameterError(
      "cluster_samples", std::to_string(this->ClusterSamples) + " must be in [100, 10000000]");
  }
  CheckRange(this->RegionSigma, 0.0, 20.0, "region_sigma");
  CheckRange(this->RoiMargin, 1e-3, 1e4, "roi_margin");
  if (this->ResampleMm != 0.0)
  {
    CheckRange(this->ResampleMm, 0.1, 20.0, "resample_mm");
  }
  if (this->ResampleMm != 0.0 && this->Roi)
  {
    throw ParameterError(
      "roi", "cannot be combined with resample_mm: the box is in the input's voxels");
  }
  if (this->Roi)
  {
    const auto& r = *this->Roi;
    if (r[0] > r[3] || r[1] > r[4] || r[2] > r[5])
    {
      throw ParameterError("roi", "each lower index must not exceed the upper one");
    }
  }
  if (!this->SpeedImage.empty() && !io::IsVolumePath(this->SpeedImage))
  {
    throw ParameterError("speed_image",
      Quoted(this->SpeedImage) +
        " is not a volume Lumen reads (NRRD, MetaImage, NIfTI, a DICOM or slice folder)");
  }
  if (this->Seeds.empty())
  {
    throw ParameterError("seeds", "at least one seed is needed");
  }
  for (size_t i = 0; i < this->Seeds.size(); ++i)
  {
    const Seed& seed = this->Seeds[i];
    for (double v : seed.Point)
    {
      if (!std::isfinite(v))
      {
        throw ParameterError("seeds[" + std::to_string(i) + "]", "the point is not finite");
      }
    }
    if (!std::isfinite(seed.Radius) || seed.Radius <= 0.0 || seed.Radius > 1000.0)
    {
      throw ParameterError(
        "seeds[" + std::to_string(i) + "]", "the radius must be in (0, 1000] mm");
    }
  }
}

Json SegmentationParameters::ToJson() const
{
  Json seeds = Json::array();
  for (const Seed& seed : this->Seeds)
  {
    seeds.push_back({ { "point", seed.Point }, { "radius", seed.Radius } });
  }
  Json json = { { "mode", this->Mode }, { "propagation", this->Propagation },
    { "curvature", this->Curvature }, { "advection", this->Advection },
    { "iterations", this->Iterations }, { "rms_threshold", this->RmsThreshold },
    { "volume_tolerance", this->VolumeTolerance }, { "edge_sigma", this->EdgeSigma },
    { "edge_contrast", this->EdgeContrast }, { "edge_exponent", this->EdgeExponent },
    { "threshold_lower", this->ThresholdLower }, { "threshold_upper", this->ThresholdUpper },
    { "threshold_smoothness", this->ThresholdSmoothness },
    { "threshold_bands", this->ThresholdBands },
    { "threshold_interface_width", this->ThresholdInterfaceWidth },
    { "cluster_count", this->ClusterCount }, { "cluster", this->Cluster },
    { "cluster_samples", this->ClusterSamples }, { "region_sigma", this->RegionSigma },
    { "partial_volume", this->PartialVolume }, { "roi_margin", this->RoiMargin },
    { "roi_grow", this->RoiGrow }, { "resample_mm", this->ResampleMm },
    { "leak_growth", this->LeakGrowth }, { "leak_texture", this->LeakTexture },
    { "maximum_volume_ml", this->MaximumVolumeMl }, { "on_leak", this->OnLeak },
    { "join_gap_mm", this->JoinGapMm }, { "speed_image", this->SpeedImage }, { "seeds", seeds } };
  json["roi"] = this->Roi ? Json(*this->Roi) : Json(nullptr);
  return json;
}

SegmentationParameters SegmentationParameters::FromJson(
  const Json& json, const std::string& context)
{
  CheckKnownKeys(json,
    { "organ", "preset", "mode", "propagation", "curvature", "advection", "iterations",
      "rms_threshold", "volume_tolerance", "edge_sigma", "edge_contrast", "edge_exponent",
      "threshold_lower", "threshold_upper", "threshold_smoothness", "threshold_bands",
      "threshold_interface_width", "cluster_count", "cluster", "cluster_samples", "region_sigma",
      "partial_volume", "roi_margin", "roi", "roi_grow", "resample_mm", "leak_growth",
      "leak_texture", "maximum_volume_ml", "on_leak", "join_gap_mm", "speed_image", "seeds" },
    context);
  SegmentationParameters p;
  // An organ, then a preset, so explicit values in the same file override them.
  if (json.contains("organ"))
  {
    std::string organ;
    ReadIfPresent(json, "organ", organ, context);
    p.ApplyOrgan(organ, context + ": key 'organ'");
  }
  if (json.contains("preset"))
  {
    std::string preset;
    ReadIfPresent(json, "preset", preset, context);
    p.ApplyPreset(preset, context + ": key 'preset'");
  }
  ReadIfPresent(json, "mode", p.Mode, context);
  ReadIfPresent(json, "propagation", p.Propagation, context);
  ReadIfPresent(json, "curvature", p.Curvature, context);
  ReadIfPresent(json, "advection", p.Advection, context);
  ReadIfPresent(json, "iterations", p.Iterations, context);
  ReadIfPresent(json, "rms_threshold", p.RmsThreshold, context);
  ReadIfPresent(json, "volume_tolerance", p.VolumeTolerance, context);
  ReadIfPresent(json, "edge_sigma", p.EdgeSigma, context);
  ReadIfPresent(json, "edge_contrast", p.EdgeContrast, context);
  ReadIfPresent(json, "edge_exponent", p.EdgeExponent, context);
  ReadIfPresent(json, "threshold_lower", p.ThresholdLower, context);
  ReadIfPresent(json, "threshold_upper", p.ThresholdUpper, context);
  ReadIfPresent(json, "threshold_smoothness", p.ThresholdSmoothness, context);
  std::vector<std::vector<double>> bands;
  ReadIfPresent(json, "threshold_bands", bands, context);
  for (const std::vector<double>& band : bands)
  {
    if (band.size() != 2)
    {
      ThrowKeyError(context, "threshold_bands", "must be a list of [lower, upper] pairs");
    }
    p.ThresholdBands.push_back({ band[0], band[1] });
  }
  ReadIfPresent(json, "threshold_interface_width", p.ThresholdInterfaceWidth, context);
  ReadIfPresent(json, "cluster_count", p.ClusterCount, context);
  ReadIfPresent(json, "cluster", p.Cluster, context);
  ReadIfPresent(json, "cluster_samples", p.ClusterSamples, context);
  ReadIfPresent(json, "region_sigma", p.RegionSigma, context);
  ReadIfPresent(json, "partial_volume", p.PartialVolume, context);
  ReadIfPresent(json, "roi_margin", p.RoiMargin, context);
  ReadIfPresent(json, "resample_mm", p.ResampleMm, context);
  ReadIfPresent(json, "leak_growth", p.LeakGrowth, context);
  ReadIfPresent(json, "leak_texture", p.LeakTexture, context);
  ReadIfPresent(json, "maximum_volume_ml", p.MaximumVolumeMl, context);
  ReadIfPresent(json, "on_leak", p.OnLeak, context);
  ReadIfPresent(json, "join_gap_mm", p.JoinGapMm, context);
  ReadIfPresent(json, "speed_image", p.SpeedImage, context);
  ReadIfPresent(json, "roi_grow", p.RoiGrow, context);
  if (json.contains("roi") && !json["roi"].is_null())
  {
    std::array<int, 6> roi{};
    ReadIfPresent(json, "roi", roi, context);
    p.Roi = roi;
  }
  if (json.contains("seeds"))
  {
    const Json& seeds = json["seeds"];
    if (!seeds.is_array())
    {
      ThrowKeyError(context, "seeds", "must be a list of {\"point\": [x, y, z], \"radius\": r}");
    }
    for (size_t i = 0; i < seeds.size(); ++i)
    {
      const std::string where = context + ": seeds[" + std::to_string(i) + "]";
      CheckKnownKeys(seeds[i], { "point", "radius", "name", "index", "arc_length" }, where);
      Seed seed;
      if (!seeds[i].contains("point"))
      {
        ThrowKeyError(where, "point", "is missing");
      }
      ReadIfPresent(seeds[i], "point", seed.Point, where);
      ReadIfPresent(seeds[i], "radius", seed.Radius, where);
      p.Seeds.push_back(seed);
    }
  }
  return p;
}

std::vector<Seed> SegmentationParameters::SeedsFromJson(
  const Json& seedsJson, const std::string& context)
{
  if (!seedsJson.is_object() || !seedsJson.contains("seeds") || !seedsJson["seeds"].is_array())
  {
    throw ParameterError(context + ": expected an object with a \"seeds\" list");
  }
  std::vector<Seed> seeds;
  for (size_t i = 0; i < seedsJson["seeds"].size(); ++i)
  {
    const Json& entry = seedsJson["seeds"][i];
    const std::string where = context + ": seeds[" + std::to_string(i) + "]";
    if (!entry.is_object() || !entry.contains("point"))
    {
      throw ParameterError(where + ": key 'point' is missing");
    }
    Seed seed;
    ReadIfPresent(entry, "point", seed.Point, where);
    ReadIfPresent(entry, "radius", seed.Radius, where);
    seeds.push_back(seed);
  }
  if (seeds.empty())
  {
    throw ParameterError(context + ": the \"seeds\" list is empty");
  }
  return seeds;
}

Json SegmentationStatistics::ToJson() const
{
  Json json = { { "voxels", this->Voxels }, { "volume_ml", this->VolumeMl },
    { "iterations", this->Iterations }, { "rms_change", this->RmsChange },
    { "converged", this->Converged }, { "roi", this->Roi }, { "roi_growths", this->RoiGrowths },
    { "touches_volume_border", this->TouchesVolumeBorder }, { "seconds_speed", this->SecondsSpeed },
    { "seconds_evolution", this->SecondsEvolution }, { "seconds_total", this->SecondsTotal },
    { "seconds_per_phase", this->PhaseSeconds },
    { "leak",
      this->LeakFound
        ? Json{ { "iteration", this->LeakFound->Iteration },
            { "detected_iteration", this->LeakFound->DetectedIteration },
            { "volume_before", this->LeakFound->VolumeBeforeMl },
            { "volume_after", this->LeakFound->VolumeAfterMl }, { "rule", this->LeakFound->Rule } }
        : Json(nullptr) } };
  json["joins"] = Json::array();
  for (const Join& join : this->Joins)
  {
    json["joins"].push_back(
      { { "point", join.Point }, { "gap_mm", join.GapMm }, { "volume_ml", join.VolumeMl } });
  }
  return json;
}

} // namespace segmentation
} // namespace lumen
