// A sweep past one machine: the grid written as job files for a scheduler (a Slurm job array,
// a GNU parallel command list), each task running one row of the grid into DIR/rows/, and the
// rows merged afterwards into the sweep.csv and sweep.json a local `lumen sweep` writes.
#ifndef lumenSweepCluster_h
#define lumenSweepCluster_h

#include <filesystem>
#include <string>
#include <vector>

namespace lumen
{
namespace cli
{
namespace sweep
{

/// The schedulers --emit writes files for: "slurm" (DIR/sweep.slurm), "parallel"
/// (DIR/sweep.parallel).
std::vector<std::string> SchedulerNames();

/// Writes the job file for `scheduler` into `out`: one task per row of `config`'s grid, each
/// running this same `lumen` binary with `--row K`. Throws lumen::ParameterError naming --emit
/// for an unknown scheduler.
void EmitSweep(const std::filesystem::path& config, const std::string& scheduler,
  const std::filesystem::path& out);

/// Runs row `row` (0-based) of `config`'s grid and writes it atomically to
/// `out`/rows/row-<K>.json. A row already there with the same key and no error is kept. Throws
/// lumen::ParameterError naming --row when `row` is out of range, and lumen::Error when the row
/// failed (after writing it, so the collected sweep shows the error).
void RunSweepRow(
  const std::filesystem::path& config, long long row, const std::filesystem::path& out);

/// Merges `folder`/rows/row-*.json into `folder`/sweep.csv and sweep.json in row order. Missing
/// rows are an error naming their indices (nothing is written); failed rows are a warning.
void CollectSweep(const std::filesystem::path& folder);

} // namespace sweep
} // namespace cli
} // namespace lumen

#endif
