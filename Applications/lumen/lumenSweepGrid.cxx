#include "lumenSweepGrid.h"

#include "lumenError.h"
#include "lumenOutput.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>

#include <chrono>
#include <sstream>

namespace lumen
{
namespace cli
{
namespace sweep
{
namespace
{
namespace fs = std::filesystem;
using segmentation::SegmentationParameters;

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

/// The config's "volumes" list, paths resolved against the config's folder; every file read
/// is added to `inputs`.
std::vector<SweepVolume> ReadVolumes(
  const Json& config, const fs::path& configPath, std::vector<fs::path>& inputs)
{
  const std::string context = configPath.string();
  const fs::path base = configPath.has_parent_path() ? configPath.parent_path() : fs::path(".");
  auto resolve = [&](const std::string& p)
  { return fs::path(p).is_absolute() ? fs::path(p) : base / p; };
  if (!config.contains("volumes") || !config["volumes"].is_array() || config["volumes"].empty())
  {
    throw ParameterError(context +
      ": key 'volumes': give a non-empty list of "
      "{\"name\", \"volume\", \"seeds\", [\"truth\"]}");
  }
  std::vector<SweepVolume> volumes;
  for (size_t i = 0; i < config["volumes"].size(); ++i)
  {
    const Json& v = config["volumes"][i];
    const std::string where = context + ": volumes[" + std::to_string(i) + "]";
    CheckKnownKeys(v, { "name", "volume", "truth", "seeds" }, where);
    SweepVolume volume;
    std::string path, truth;
    ReadIfPresent(v, "volume", path, where);
    ReadIfPresent(v, "truth", truth, where);
    if (path.empty())
    {
      ThrowKeyError(where, "volume", "is missing");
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
      ThrowKeyError(where, "seeds", "is missing (a seeds.json file or a list of seeds)");
    }
    if (v["seeds"].is_string())
    {
      const fs::path seeds = resolve(v["seeds"].get<std::string>());
      volume.Seeds = SegmentationParameters::SeedsFromJson(ReadJsonFile(seeds), seeds.string());
    }
    else
    {
      volume.Seeds = SegmentationParameters::SeedsFromJson(Json{ { "seeds", v["seeds"] } }, where);
    }
    volumes.push_back(std::move(volume));
  }
  return volumes;
}

/// Parameter sets: base, then each grid combination and/or list entry overriding it.
std::vector<Json> ExpandParameterSets(const Json& config, const std::string& context)
{
  const Json baseParameters = config.value("base", Json::object());
  SegmentationParameters::FromJson(baseParameters, context + ": base");
  std::vector<Json> sets;
  if (config.contains("grid"))
  {
    const Json& grid = config["grid"];
    if (!grid.is_object())
    {
      ThrowKeyError(context, "grid", "must map parameter names to lists of values");
    }
    std::vector<Json> partial{ baseParameters };
    for (const auto& [key, values] : grid.items())
    {
      if (!values.is_array() || values.empty())
      {
        ThrowKeyError(context + ": grid", key.c_str(), "must be a non-empty list");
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
      ThrowKeyError(context, "list", "must be a list of parameter objects");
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
  return sets;
}

} // namespace

SweepGrid ReadSweepGrid(const fs::path& configPath)
{
  const Json config = ReadJsonFile(configPath);
  const std::string context = configPath.string();
  CheckKnownKeys(config, { "volumes", "base", "grid", "list" }, context);
  SweepGrid grid;
  grid.Inputs.push_back(configPath);
  grid.Volumes = ReadVolumes(config, configPath, grid.Inputs);
  const std::vector<Json> sets = ExpandParameterSets(config, context);
  for (size_t s = 0; s < sets.size(); ++s)
  {
    // Validate every set before any work, naming the set.
    const auto parsed = SegmentationParameters::FromJson(
      sets[s], context + ": parameter set " + std::to_string(s + 1));
    for (size_t v = 0; v < grid.Volumes.size(); ++v)
    {
      SegmentationParameters p = parsed;
      if (p.Seeds.empty())
      {
        p.Seeds = grid.Volumes[v].Seeds;
      }
      SegmentationParameters check = p;
      check.Validate();
      SweepJob job;
      job.Volume = v;
      job.Parameters = p.ToJson();
      job.Key = grid.Volumes[v].Name + " " + job.Parameters.dump();
      grid.Jobs.push_back(job);
    }
  }
  return grid;
}

void ReadVolumeImages(SweepGrid& grid, const std::vector<SweepJob>& jobs)
{
  for (const SweepJob& job : jobs)
  {
    SweepVolume& v = grid.Volumes[job.Volume];
    if (!v.Image)
    {
      v.Image = io::ReadVolume(v.Volume);
      if (!v.Truth.empty())
      {
        v.TruthImage = io::ReadVolume(v.Truth);
      }
    }
  }
}

Json RunSweepJob(const SweepJob& job, const SweepVolume& volume)
{
  Json row = { { "key", job.Key }, { "volume", volume.Name }, { "parameters", job.Parameters } };
  const auto start = std::chrono::steady_clock::now();
  try
  {
    const auto p = SegmentationParameters::FromJson(job.Parameters, job.Key);
    segmentation::RunOptions run;
    run.Threads = 1;
    const auto result = segmentation::Segment(volume.Image, p, {}, run);
    row["volume_ml"] = result.Statistics.VolumeMl;
    row["iterations_run"] = result.Statistics.Iterations;
    row["converged"] = result.Statistics.Converged;
    if (volume.TruthImage)
    {
      row["metrics"] = segmentation::CompareMasks(result.Mask, volume.TruthImage).ToJson();
    }
  }
  catch (const std::exception& e)
  {
    row["error"] = e.what();
  }
  row["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

std::string SweepCsv(const Json& rows)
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

void WriteSweepFiles(const fs::path& folder, const Json& rows)
{
  WriteJsonFile(folder / "sweep.json", Json{ { "rows", rows } });
  WriteTextFile(folder / "sweep.csv", SweepCsv(rows));
}

} // namespace sweep
} // namespace cli
} // namespace lumen
