// lumen sweep --config sweep.json --out DIR: a grid (or list) of segmentation parameter sets over
// one or more volumes, run on all cores (one job per thread, ITK single-threaded inside each),
// written to DIR/sweep.csv and DIR/sweep.json (in the grid's order) after every row; rows already
// in DIR/sweep.json (same volume and parameters) are skipped, so an interrupted sweep resumes.
// --emit, --row and --collect run the same grid past one machine (lumenSweepCluster.h).
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenOutput.h"
#include "lumenSweep.h"
#include "lumenSweepCluster.h"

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

/// The whole sweep here, on all cores.
void RunSweep(const SweepOptions& o)
{
  lumen::cli::ProgressPrinter printer("sweep");
  const lumen::sweep::SweepRunSummary summary =
    lumen::sweep::RunSweep(o.Config, o.Output, o.Threads, printer.GetProgress());
  printer.Finish();
  std::cout << "wrote " << summary.Csv.string() << " and " << summary.Json.string() << " ("
            << summary.Rows << " rows, " << summary.Ran << " run now)" << std::endl;
}

/// The four forms: collect, emit, one row, or the whole sweep here.
void RunSweepCommand(const SweepOptions& o)
{
  if (!o.Collect.empty())
  {
    std::cout << lumen::sweep::CollectSweep(o.Collect) << std::endl;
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
    std::cout << lumen::sweep::EmitSweep(o.Config, o.Emit, o.Output) << std::endl;
  }
  else if (o.HasRow)
  {
    std::cout << lumen::sweep::RunSweepRow(o.Config, o.Row, o.Output) << std::endl;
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
  for (const auto& [key, option] : { std::make_pair("out", out), std::make_pair("emit", emit),
         std::make_pair("row", row), std::make_pair("collect", collect) })
  {
    RecordFlag(app, key, option);
  }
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
