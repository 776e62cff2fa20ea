#include "lumenSweepCluster.h"

#include "lumenError.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenOutput.h"
#include "lumenSweep.h"

#include <algorithm>
#include <cctype>
#include <iostream>
#include <map>
#include <sstream>

namespace lumen
{
namespace sweep
{
namespace
{
namespace fs = std::filesystem;

/// Slurm's default MaxArraySize is 1001: larger arrays need the cluster's limit raised.
constexpr size_t SlurmDefaultArrayLimit = 1001;

std::string ShellQuote(const std::string& text)
{
  std::string quoted = "'";
  for (char c : text)
  {
    quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return quoted + "'";
}

/// The path the emitted tasks run, so they use this very build.
fs::path RunningBinary()
{
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
  {
    throw Error("emit: cannot find the running lumen binary (/proc/self/exe): " + ec.message());
  }
  return exe;
}

fs::path AbsolutePath(const fs::path& path)
{
  return fs::weakly_canonical(fs::absolute(path));
}

/// row-0007.json: at least four digits, more when the grid has more rows, so names sort.
std::string RowFileName(size_t index, size_t count)
{
  const size_t width = std::max<size_t>(4, std::to_string(count > 0 ? count - 1 : 0).size());
  std::string digits = std::to_string(index);
  digits.insert(0, width > digits.size() ? width - digits.size() : 0, '0');
  return "row-" + digits + ".json";
}

/// The index in a row file's name (row-0007.json: 7), or -1 for any other name.
long long RowIndexFromName(const std::string& name)
{
  const std::string prefix = "row-", suffix = ".json";
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
    name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
  {
    return -1;
  }
  const std::string digits =
    name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 18 ||
    !std::all_of(
      digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c) != 0; }))
  {
    return -1;
  }
  return std::stoll(digits);
}

/// "DIR/rows/row-0000.json .. row-0003.json": the files a grid of `rows` rows writes.
std::string RowFilesText(const fs::path& out, size_t rows)
{
  return (out / "rows" / RowFileName(0, rows)).string() +
    (rows > 1 ? " .. " + RowFileName(rows - 1, rows) : std::string());
}

/// "1, 3-5, 9": sorted indices with runs shortened.
std::string IndexList(const std::vector<size_t>& indices)
{
  std::ostringstream s;
  for (size_t i = 0; i < indices.size();)
  {
    size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1)
    {
      ++j;
    }
    s << (i > 0 ? ", " : "") << indices[i];
    if (j > i)
    {
      s << "-" << indices[j];
    }
    i = j + 1;
  }
  return s.str();
}

/// The command that runs one row; `row` is a number or a shell expression.
std::string RowCommand(
  const fs::path& exe, const fs::path& config, const std::string& row, const fs::path& out)
{
  return ShellQuote(exe.string()) + " sweep --config " + ShellQuote(config.string()) + " --row " +
    row + " --out " + ShellQuote(out.string());
}

std::string SlurmScript(
  const fs::path& exe, const fs::path& config, const fs::path& out, size_t rows)
{
  std::ostringstream s;
  s << "#!/bin/sh\n"
    << "# Lumen parameter sweep as a Slurm job array: " << rows << " tasks, task K runs row K of\n"
    << "# " << config.string() << " into " << RowFilesText(out, rows) << ".\n"
    << "# Submit:  sbatch " << ShellQuote((out / "sweep.slurm").string()) << "\n"
    << "# Then:    lumen sweep --collect " << ShellQuote(out.string()) << "\n"
    << "# Resubmitting is safe: a row already done is kept. Each task's log is Slurm's\n"
    << "# slurm-<job>_<task>.out in the folder sbatch was run from.\n"
    << "#SBATCH --job-name=lumen-sweep\n"
    << "#SBATCH --array=0-" << rows - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "exec " << RowCommand(exe, config, "\"$SLURM_ARRAY_TASK_ID\"", out) << "\n";
  return s.str();
}

std::string ParallelFile(
  const fs::path& exe, const fs::path& config, const fs::path& out, size_t rows)
{
  std::ostringstream s;
  s << "# Lumen parameter sweep for GNU parallel: " << rows << " commands, line K runs row K of\n"
    << "# " << config.string() << " into " << RowFilesText(out, rows) << ".\n"
    << "# Run:   parallel --jobs N < " << ShellQuote((out / "sweep.parallel").string()) << "\n"
    << "#        (on several hosts sharing this folder add --sshloginfile FILE)\n"
    << "# Then:  lumen sweep --collect " << ShellQuote(out.string()) << "\n";
  for (size_t k = 0; k < rows; ++k)
  {
    s << RowCommand(exe, config, std::to_string(k), out) << "\n";
  }
  return s.str();
}

/// A row file's contents, checked: {"index", "rows", "config", "row": {...}}.
Json ReadRowFile(const fs::path& path, size_t index)
{
  const Json file = ReadJsonFile(path);
  if (!file.is_object() || !file.contains("row") || !file["row"].is_object() ||
    !file.contains("rows") || !file["rows"].is_number_unsigned() || !file.contains("index") ||
    !file["index"].is_number_unsigned())
  {
    throw Error(path.string() + ": not a sweep row (written by lumen sweep --row)");
  }
  if (file["index"].get<size_t>() != index)
  {
    throw Error(path.string() + ": holds row " + file["index"].dump() + ", not " +
      std::to_string(index) + " as its name says");
  }
  return file;
}

/// The row files under `rows` by index; a folder without any is a ParameterError naming it.
std::map<size_t, fs::path> ListRowFiles(const fs::path& folder)
{
  const fs::path rows = folder / "rows";
  std::map<size_t, fs::path> files;
  std::error_code ec;
  if (fs::is_directory(rows, ec))
  {
    for (const auto& entry : fs::directory_iterator(rows))
    {
      const long long index = RowIndexFromName(entry.path().filename().string());
      if (index >= 0 && entry.is_regular_file())
      {
        const auto [it, added] = files.emplace(static_cast<size_t>(index), entry.path());
        if (!added)
        {
          throw Error(entry.path().string() + ": a second file for row " + std::to_string(index) +
            " (also " + it->second.string() + ")");
        }
      }
    }
  }
  if (files.empty())
  {
    throw ParameterError("collect",
      folder.string() + ": no rows in " + rows.string() +
        " (written by lumen sweep --row K --out " + folder.string() + ")");
  }
  return files;
}

} // namespace

std::vector<std::string> SchedulerNames()
{
  return { "slurm", "parallel" };
}

std::string EmitSweep(const fs::path& config, const std::string& scheduler, const fs::path& out)
{
  const std::vector<std::string> names = SchedulerNames();
  if (std::find(names.begin(), names.end(), scheduler) == names.end())
  {
    throw ParameterError(
      "emit", "unknown scheduler '" + Excerpt(scheduler) + "' (use slurm or parallel)");
  }
  const fs::path configPath = AbsolutePath(config);
  const SweepGrid grid = ReadSweepGrid(configPath);
  for (const fs::path& input : grid.Inputs)
  {
    // Fail here rather than in every task on the cluster.
    if (!fs::is_regular_file(input))
    {
      throw Error(input.string() + ": no such file (the sweep's rows read it)");
    }
  }
  const fs::path folder = AbsolutePath(out);
  const fs::path file = folder / ("sweep." + scheduler);
  CheckOutputNotInput(file, grid.Inputs, "out");
  const fs::path exe = RunningBinary();
  const size_t rows = grid.Jobs.size();
  if (scheduler == "slurm" && rows > SlurmDefaultArrayLimit)
  {
    log::Warning("slurm: " + std::to_string(rows) +
      " array tasks; Slurm's default MaxArraySize allows " +
      std::to_string(SlurmDefaultArrayLimit));
  }
  WriteTextFile(file,
    scheduler == "slurm" ? SlurmScript(exe, configPath, folder, rows)
                         : ParallelFile(exe, configPath, folder, rows));
  return "wrote " + file.string() + " (" + std::to_string(rows) + " rows); submit with " +
    (scheduler == "slurm" ? "sbatch " : "parallel --jobs N < ") + file.string() +
    ", then run lumen sweep --collect " + folder.string();
}

std::string RunSweepRow(const fs::path& config, long long row, const fs::path& out)
{
  const fs::path configPath = AbsolutePath(config);
  SweepGrid grid = ReadSweepGrid(configPath);
  const size_t rows = grid.Jobs.size();
  if (row < 0 || static_cast<size_t>(row) >= rows)
  {
    throw ParameterError("row",
      std::to_string(row) + " is out of range, " + configPath.string() + " has " +
        std::to_string(rows) + " rows (0 to " + std::to_string(rows - 1) + ")");
  }
  const size_t index = static_cast<size_t>(row);
  const SweepJob& job = grid.Jobs[index];
  const fs::path path = out / "rows" / RowFileName(index, rows);
  CheckOutputNotInput(path, grid.Inputs, "out");
  if (fs::exists(path))
  {
    const Json previous = ReadRowFile(path, index);
    if (previous["row"].value("key", std::string()) == job.Key &&
      !previous["row"].contains("error"))
    {
      return "row " + std::to_string(index) + " already done: " + path.string();
    }
  }
  ReadVolumeImages(grid, { job });
  const Json result = RunSweepJob(job, grid.Volumes[job.Volume]);
  WriteJsonFile(path,
    Json{
      { "index", index }, { "rows", rows }, { "config", configPath.string() }, { "row", result } });
  if (result.contains("error"))
  {
    // The row is written (the collected sweep shows the error); the scheduler sees a failure.
    throw Error(path.string() + ": row " + std::to_string(index) +
      " failed: " + result["error"].get<std::string>());
  }
  return "wrote " + path.string();
}

std::string CollectSweep(const fs::path& folder)
{
  const std::map<size_t, fs::path> files = ListRowFiles(folder);
  std::vector<Json> loaded;
  for (const auto& [index, path] : files)
  {
    loaded.push_back(ReadRowFile(path, index));
  }
  // Every row file must come from the same grid: the first one's size and config.
  const size_t rows = loaded.front()["rows"].get<size_t>();
  const Json config = loaded.front().value("config", Json());
  std::vector<fs::path> inputs;
  size_t i = 0;
  for (const auto& [index, path] : files)
  {
    const Json& file = loaded[i++];
    if (file["rows"].get<size_t>() != rows || file.value("config", Json()) != config ||
      index >= rows)
    {
      throw Error(path.string() + ": from another sweep than " + files.begin()->second.string() +
        " (grid of " + file["rows"].dump() + " rows of " + file.value("config", Json()).dump() +
        ", not " + std::to_string(rows) + " of " + config.dump() + ")");
    }
    inputs.push_back(path);
  }
  std::vector<size_t> missing, failed;
  Json collected = Json::array();
  for (size_t k = 0, f = 0; k < rows; ++k)
  {
    if (!files.count(k))
    {
      missing.push_back(k);
      continue;
    }
    const Json& row = loaded[f++]["row"];
    if (row.contains("error"))
    {
      failed.push_back(k);
    }
    collected.push_back(row);
  }
  if (!missing.empty())
  {
    throw Error(folder.string() + ": " + std::to_string(missing.size()) + " of " +
      std::to_string(rows) + " rows missing: " + IndexList(missing) +
      " (run them with lumen sweep --row K, or resubmit)");
  }
  if (!failed.empty())
  {
    log::Warning(folder.string() + ": " + (failed.size() > 1 ? "rows " : "row ") +
      IndexList(failed) + " failed; the errors are in sweep.csv and sweep.json");
  }
  OutputTransaction output(folder, inputs);
  WriteJsonFile(output.Stage("sweep.json"), Json{ { "rows", collected } });
  WriteTextFile(output.Stage("sweep.csv"), SweepCsv(collected));
  output.Commit();
  return "wrote " + output.Destination("sweep.csv").string() + " and " +
    output.Destination("sweep.json").string() + " (" + std::to_string(rows) + " rows, " +
    std::to_string(failed.size()) + " failed)";
}

} // namespace sweep
} // namespace lumen
