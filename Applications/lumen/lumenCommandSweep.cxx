// lumen sweep --config sweep.json --out DIR: a grid (or list) of segmentation parameter sets over
// one or more volumes, run on all cores (one job per thread, ITK single-threaded inside each),
// written to DIR/sweep.csv and DIR/sweep.json after every row; rows already in DIR/sweep.json
// (same volume and parameters) are skipped, so an interrupted sweep resumes.
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenOutput.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace
{
namespace fs = std::filesystem;
using lumen::Json;
using lumen::segmentation::SegmentationParameters;

struct SweepOptions
{
  std::string Config;
  std::string Output;
  int Threads = 0;
};

struct SweepVolume
{
  std::string Name;
  fs::path Volume;
  fs::path Truth;
  std::vector<lumen::segmentation::Seed> Seeds;
  vtkSmartPointer<vtkImageData> Image;
  vtkSmartPointer<vtkImageData> TruthImage;
};

struct Job
{
  size_t Volume = 0;
  Json Parameters;
  std::string Key;
};

const char* const MetricKeys[] = { "dice", "jaccard", "volume_difference_percent",
  "mean_surface_distance_mm", "hausdorff95_mm" };

std::string CsvField(const Json& value)
{
  if (value.is_null())
  {
    return "";
  }
  if (value.is_string())
  {
    std::string s = value.get<std::string>();
    std::string quoted = "\"";
    for (char c : s)
    {
      quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    }
    return quoted + "\"";
  }
  return value.dump();
}

std::string ToCsv(const Json& rows)
{
  std::vector<std::string> parameterKeys;
  const Json defaults = SegmentationParameters().ToJson();
  for (const auto& [key, value] : defaults.items())
  {
    if (key != "seeds" && key != "roi")
    {
      parameterKeys.push_back(key);
    }
  }
  std::ostringstream s;
  s << "volume";
  for (const std::string& key : parameterKeys)
  {
    s << "," << key;
  }
  for (const char* key : MetricKeys)
  {
    s << "," << key;
  }
  s << ",volume_ml,iterations_run,converged,seconds,error\n";
  for (const Json& row : rows)
  {
    s << CsvField(row["volume"]);
    for (const std::string& key : parameterKeys)
    {
      s << "," << CsvField(row["parameters"].value(key, Json()));
    }
    for (const char* key : MetricKeys)
    {
      s << "," << CsvField(row.contains("metrics") ? row["metrics"].value(key, Json()) : Json());
    }
    for (const char* key : { "volume_ml", "iterations_run", "converged", "seconds", "error" })
    {
      s << "," << CsvField(row.value(key, Json()));
    }
    s << "\n";
  }
  return s.str();
}

void RunSweep(const SweepOptions& o)
{
  const fs::path configPath = o.Config;
  const Json config = lumen::ReadJsonFile(configPath);
  const std::string context = configPath.string();
  lumen::CheckKnownKeys(config, { "volumes", "base", "grid", "list" }, context);
  const fs::path base = configPath.has_parent_path() ? configPath.parent_path() : fs::path(".");
  auto resolve = [&](const std::string& p)
  { return fs::path(p).is_absolute() ? fs::path(p) : base / p; };

  if (!config.contains("volumes") || !config["volumes"].is_array() || config["volumes"].empty())
  {
    throw lumen::ParameterError(context +
      ": key 'volumes': give a non-empty list of "
      "{\"name\", \"volume\", \"seeds\", [\"truth\"]}");
  }
  std::vector<SweepVolume> volumes;
  std::vector<fs::path> inputs{ configPath };
  for (size_t i = 0; i < config["volumes"].size(); ++i)
  {
    const Json& v = config["volumes"][i];
    const std::string where = context + ": volumes[" + std::to_string(i) + "]";
    lumen::CheckKnownKeys(v, { "name", "volume", "truth", "seeds" }, where);
    SweepVolume volume;
    std::string path, truth;
    lumen::ReadIfPresent(v, "volume", path, where);
    lumen::ReadIfPresent(v, "truth", truth, where);
    if (path.empty())
    {
      lumen::ThrowKeyError(where, "volume", "is missing");
    }
    volume.Volume = resolve(path);
    volume.Name = v.value("name", volume.Volume.filename().string());
    if (!truth.empty())
    {
      volume.Truth = resolve(truth);
      inputs.push_back(volume.Truth);
    }
    inputs.push_back(volume.Volume);
    if (!v.contains("seeds"))
    {
      lumen::ThrowKeyError(where, "seeds", "is missing (a seeds.json file or a list of seeds)");
    }
    if (v["seeds"].is_string())
    {
      const fs::path seeds = resolve(v["seeds"].get<std::string>());
      volume.Seeds =
        SegmentationParameters::SeedsFromJson(lumen::ReadJsonFile(seeds), seeds.string());
    }
    else
    {
      volume.Seeds = SegmentationParameters::SeedsFromJson(Json{ { "seeds", v["seeds"] } }, where);
    }
    volumes.push_back(std::move(volume));
  }

  // Parameter sets: base, then each grid combination and/or list entry overriding it.
  const Json baseParameters = config.value("base", Json::object());
  SegmentationParameters::FromJson(baseParameters, context + ": base");
  std::vector<Json> sets;
  if (config.contains("grid"))
  {
    const Json& grid = config["grid"];
    if (!grid.is_object())
    {
      lumen::ThrowKeyError(context, "grid", "must map parameter names to lists of values");
    }
    std::vector<Json> partial{ baseParameters };
    for (const auto& [key, values] : grid.items())
    {
      if (!values.is_array() || values.empty())
      {
        lumen::ThrowKeyError(context + ": grid", key.c_str(), "must be a non-empty list");
      }
      std::vector<Json> next;
      for (const Json& p : partial)
      {
        for (const Json& value : values)
        {
          Json q = p;
          q[key] = value;
          next.push_back(q);
        }
      }
      partial = next;
    }
    sets.insert(sets.end(), partial.begin(), partial.end());
  }
  if (config.contains("list"))
  {
    if (!config["list"].is_array())
    {
      lumen::ThrowKeyError(context, "list", "must be a list of parameter objects");
    }
    for (const Json& entry : config["list"])
    {
      Json q = baseParameters;
      q.update(entry);
      sets.push_back(q);
    }
  }
  if (sets.empty())
  {
    sets.push_back(baseParameters);
  }
  std::vector<Job> jobs;
  for (size_t s = 0; s < sets.size(); ++s)
  {
    // Validate every set before any work, naming the set.
    const auto parsed = SegmentationParameters::FromJson(
      sets[s], context + ": parameter set " + std::to_string(s + 1));
    for (size_t v = 0; v < volumes.size(); ++v)
    {
      SegmentationParameters p = parsed;
      if (p.Seeds.empty())
      {
        p.Seeds = volumes[v].Seeds;
      }
      SegmentationParameters check = p;
      check.Validate();
      Job job;
      job.Volume = v;
      job.Parameters = p.ToJson();
      job.Key = volumes[v].Name + " " + job.Parameters.dump();
      jobs.push_back(job);
    }
  }

  const fs::path out = o.Output;
  const fs::path jsonPath = out / "sweep.json";
  const fs::path csvPath = out / "sweep.csv";
  lumen::CheckOutputNotInput(jsonPath, inputs, "--out");
  lumen::CheckOutputNotInput(csvPath, inputs, "--out");
  Json rows = Json::array();
  std::set<std::string> done;
  if (fs::exists(jsonPath))
  {
    const Json previous = lumen::ReadJsonFile(jsonPath);
    if (!previous.is_object() || !previous.contains("rows") || !previous["rows"].is_array())
    {
      throw lumen::Error(jsonPath.string() + ": not a sweep result (no \"rows\" list)");
    }
    rows = previous["rows"];
    for (const Json& row : rows)
    {
      done.insert(row.value("key", std::string()));
    }
  }
  std::vector<Job> todo;
  for (const Job& job : jobs)
  {
    if (!done.count(job.Key))
    {
      todo.push_back(job);
    }
  }
  lumen::log::Info("sweep: " + std::to_string(jobs.size()) + " rows, " +
    std::to_string(jobs.size() - todo.size()) + " already done");
  for (const Job& job : todo)
  {
    SweepVolume& v = volumes[job.Volume];
    if (!v.Image)
    {
      v.Image = lumen::io::ReadVolume(v.Volume);
      if (!v.Truth.empty())
      {
        v.TruthImage = lumen::io::ReadVolume(v.Truth);
      }
    }
  }
  fs::create_directories(out);
  std::mutex mutex;
  auto save = [&]
  {
    lumen::WriteJsonFile(jsonPath, Json{ { "rows", rows } });
    lumen::WriteTextFile(csvPath, ToCsv(rows));
  };
  std::atomic<size_t> next{ 0 };
  std::atomic<size_t> finished{ 0 };
  lumen::cli::ProgressPrinter printer("sweep");
  lumen::Progress progress = printer.GetProgress();
  auto work = [&]
  {
    for (size_t i = next++; i < todo.size(); i = next++)
    {
      const Job& job = todo[i];
      const SweepVolume& v = volumes[job.Volume];
      Json row = { { "key", job.Key }, { "volume", v.Name }, { "parameters", job.Parameters } };
      const auto start = std::chrono::steady_clock::now();
      try
      {
        const auto p = SegmentationParameters::FromJson(job.Parameters, job.Key);
        lumen::segmentation::RunOptions run;
        run.Threads = 1;
        const auto result = lumen::segmentation::Segment(v.Image, p, {}, run);
        row["volume_ml"] = result.Statistics.VolumeMl;
        row["iterations_run"] = result.Statistics.Iterations;
        row["converged"] = result.Statistics.Converged;
        if (v.TruthImage)
        {
          row["metrics"] = lumen::segmentation::CompareMasks(result.Mask, v.TruthImage).ToJson();
        }
      }
      catch (const std::exception& e)
      {
        row["error"] = e.what();
      }
      row["seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::lock_guard<std::mutex> lock(mutex);
      rows.push_back(row);
      save();
      try
      {
        progress.Report(static_cast<double>(++finished) / todo.size());
      }
      catch (const lumen::CancelledError&)
      {
      }
    }
  };
  const unsigned int threads = o.Threads > 0 ? static_cast<unsigned int>(o.Threads)
                                             : std::max(1u, std::thread::hardware_concurrency());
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
  save();
  std::cout << "wrote " << csvPath.string() << " and " << jsonPath.string() << " (" << rows.size()
            << " rows, " << todo.size() << " run now)" << std::endl;
}

} // namespace

lumen::cli::Command lumen::cli::AddSweepCommand(CLI::App& parent)
{
  auto options = std::make_shared<SweepOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand("sweep",
    "Run a grid or list of segmentation parameter sets over volumes on all cores; writes "
    "sweep.csv and sweep.json (Dice etc. when a truth mask is given); resumes where it stopped");
  app
    ->add_option("--config", options->Config,
      "Sweep JSON: {\"volumes\": [{\"name\", \"volume\", \"seeds\", \"truth\"}], \"base\": "
      "{...}, \"grid\": {\"propagation\": [...], ...}, \"list\": [{...}]}")
    ->required();
  app->add_option("--out", options->Output, "Folder for sweep.csv and sweep.json")->required();
  app->add_option("--threads", options->Threads, "Parallel jobs (default: all cores)");
  SetExample(app, "lumen sweep --config sweep.json --out sweep-results");
  command.App = app;
  command.Run = [options] { RunSweep(*options); };
  return command;
}
