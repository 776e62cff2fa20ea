// `lumen sweep` past one machine: --emit writes a Slurm job array and a GNU parallel command
// file, each task runs one row with --row K, and --collect merges the rows into the same
// sweep.csv and sweep.json as a local sweep of the grid; missing and failed rows are reported
// by their index, and bad combinations of options are one-line errors.
#include "lumenTestSupport.h"

#include <nlohmann/json.hpp>

#include <algorithm>

using lumen::test::CountFiles;
using lumen::test::ReadFileText;
using lumen::test::RunLumen;

namespace
{
namespace fs = std::filesystem;

/// The small phantom in `scratch`/phantom and a sweep config beside it: a 2 x 2 grid
/// (curvature x iterations, coarse resampling so a row takes a fraction of a second), plus the
/// list entries given.
fs::path WriteSweepConfig(
  const lumen::test::ScratchFolder& scratch, const nlohmann::json& list = nlohmann::json::array())
{
  const auto r =
    RunLumen({ "-q", "phantom", "--out", (scratch / "phantom").string(), "--size", "small" });
  EXPECT_EQ(r.ExitCode, 0) << r.Err;
  nlohmann::json config = {
    { "volumes",
      { { { "name", "small" }, { "volume", "phantom/volume.nrrd" },
        { "truth", "phantom/truth-mask.nrrd" }, { "seeds", "phantom/seeds.json" } } } },
    { "base", { { "mode", "threshold" }, { "preset", "itksnap-region" }, { "resample_mm", 2.0 } } },
    { "grid", { { "curvature", { 0.2, 0.5 } }, { "iterations", { 40, 80 } } } }
  };
  if (!list.empty())
  {
    config["list"] = list;
  }
  const fs::path path = scratch / "sweep.json";
  std::ofstream(path) << config.dump(2);
  return path;
}

std::vector<std::string> Lines(const std::string& text)
{
  std::vector<std::string> lines;
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);)
  {
    lines.push_back(line);
  }
  return lines;
}

/// The lines that are commands, not comments.
std::vector<std::string> CommandLines(const std::string& text)
{
  std::vector<std::string> commands;
  for (const std::string& line : Lines(text))
  {
    if (!line.empty() && line[0] != '#')
    {
      commands.push_back(line);
    }
  }
  return commands;
}

/// Exit status of a shell command line.
int Shell(const std::string& command)
{
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::string Quote(const fs::path& path)
{
  return "'" + path.string() + "'";
}

/// sweep.json without its one timing field (each row's wall time).
nlohmann::json WithoutSeconds(nlohmann::json sweep)
{
  for (auto& row : sweep["rows"])
  {
    EXPECT_TRUE(row.contains("seconds")) << row.dump();
    row.erase("seconds");
  }
  return sweep;
}

/// sweep.json's text without the lines of the timing field.
std::string TextWithoutSeconds(const std::string& text)
{
  std::string kept;
  for (const std::string& line : Lines(text))
  {
    if (line.find("\"seconds\":") == std::string::npos)
    {
      kept += line + "\n";
    }
  }
  return kept;
}

/// sweep.csv with the "seconds" column removed.
std::string CsvWithoutSeconds(const std::string& text)
{
  const std::vector<std::string> lines = Lines(text);
  EXPECT_FALSE(lines.empty());
  auto split = [](const std::string& line)
  {
    // No field of these rows holds a comma of its own (threshold_bands is []).
    std::vector<std::string> fields(1);
    for (char c : line)
    {
      if (c == ',')
      {
        fields.emplace_back();
      }
      else
      {
        fields.back() += c;
      }
    }
    return fields;
  };
  const auto header = split(lines.empty() ? std::string() : lines[0]);
  const auto column = std::find(header.begin(), header.end(), "seconds") - header.begin();
  EXPECT_LT(static_cast<size_t>(column), header.size()) << lines[0];
  std::string kept;
  for (const std::string& line : lines)
  {
    auto fields = split(line);
    EXPECT_EQ(fields.size(), header.size()) << line;
    if (static_cast<size_t>(column) < fields.size())
    {
      fields.erase(fields.begin() + column);
    }
    for (size_t i = 0; i < fields.size(); ++i)
    {
      kept += (i ? "," : "") + fields[i];
    }
    kept += "\n";
  }
  return kept;
}

/// Runs every command line of a GNU parallel file: with `parallel` when it is installed,
/// otherwise one by one with /bin/sh -c (and says so).
int RunParallelFile(const fs::path& file, const fs::path& log)
{
  if (Shell("command -v parallel >/dev/null 2>&1") == 0)
  {
    return Shell("parallel --will-cite --jobs 2 < " + Quote(file) + " > " + Quote(log) + " 2>&1");
  }
  std::cout << "GNU parallel is not installed (CMake/install-dependencies.sh installs it): "
               "running each line of "
            << file.string() << " with /bin/sh -c" << std::endl;
  int failures = 0;
  for (const std::string& command : CommandLines(ReadFileText(file)))
  {
    std::string quoted = "'";
    for (char c : command)
    {
      quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    failures += Shell("/bin/sh -c " + quoted + "' >> " + Quote(log) + " 2>&1") != 0;
  }
  return failures;
}
} // namespace

TEST(CliSweep, HelpShowsEmitRowAndCollect)
{
  const auto r = RunLumen({ "sweep", "--help" });
  EXPECT_EQ(r.ExitCode, 0);
  for (const char* option : { "--emit", "--row", "--collect", "sbatch", "parallel --jobs" })
  {
    EXPECT_NE(r.Out.find(option), std::string::npos) << option << " in " << r.Out;
  }
}

TEST(CliSweep, EmittedParallelRowsCollectToTheLocalSweep)
{
  lumen::test::ScratchFolder scratch;
  const fs::path config = WriteSweepConfig(scratch);
  const fs::path cluster = scratch / "cluster";
  for (const char* scheduler : { "parallel", "slurm" })
  {
    const auto r = RunLumen({ "-q", "sweep", "--config", config.string(), "--emit", scheduler,
      "--out", cluster.string() });
    ASSERT_EQ(r.ExitCode, 0) << r.Err;
  }
  EXPECT_EQ(CountFiles(cluster), 2u);

  // The command file: a header saying how to run it, then one command per row, each with the
  // absolute paths of this lumen binary, the config and the folder.
  const std::string binary = "'" + fs::canonical(LUMEN_EXECUTABLE).string() + "'";
  const std::string parallelFile = ReadFileText(cluster / "sweep.parallel");
  EXPECT_NE(parallelFile.find("# Run:   parallel --jobs N < "), std::string::npos) << parallelFile;
  const auto commands = CommandLines(parallelFile);
  ASSERT_EQ(commands.size(), 4u) << parallelFile;
  for (size_t k = 0; k < commands.size(); ++k)
  {
    EXPECT_EQ(commands[k].rfind(binary + " sweep --config " + Quote(fs::canonical(config)), 0), 0u)
      << commands[k];
    EXPECT_NE(commands[k].find(
                " --row " + std::to_string(k) + " --out " + Quote(fs::weakly_canonical(cluster))),
      std::string::npos)
      << commands[k];
  }

  // The Slurm script: the array covers rows 0-3 and its one command runs the task's row.
  const std::string slurm = ReadFileText(cluster / "sweep.slurm");
  EXPECT_EQ(slurm.rfind("#!/bin/sh\n", 0), 0u);
  EXPECT_NE(slurm.find("\n# Submit:  sbatch "), std::string::npos) << slurm;
  EXPECT_NE(slurm.find("\n#SBATCH --array=0-3\n"), std::string::npos) << slurm;
  const auto slurmCommands = CommandLines(slurm);
  ASSERT_EQ(slurmCommands.size(), 1u) << slurm;
  EXPECT_EQ(slurmCommands[0],
    "exec " + commands[0].substr(0, commands[0].find(" --row ")) +
      " --row \"$SLURM_ARRAY_TASK_ID\"" + commands[0].substr(commands[0].find(" --out ")));

  ASSERT_EQ(RunParallelFile(cluster / "sweep.parallel", scratch / "parallel.log"), 0)
    << ReadFileText(scratch / "parallel.log");
  for (const char* name : { "row-0000.json", "row-0001.json", "row-0002.json", "row-0003.json" })
  {
    EXPECT_TRUE(fs::exists(cluster / "rows" / name)) << name;
  }
  const auto collect = RunLumen({ "sweep", "--collect", cluster.string() });
  ASSERT_EQ(collect.ExitCode, 0) << collect.Err;
  EXPECT_NE(collect.Out.find("4 rows, 0 failed"), std::string::npos) << collect.Out;

  // The same grid on this machine (two threads, so rows finish in either order) writes the same
  // files apart from the rows' wall times.
  const fs::path local = scratch / "local";
  const auto r = RunLumen(
    { "-q", "sweep", "--config", config.string(), "--threads", "2", "--out", local.string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  const std::string localJson = ReadFileText(local / "sweep.json");
  const std::string clusterJson = ReadFileText(cluster / "sweep.json");
  EXPECT_EQ(WithoutSeconds(nlohmann::json::parse(clusterJson)),
    WithoutSeconds(nlohmann::json::parse(localJson)));
  EXPECT_EQ(TextWithoutSeconds(clusterJson), TextWithoutSeconds(localJson));
  EXPECT_EQ(CsvWithoutSeconds(ReadFileText(cluster / "sweep.csv")),
    CsvWithoutSeconds(ReadFileText(local / "sweep.csv")));
  const auto rows = nlohmann::json::parse(clusterJson)["rows"];
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1]["parameters"]["curvature"], 0.2);
  EXPECT_EQ(rows[1]["parameters"]["iterations"], 80);
  EXPECT_EQ(rows[2]["parameters"]["curvature"], 0.5);
  EXPECT_EQ(rows[2]["parameters"]["iterations"], 40);

  // The Slurm script run as array task 3 writes row 3 again, the same apart from its time.
  const fs::path row3 = cluster / "rows" / "row-0003.json";
  const auto before = nlohmann::json::parse(ReadFileText(row3));
  fs::remove(row3);
  ASSERT_EQ(Shell("SLURM_ARRAY_TASK_ID=3 /bin/sh " + Quote(cluster / "sweep.slurm") + " > " +
              Quote(scratch / "slurm.log") + " 2>&1"),
    0)
    << ReadFileText(scratch / "slurm.log");
  auto after = nlohmann::json::parse(ReadFileText(row3));
  EXPECT_EQ(after["index"], 3);
  after["row"]["seconds"] = before["row"]["seconds"];
  EXPECT_EQ(after, before);
}

TEST(CliSweep, CollectNamesMissingAndFailedRows)
{
  lumen::test::ScratchFolder scratch;
  // Row 4: a seed outside the volume, which only the segmentation itself can find.
  const auto seeds =
    nlohmann::json::array({ { { "point", { 1000.0, 0.0, 0.0 } }, { "radius", 5.0 } } });
  const fs::path config =
    WriteSweepConfig(scratch, nlohmann::json::array({ nlohmann::json{ { "seeds", seeds } } }));
  const std::string out = (scratch / "rows-out").string();
  auto row = [&](const std::string& k) {
    return RunLumen({ "-q", "sweep", "--config", config.string(), "--row", k, "--out", out });
  };
  for (const char* k : { "0", "2" })
  {
    const auto r = row(k);
    ASSERT_EQ(r.ExitCode, 0) << k << ": " << r.Err;
  }
  const auto failed = row("4");
  EXPECT_LUMEN_ERROR(failed, 1, "row 4 failed: seed 1");
  EXPECT_TRUE(fs::exists(scratch / "rows-out" / "rows" / "row-0004.json"));

  // Rows 1 and 3 are missing: an error naming them, and no sweep files.
  EXPECT_LUMEN_ERROR(RunLumen({ "-q", "sweep", "--collect", out }), 1, "2 of 5 rows missing: 1, 3");
  EXPECT_FALSE(fs::exists(scratch / "rows-out" / "sweep.json"));
  EXPECT_FALSE(fs::exists(scratch / "rows-out" / "sweep.csv"));

  // A row already done is kept as it is.
  const std::string row0 = ReadFileText(scratch / "rows-out" / "rows" / "row-0000.json");
  const auto again = row("0");
  ASSERT_EQ(again.ExitCode, 0) << again.Err;
  EXPECT_NE(again.Out.find("row 0 already done"), std::string::npos) << again.Out;
  EXPECT_EQ(ReadFileText(scratch / "rows-out" / "rows" / "row-0000.json"), row0);

  for (const char* k : { "1", "3" })
  {
    ASSERT_EQ(row(k).ExitCode, 0) << k;
  }
  const auto collect = RunLumen({ "sweep", "--collect", out });
  ASSERT_EQ(collect.ExitCode, 0) << collect.Err;
  EXPECT_NE(collect.Err.find("lumen: warning: --collect: row 4 failed"), std::string::npos)
    << collect.Err;
  const auto rows =
    nlohmann::json::parse(ReadFileText(scratch / "rows-out" / "sweep.json"))["rows"];
  ASSERT_EQ(rows.size(), 5u);
  for (size_t k = 0; k < 4; ++k)
  {
    EXPECT_FALSE(rows[k].contains("error")) << rows[k].dump();
  }
  EXPECT_NE(rows[4].value("error", "").find("outside the volume"), std::string::npos)
    << rows[4].dump();
  EXPECT_EQ(lumen::test::CountLines(ReadFileText(scratch / "rows-out" / "sweep.csv")), 6);
}

TEST(CliSweep, BadEmitRowAndCollectAreOneLineErrors)
{
  lumen::test::ScratchFolder scratch;
  const fs::path config = WriteSweepConfig(scratch);
  const fs::path out = scratch / "out";
  const std::string c = config.string(), o = out.string();
  EXPECT_LUMEN_ERROR(
    RunLumen({ "-q", "sweep", "--config", c, "--row", "4", "--out", o }), 2, "--row 4");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "-q", "sweep", "--config", c, "--row", "-1", "--out", o }), 2, "--row -1");
  EXPECT_LUMEN_ERROR(RunLumen({ "-q", "sweep", "--config", c, "--emit", "pbs", "--out", o }), 2,
    "--emit: unknown scheduler 'pbs'");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "-q", "sweep", "--emit", "slurm", "--collect", o }), 2, "--emit excludes --collect");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "-q", "sweep", "--config", c, "--emit", "slurm", "--row", "0", "--out", o }), 2,
    "--emit excludes --row");
  EXPECT_LUMEN_ERROR(RunLumen({ "-q", "sweep", "--collect", o }), 2, "--collect " + o);
  fs::create_directories(out / "rows");
  EXPECT_LUMEN_ERROR(RunLumen({ "-q", "sweep", "--collect", o }), 2, "no rows in");
  EXPECT_LUMEN_ERROR(RunLumen({ "-q", "sweep", "--out", o }), 2, "--config");
  EXPECT_LUMEN_ERROR(RunLumen({ "-q", "sweep", "--config", c, "--emit", "slurm" }), 2, "--out");
  EXPECT_EQ(CountFiles(out), 0u);
}
