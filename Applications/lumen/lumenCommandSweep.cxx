// lumen sweep --config sweep.json --out DIR: a grid (or list) of segmentation parameter sets over
// one or more volumes, run on all cores (one job per thread, ITK single-threaded inside each),
// written to DIR/sweep.csv and DIR/sweep.json (in the grid's order) after every row; rows already
// in DIR/sweep.json (same volume and parameters) are skipped, so an interrupted sweep resumes.
// --emit, --row and --collect run the same grid past one machine (lumenSweepCluster.h).
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenOutput.h"
#include "lumenSweepCluster.h"
#include "lumenSweepGrid.h"

#include <algorithm>
#include <atomic>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

namespace
{
namespace fs = std::filesystem;
using lumen::Json;
using lumen::cli::sweep::SweepGrid;
using lumen::cli::sweep::SweepJob;

struct SweepOptions
{
  std::string Config;
  std::string Output;
  int Threads = 0;
  std::string Emit;
  long long Row = 0;
  bool HasRow = false;
  std::string Collect;
};

/// The rows of an earlier run in `jsonPath` (none when it does not exist yet).
Json ReadPreviousRows(const fs::path& jsonPath)
{
  if (!fs::exists(jsonPath))
  {
    return Json::array();
  }
  const Json previous = lumen::ReadJsonFile(jsonPath);
  if (!previous.is_object() || !previous.contains("rows") || !previous["rows"].is_array())
  {
    throw lumen::Error(jsonPath.string() + ": not a sweep result (no \"rows\" list)");
  }
  return previous["rows"];
}

/// The jobs whose key is not among `rows` yet.
std::vector<SweepJob> JobsNotDone(const std::vector<SweepJob>& jobs, const Json& rows)
{
  std::set<std::string> done;
  for (const Json& row : rows)
  {
    done.insert(row.value("key", std::string()));
  }
  std::vector<SweepJob> todo;
  for (const SweepJob& job : jobs)
  {
    if (!done.count(job.Key))
    {
      todo.push_back(job);
    }
  }
  return todo;
}

/// `rows` in the grid's order (rows of parameter sets no longer in the config last, as they
/// were), so the files do not depend on which thread finished first and a collected sweep
/// matches a local one.
Json InGridOrder(const std::vector<SweepJob>& jobs, const Json& rows)
{
  std::map<std::string, size_t> position;
  for (size_t i = 0; i < jobs.size(); ++i)
  {
    position.emplace(jobs[i].Key, i);
  }
  std::vector<std::pair<size_t, size_t>> order; // (grid position or past the end, row index)
  for (size_t r = 0; r < rows.size(); ++r)
  {
    const auto it = position.find(rows[r].value("key", std::string()));
    order.emplace_back(it == position.end() ? jobs.size() : it->second, r);
  }
  std::sort(order.begin(), order.end());
  Json ordered = Json::array();
  for (const auto& [where, r] : order)
  {
    ordered.push_back(rows[r]);
  }
  return ordered;
}

/// Runs `todo` on `threads` threads; `onRow` is called with each result row, one call at a time.
void RunJobsOnThreads(const SweepGrid& grid, const std::vector<SweepJob>& todo,
  unsigned int threads, const std::function<void(const Json&)>& onRow)
{
  std::mutex mutex;
  std::atomic<size_t> next{ 0 };
  std::atomic<size_t> finished{ 0 };
  lumen::cli::ProgressPrinter printer("sweep");
  lumen::Progress progress = printer.GetProgress();
  auto work = [&]
  {
    for (size_t i = next++; i < todo.size(); i = next++)
    {
      const SweepJob& job = todo[i];
      const Json row = lumen::cli::sweep::RunSweepJob(job, grid.Volumes[job.Volume]);
      std::lock_guard<std::mutex> lock(mutex);
      onRow(row);
      try
      {
        progress.Report(static_cast<double>(++finished) / todo.size());
      }
      catch (const lumen::CancelledError&)
      {
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned int t = 0; t < std::min<size_t>(threads, std::max<size_t>(todo.size(), 1)); ++t)
  {
    pool.emplace_back(work);
  }
  for (std::thread& t : pool)
  {
    t.join();
  }
  printer.Finish();
}

void RunSweep(const SweepOptions& o)
{
  SweepGrid grid = lumen::cli::sweep::ReadSweepGrid(o.Config);
  const fs::path out = o.Output;
  const fs::path jsonPath = out / "sweep.json";
  const fs::path csvPath = out / "sweep.csv";
  lumen::CheckOutputNotInput(jsonPath, grid.Inputs, "--out");
  lumen::CheckOutputNotInput(csvPath, grid.Inputs, "--out");
  Json rows = InGridOrder(grid.Jobs, ReadPreviousRows(jsonPath));
  const std::vector<SweepJob> todo = JobsNotDone(grid.Jobs, rows);
  lumen::log::Info("sweep: " + std::to_string(grid.Jobs.size()) + " rows, " +
    std::to_string(grid.Jobs.size() - todo.size()) + " already done");
  lumen::cli::sweep::ReadVolumeImages(grid, todo);
  fs::create_directories(out);
  const unsigned int threads = o.Threads > 0 ? static_cast<unsigned int>(o.Threads)
                                             : std::max(1u, std::thread::hardware_concurrency());
  RunJobsOnThreads(grid, todo, threads,
    [&](const Json& row)
    {
      rows.push_back(row);
      rows = InGridOrder(grid.Jobs, rows);
      lumen::cli::sweep::WriteSweepFiles(out, rows);
    });
  lumen::cli::sweep::WriteSweepFiles(out, rows);
  std::cout << "wrote " << csvPath.string() << " and " << jsonPath.string() << " (" << rows.size()
            << " rows, " << todo.size() << " run now)" << std::endl;
}

/// The four forms: collect, emit, one row, or the whole sweep here.
void RunSweepCommand(const SweepOptions& o)
{
  if (!o.Collect.empty())
  {
    lumen::cli::sweep::CollectSweep(o.Collect);
    return;
  }
  if (o.Config.empty())
  {
    throw lumen::ParameterError("--config is required (or --collect DIR)");
  }
  if (o.Output.empty())
  {
    throw lumen::ParameterError("--out is required");
  }
  if (!o.Emit.empty())
  {
    lumen::cli::sweep::EmitSweep(o.Config, o.Emit, o.Output);
  }
  else if (o.HasRow)
  {
    lumen::cli::sweep::RunSweepRow(o.Config, o.Row, o.Output);
  }
  else
  {
    RunSweep(o);
  }
}

} // namespace

lumen::cli::Command lumen::cli::AddSweepCommand(CLI::App& parent)
{
  auto options = std::make_shared<SweepOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand("sweep",
    "Run a grid or list of segmentation parameter sets over volumes on all cores; writes "
    "sweep.csv and sweep.json (Dice etc. when a truth mask is given); resumes where it stopped. "
    "Past one machine: --emit writes a job file with one task per row (--row K), --collect "
    "merges the rows into the same sweep.csv and sweep.json");
  CLI::Option* config = app->add_option("--config", options->Config,
    "Sweep JSON: {\"volumes\": [{\"name\", \"volume\", \"seeds\", \"truth\"}], \"base\": "
    "{...}, \"grid\": {\"propagation\": [...], ...}, \"list\": [{...}]}");
  CLI::Option* out = app->add_option("--out", options->Output,
    "Folder for sweep.csv and sweep.json (with --emit: the job file; with --row: rows/)");
  CLI::Option* threads =
    app->add_option("--threads", options->Threads, "Parallel jobs (default: all cores)");
  CLI::Option* emit = app->add_option("--emit", options->Emit,
    "Write the grid as a job file instead of running it: slurm (DIR/sweep.slurm, a job array: "
    "sbatch DIR/sweep.slurm) or parallel (DIR/sweep.parallel, one command per row: parallel "
    "--jobs N < DIR/sweep.parallel)");
  CLI::Option* row = app->add_option("--row", options->Row,
    "Run only row K (0-based, the grid's order) into DIR/rows/row-000K.json; a row already done "
    "is kept, a failed row runs again and exits 1");
  CLI::Option* collect = app->add_option("--collect", options->Collect,
    "Merge DIR/rows/ into DIR/sweep.csv and DIR/sweep.json as a local sweep writes them; a "
    "missing row is an error (exit 1, nothing written), a failed row a warning");
  emit->excludes(row)->excludes(collect)->excludes(threads);
  row->excludes(collect)->excludes(threads);
  collect->excludes(config)->excludes(out)->excludes(threads);
  SetExample(app,
    "lumen sweep --config sweep.json --out sweep-results\n"
    "  lumen sweep --config sweep.json --emit slurm --out sweep-results && sbatch "
    "sweep-results/sweep.slurm\n"
    "  lumen sweep --collect sweep-results");
  command.App = app;
  command.Run = [options, row]
  {
    options->HasRow = row->count() > 0;
    RunSweepCommand(*options);
  };
  return command;
}
