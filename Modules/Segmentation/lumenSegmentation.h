// Segmentation: from seeds inside an organ to a binary mask of its lumen, with ITK level-set active
// contours as ITK-SNAP offers them (report section 3: balloon 1.0, curvature 0.20, advection 5.0).
// The volume is first turned into a speed image (edge, threshold or cluster); the bubbles around
// the seeds, flooded through the lumen's high speed down to the wall, give the initial level set,
// and the front evolves (geodesic active contour for edge speed,
// region competition for threshold/cluster speed) inside a box around the seeds that grows when
// the front reaches its side; a flooded edge front evolves in the flood's box and a margin, and
// the speed image covers a coarse guess of that box. Everything the user sets is one
// SegmentationParameters struct that the CLI, `lumen run`, `lumen sweep` and the viewer share and
// save beside their results.
#ifndef lumenSegmentation_h
#define lumenSegmentation_h

#include "lumenJson.h"
#include "lumenProgress.h"

#include <vtkSmartPointer.h>

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

class vtkImageData;

namespace lumen
{
namespace segmentation
{

/// One bubble of the initial level set: a centre (LPS, mm) and a radius (mm, > 0).
struct Seed
{
  std::array<double, 3> Point{ 0.0, 0.0, 0.0 };
  double Radius = 3.0;
};

struct SegmentationParameters
{
  /// Speed image: "edge" (geodesic active contour), "threshold" or "cluster" (region competition).
  std::string Mode = "edge";
  ///@{
  /// Weights of the level-set terms; defaults are the report's preset (1.0, 0.20, 5.0).
  /// Propagation (balloon) in [-100, 100], curvature in [0, 100], advection in [0, 100]
  /// (advection is used by "edge" mode only).
  double Propagation = 1.0;
  double Curvature = 0.2;
  double Advection = 5.0;
  ///@}
  /// Iteration limit, >= 1.
  int Iterations = 800;
  /// Stop when the RMS change of the level set per iteration falls below this (>= 0; 0: never).
  double RmsThreshold = 0.002;
  /// Also stop when the inside volume changed by less than this fraction over the last 20
  /// iterations (in [0, 1]; 0: never). The RMS change alone rarely falls on noisy data, where
  /// the balloon keeps the front jittering at the wall.
  double VolumeTolerance = 0.002;
  ///@{
  /// Edge speed g = 1 / (1 + (|grad I_sigma| / kappa)^nu), kappa = EdgeContrast x the volume's
  /// intensity range. Sigma in mm (0.1 .. 20), contrast in (0, 1], exponent in [1, 10]. These are
  /// ITK-SNAP's defaults.
  double EdgeSigma = 1.0;
  double EdgeContrast = 0.04;
  double EdgeExponent = 3.0;
  ///@}
  ///@{
  /// Threshold speed in [-1, 1]: positive between Lower and Upper, with a tanh ramp of width
  /// ThresholdSmoothness (intensity units, > 0) at each bound. Defaults: gas in CT (HU).
  double ThresholdLower = -1200.0;
  double ThresholdUpper = -400.0;
  double ThresholdSmoothness = 50.0;
  /// More bands [lower, upper] that count as inside (the speed is the best band's), so gas and
  /// fluid can both be lumen without the fat whose intensity lies between them. Default: none.
  std::vector<std::array<double, 2>> ThresholdBands;
  /// Partial-volume interface between two bands (mm, 0 .. 50; 0: off): along an axis, a run of
  /// voxels in the intensity gap between two bands that is at most this long and has the lower
  /// band on one side and the upper band on the other (a gas-fluid level) counts as inside.
  /// Default 5 mm.
  double ThresholdInterfaceWidth = 5.0;
  ///@}
  ///@{
  /// Cluster speed 2p - 1, p the posterior of the chosen class of a Gaussian mixture fitted by
  /// k-means to ClusterSamples voxels of the region (ClusterCount in [2, 10]); Cluster is the
  /// class index (sorted by mean intensity), or -1 for the class of the voxels at the seeds.
  int ClusterCount = 3;
  int Cluster = -1;
  int ClusterSamples = 20000;
  ///@}
  /// Gaussian pre-smoothing (mm) of the volume for threshold and cluster speed (0: none).
  double RegionSigma = 0.0;
  /// After convergence, move the front within one voxel to the half-way value between the
  /// lumen and the wall next to it (lumenPartialVolume.h); the airway preset turns it on.
  bool PartialVolume = false;
  /// Margin (mm) of the working box around the seeds' bubbles, > 0.
  double RoiMargin = 30.0;
  /// Explicit working box, voxel indices i0,j0,k0,i1,j1,k1 (inclusive); grows like the automatic
  /// one unless RoiGrow is false.
  std::optional<std::array<int, 6>> Roi;
  /// Grow the box when the front reaches one of its sides (not the volume's border).
  bool RoiGrow = true;
  /// Resample the volume to this isotropic spacing (mm, 0.1 .. 20; 0: off) before segmenting,
  /// and the level set back onto the input's grid after (linear), where the mask is its negative
  /// part. Thin slices or fine pixels cost fewer voxels and iterations this way.
  double ResampleMm = 0.0;
  ///@{
  /// Leak detection (lumenLevelSetLeak.h). LeakGrowth: a front has leaked when the volume it
  /// adds in ten iterations grows to more than this factor times the least it added in ten
  /// iterations over the hundred before (and to 2 % of its volume), once it is well past the
  /// seeds' bubbles (0: off, else in (1, 1000]; default 3). LeakTexture: a front has leaked when
  /// at least half of the voxels it adds in ten iterations (and a 3 mm ball's worth) lie where
  /// most of the voxels within 3 mm are tissue it may enter whose intensities are more than this
  /// many spreads from those in every seed's bubble (lumenLeakTexture.h); region speeds only (the
  /// edge speed is positive everywhere); 0 (the default): off, else in [1, 100]; the airway and
  /// esophagus presets set 5. MaximumVolumeMl: a
  /// front holding more than this has leaked (mL, >= 0; 0: no bound; the organ presets set one).
  /// OnLeak: "keep" (the last front before the leak is the result, with a warning and the leak in
  /// the statistics) or "fail" (an error naming the parameter to change).
  double LeakGrowth = 3.0;
  double LeakTexture = 0.0;
  double MaximumVolumeMl = 0.0;
  std::string OnLeak = "keep";
  ///@}
  /// Joining the pieces the seeds lie in (lumenSegmentationJoin.cxx; region speeds only): when
  /// the front leaves seeds in separate pieces (a stretch narrowed to a thin channel stopped it),
  /// a second front runs across each gap of at most this many mm, and its mask joins the result
  /// where it connects the pieces; each join is in the statistics and a warning. 0 (the
  /// default): off, else in (0, 100]; the colon preset sets 20.
  double JoinGapMm = 0.0;
  /// A speed or probability image from elsewhere (a learned model's organ probability map, say)
  /// that replaces the speed `Mode` would compute; empty (the default): compute it. Any format
  /// io::ReadVolume reads, one component, resampled (linear) onto the volume's grid when its
  /// grid differs; voxels it does not cover get speed -1. Values all in [0, 1]: a probability p,
  /// used as speed 2p - 1 (ITK-SNAP's convention, positive inside); else values in [-1, 1]: a
  /// speed, used as it is. The front then evolves as region competition (advection unused).
  /// A relative path is relative to the working directory.
  std::string SpeedImage;
  std::vector<Seed> Seeds;

  /// True when the front evolves as a geodesic active contour on the edge speed (mode "edge"
  /// without a speed image), else as region competition on a speed in [-1, 1].
  bool UsesEdgeSpeed() const { return this->Mode == "edge" && this->SpeedImage.empty(); }

  /// Throws lumen::ParameterError naming the parameter (JSON key).
  void Validate() const;
  /// Sets the three weights from a preset: "report", "itksnap-edge" or "itksnap-region".
  /// Throws lumen::ParameterError naming `name` and the presets for an unknown one.
  void ApplyPreset(const std::string& preset, const std::string& name = "preset");
  static std::vector<std::string> PresetNames();
  /// The organs ApplyOrgan knows: esophagus, stomach, duodenum, airway, colon.
  static std::vector<std::string> OrganNames();
  /// Sets the speed (mode, bands, ramp, smoothing), the weights, the iteration limit and the
  /// working box's margin for a CT lumen of that organ (HU; README, "Organ presets", gives the
  /// values and their sources); leaves the seeds and every other member as they are. Throws
  /// lumen::ParameterError naming `name` and the organs for an unknown one.
  void ApplyOrgan(const std::string& organ, const std::string& name = "organ");
  /// Threshold mode for a CT lumen holding gas and fluid (HU): gas [-1100, -400] and fluid
  /// [-15, 25] as two bands, so the fat between them (-100) stays outside, with ITK-SNAP's region
  /// weights, a narrow ramp (8 HU) and 1.5 mm smoothing. The fluid needs a bubble of its own.
  void ApplyGasAndFluidBands();
  Json ToJson() const;
  /// Strict: an unknown key or a wrong type is a ParameterError naming `context` and the key.
  static SegmentationParameters FromJson(const Json& json, const std::string& context);
  /// Reads the "seeds" list of a phantom's seeds.json (each with "point" and "radius").
  static std::vector<Seed> SeedsFromJson(const Json& seedsJson, const std::string& context);
};

struct SegmentationStatistics
{
  long long Voxels = 0;
  double VolumeMl = 0.0;
  int Iterations = 0; ///< of the last (final-box) evolution
  double RmsChange = 0.0;
  bool Converged = false;   ///< stopped by the RMS threshold, not the iteration limit
  std::array<int, 6> Roi{}; ///< final working box (voxel indices, inclusive)
  int RoiGrowths = 0;
  bool TouchesVolumeBorder = false;
  double SecondsSpeed = 0.0;
  double SecondsEvolution = 0.0;
  double SecondsTotal = 0.0;
  /// Wall seconds of each phase (summed over the box's growths): "conversion" (cropping and
  /// copies between VTK and ITK), "speed", "flood", "descent", "levelset_setup" (the sparse
  /// field's layers and the advection field, up to the first iteration), "leak_texture" (the
  /// texture rule's map, with leak_texture), "iterations",
  /// "output" (the level set and mask on the input's grid).
  std::map<std::string, double> PhaseSeconds;
  /// The leak the evolution stopped at, if any: the iteration of the front kept (the last
  /// before the leak), the iteration the leak was seen at, and the volumes (mL) at those two.
  struct Leak
  {
    int DetectedIteration = 0;
    int Iteration = 0;
    double VolumeBeforeMl = 0.0;
    double VolumeAfterMl = 0.0;
    std::string Rule; ///< "growth", "maximum_volume" or "texture"
  };
  std::optional<Leak> LeakFound;
  /// A gap between two pieces the seeds lay in that a second front crossed (JoinGapMm): the
  /// point half-way across it (LPS, mm), its width (mm), and the volume the second front added.
  struct Join
  {
    std::array<double, 3> Point{};
    double GapMm = 0.0;
    double VolumeMl = 0.0;
  };
  std::vector<Join> Joins;
  /// "leak": {iteration, detected_iteration, volume_before, volume_after (mL), rule} or null;
  /// "joins": [{point, gap_mm, volume_ml}].
  Json ToJson() const;
};

struct SegmentationResult
{
  vtkSmartPointer<vtkImageData> Mask;     ///< unsigned char 0/1, the input's grid and frame
  vtkSmartPointer<vtkImageData> LevelSet; ///< float, negative inside, the input's grid and frame
  SegmentationStatistics Statistics;
};

/// Options of a run that do not change its result.
struct RunOptions
{
  /// Threads for the ITK filters inside (0: ITK's default). `lumen sweep` uses 1 per job.
  int Threads = 0;
};

/// Segments `volume` (scalar, or RGB/vector for cluster mode). Throws lumen::ParameterError for
/// bad parameters (a seed outside the volume, edge mode on a colour volume), lumen::Error for
/// data it cannot segment (NaN voxels, a seed where the speed is ~0, an empty result) and
/// lumen::CancelledError when cancelled. Warns (lumen::log) when the front reaches the volume's
/// border. Progress covers the whole run.
SegmentationResult Segment(vtkImageData* volume, const SegmentationParameters& parameters,
  const Progress& progress = {}, const RunOptions& options = {});

/// Fewest voxels along each axis a volume needs to be segmented: the sparse-field level set keeps
/// its layers (two on each side of the front) inside the image.
constexpr int MinimumSegmentationSize = 4;

/// Throws lumen::Error "<name>: the volume is 1 x 1 x 1 voxels; segmentation needs at least 4
/// along each axis" when an axis of `volume` has fewer than MinimumSegmentationSize voxels.
void CheckSegmentableSize(vtkImageData* volume, const std::string& name);

/// The speed image of `volume` over its whole grid (float, same frame). Used by Segment on its
/// working box and by the benchmark's whole-volume peer.
vtkSmartPointer<vtkImageData> ComputeSpeedImage(vtkImageData* volume,
  const SegmentationParameters& parameters, const Progress& progress = {},
  const RunOptions& options = {});

/// The speed image in `file` on `volume`'s grid (float, same frame), as
/// SegmentationParameters::SpeedImage describes it. Throws lumen::Error naming the file and why:
/// unreadable, more than one component, NaN or infinite values, values outside [-1, 1] that are
/// not a probability map in [0, 1], or no overlap with the volume.
vtkSmartPointer<vtkImageData> ReadSpeedImage(
  const std::filesystem::path& file, vtkImageData* volume, const Progress& progress = {});

/// Agreement of two masks on the same grid (non-zero = inside).
struct MaskComparison
{
  double Dice = 0.0;
  double Jaccard = 0.0;
  double VolumeMl = 0.0;
  double TruthVolumeMl = 0.0;
  double VolumeDifferencePercent = 0.0; ///< 100 (V - Vtruth) / Vtruth
  double MeanSurfaceDistanceMm = 0.0;   ///< symmetric mean over both boundaries
  double Hausdorff95Mm = 0.0;           ///< 95th percentile of the symmetric boundary distances
  Json ToJson() const;
};

/// Throws lumen::Error when the grids differ (size, spacing, origin) or a mask is not scalar,
/// lumen::CancelledError when cancelled.
MaskComparison CompareMasks(vtkImageData* mask, vtkImageData* truth, const Progress& progress = {});

} // namespace segmentation
} // namespace lumen

#endif
