// The grid of a segmentation parameter sweep, shared by `lumen sweep` on one machine and by the
// row-at-a-time form a cluster scheduler runs: reading sweep.json (volumes, base parameters, grid
// and list), expanding it into rows in a fixed order, running one row, and writing the rows as
// sweep.csv and sweep.json.
#ifndef lumenSweepGrid_h
#define lumenSweepGrid_h

#include "lumenJson.h"
#include "lumenSegmentation.h"

#include <vtkSmartPointer.h>

#include <filesystem>
#include <string>
#include <vector>

class vtkImageData;

namespace lumen
{
namespace cli
{
namespace sweep
{

/// One entry of the config's "volumes" list; the images are read only when a row needs them.
struct SweepVolume
{
  std::string Name;
  std::filesystem::path Volume;
  std::filesystem::path Truth; ///< empty: no truth mask, no metrics
  std::vector<segmentation::Seed> Seeds;
  vtkSmartPointer<vtkImageData> Image;
  vtkSmartPointer<vtkImageData> TruthImage;
};

/// One row of the sweep: a volume and a complete, validated parameter set.
struct SweepJob
{
  size_t Volume = 0;
  Json Parameters;
  std::string Key; ///< volume name and parameters: what identifies a row across runs
};

/// A sweep config read and expanded. Rows are ordered parameter set by parameter set (grid
/// combinations, the last grid key varying fastest, then list entries), each over every volume.
struct SweepGrid
{
  std::vector<SweepVolume> Volumes;
  std::vector<SweepJob> Jobs;
  std::vector<std::filesystem::path> Inputs; ///< the config, volumes and truth masks
};

/// Reads and checks a sweep config; throws lumen::ParameterError naming the file and key.
SweepGrid ReadSweepGrid(const std::filesystem::path& configPath);

/// Reads the volume (and truth mask) of every volume that `jobs` use and that is not read yet.
void ReadVolumeImages(SweepGrid& grid, const std::vector<SweepJob>& jobs);

/// Segments one row with ITK single-threaded (rows run side by side) and returns its result
/// row: key, volume, parameters, volume_ml, iterations_run, converged, metrics (with a truth
/// mask), seconds; a failure is the row's "error" rather than an exception.
Json RunSweepJob(const SweepJob& job, const SweepVolume& volume);

/// The rows as CSV: volume, each scalar parameter, the metrics, then the run's statistics.
std::string SweepCsv(const Json& rows);

/// Writes `folder`/sweep.json ({"rows": rows}) and `folder`/sweep.csv, each atomically.
void WriteSweepFiles(const std::filesystem::path& folder, const Json& rows);

} // namespace sweep
} // namespace cli
} // namespace lumen

#endif
