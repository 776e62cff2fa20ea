// lumen bench: runs the Google Benchmark programs of every stage (Testing/Benchmarks, built beside
// the lumen binary) with 5 repetitions, reads their JSON output and prints one table, each row
// Lumen against its peer measured in the same run: median, spread (min-max) and the peer's median
// over Lumen's. The rows are listed in Rows() below, with the minimum ratio --guard enforces (the
// speed-regression test runs `lumen bench --quick --guard`: ratios measured in one process, never
// absolute times). A benchmark that reports an error (its result differs from its peer's) makes the
// command fail.
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenOutput.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace
{
constexpr int Repetitions = 5;
/// `lumen run` end to end in --quick: fewer runs (each is a whole pipeline run).
constexpr int QuickCommandRuns = 2;

struct Row
{
  std::string Label;
  std::string Program; // a Benchmark* program, or "lumen" for an end-to-end command
  std::string Lumen;   // the benchmark's run_name in the JSON output, or run_name@counter
  std::string Peer;    // the peer's run_name (same program), empty when none, or run_name@counter
  std::string PeerLabel;
  bool Quick = false; // in --quick
  double Guard = 0.0; // --guard: peer median / Lumen median at least this (0: none)
};

/// The phantom's rows (one thread and all cores against the one-thread naive mask) and the
/// segmentation's (the same front, the evolution alone, the initialisation's gain).
void AddPhantomAndSegmentationRows(std::vector<Row>& rows)
{
  const std::string naive = "BM_NaiveMaskSmall/iterations:1";
  const std::string naiveLabel = "whole-centreline-per-voxel mask, 1 thread";
  for (const char* threads : { "1", "0" })
  {
    const std::string t = threads;
    const std::string on = t == "1" ? ", 1 thread" : ", all cores";
    rows.push_back({ "phantom, small 96x96x128" + on, "BenchmarkPhantom",
      "BM_PhantomSmall/threads:" + t + "/min_time:0.500", naive, naiveLabel, true, 0.0 });
  }
  rows.push_back({ "phantom, medium 256x256x200, all cores", "BenchmarkPhantom",
    "BM_PhantomMedium/threads:0/min_time:2.000", "BM_PhantomMedium/threads:1/min_time:2.000",
    "the same on 1 thread", false, 0.0 });
  for (const char* size : { "Small", "Medium" })
  {
    const std::string s = size;
    const bool quick = s == "Small";
    const std::string name = quick ? "small phantom" : "medium phantom";
    const std::string bm = "BM_" + s + "_";
    rows.push_back({ "segmentation, " + name + ", 4 seeds", "BenchmarkSegmentation",
      bm + "Lumen/iterations:1", bm + "PlainGACFromFront/iterations:1",
      "plain whole-volume GAC from Lumen's flooded front", quick, 0.0 });
    rows.push_back({ "level-set evolution alone, " + name + ", same front and speed image",
      "BenchmarkSegmentation", bm + "EvolveLumen/iterations:1", bm + "EvolvePlainGAC/iterations:1",
      "plain GAC on the same inputs", quick, 0.0 });
    rows.push_back({ "segmentation, " + name + ", 4 seeds (the initialisation's gain)",
      "BenchmarkSegmentation", bm + "Lumen/iterations:1",
      bm + "PlainGAC/iterations:1" + (quick ? "" : "/repeats:1"),
      std::string("plain whole-volume GAC from the seeds' bubbles") + (quick ? "" : " (run once)"),
      quick, 0.0 });
  }
}

/// The rendering programs' rows (run under xvfb-run when there is no display, see NeedsDisplay)
/// and the endoscope's collision query. Frames are medians of the programs' own timings.
void AddRenderingRows(std::vector<Row>& rows)
{
  const std::string tube = "BM_TubeFrame/mode:";
  rows.push_back(
    { "frame, 667,900-triangle tube, shader texture, 800x600", "BenchmarkTextureRendering",
      tube + "1/real_time", tube + "2/real_time", "lapped vtkTexture", true, 0.0 });
  rows.push_back(
    { "frame, 667,900-triangle tube, shader texture, 800x600", "BenchmarkTextureRendering",
      tube + "1/real_time", tube + "0/real_time", "the same mesh untextured", true, 0.0 });
  rows.push_back({ "model view, medium phantom's decimated surface, 1280x1024", "BenchmarkViews",
    "BM_ModelView/lumen:1/real_time", "BM_ModelView/lumen:0/real_time",
    "plain vtkPolyDataMapper actor", false, 0.0 });
  rows.push_back({ "fly-through frame, medium phantom's lapped surface", "BenchmarkViews",
    "BM_FlyThrough/lumen:1/real_time", "BM_FlyThrough/lumen:0/real_time",
    "the same textured mesh as one actor", false, 0.0 });
  const std::string fly = "BM_FlyThroughTube/mode:";
  rows.push_back({ "fly-through frame, 667,900-triangle tube, still", "BenchmarkViews",
    fly + "2/real_time", fly + "0/real_time", "the same mesh as one plain actor", false, 0.0 });
  rows.push_back({ "fly-through frame, 667,900-triangle tube, moving", "BenchmarkViews",
    fly + "1/real_time", fly + "0/real_time", "the same mesh as one plain actor", false, 0.0 });
  rows.push_back({ "slice view outline", "BenchmarkViews", "BM_SliceOutline/lumen:1/real_time",
    "BM_SliceOutline/lumen:0/real_time", "vtkCutter of the whole surface", false, 0.0 });
  // One benchmark draws both, block by block (BM_FlyThroughInterleaved): its counters are the
  // blocks' median frame times in the window and offscreen, in milliseconds.
  const std::string interleaved = "BM_FlyThroughInterleaved/min_time:9.000/repeats:5@";
  rows.push_back({ "viewer fly-through frame, 667,900-triangle tube, 1024x768", "BenchmarkViewer",
    interleaved + "window_ms", interleaved + "offscreen_ms",
    "the same poses offscreen, interleaved", false, 0.8 });
  for (const auto& [peer, label] : std::vector<std::pair<std::string, std::string>>{
         { "BM_VtkImplicitPolyDataDistance", "vtkImplicitPolyDataDistance" },
         { "BM_VtkStaticCellLocator", "vtkStaticCellLocator" } })
  {
    rows.push_back({ "endoscope wall query, 4M-triangle tube", "BenchmarkEndoscope",
      "BM_LumenWallLocator", peer, label, false, 0.0 });
  }
  rows.push_back(
    { "endoscope collision query, 4M-triangle tube", "BenchmarkEndoscope", "BM_LumenCollisionQuery",
      "BM_VtkImplicitPolyDataDistance", "vtkImplicitPolyDataDistance", false, 0.0 });
  rows.push_back({ "endoscope collision query, 4M-triangle tube, on its axis", "BenchmarkEndoscope",
    "BM_LumenCollisionQueryOnAxis", "BM_VtkImplicitPolyDataDistanceOnAxis",
    "vtkImplicitPolyDataDistance", false, 0.0 });
  const std::string walk = "BM_CoverageWalkFrame/method:";
  rows.push_back({ "coverage, whole walk-through one way, 741,920 triangles", "BenchmarkCoverage",
    walk + "0/mesh:1/real_time", walk + "1/mesh:1/real_time",
    "the depth-buffer method (rendered, read back)", false, 0.0 });
}

/// The table. Names are Google Benchmark's run names (the program's BENCHMARK lines).
std::vector<Row> Rows()
{
  const std::string fast = "BM_DualGraphFast/";
  const std::string reused = "BM_DualGraphFastReused/";
  std::vector<Row> rows;
  for (const char* size : { "2560", "667900", "4007400" })
  {
    const std::string s = size;
    const bool quick = s != "4007400";
    const std::string n = s == "2560" ? "2,560" : (s == "667900" ? "667,900" : "4,007,400");
    const std::string one = fast + s + "/threads:1/real_time";
    rows.push_back({ "dual graph " + n + ", fresh, 1 thread", "BenchmarkTexture", one,
      "BM_DualGraphFaithful/" + s + "/real_time", "Algorithm 1", quick && s != "2560", 0.0 });
    rows.push_back({ "dual graph " + n + ", fresh, 1 thread", "BenchmarkTexture", one,
      "BM_DualGraphVtkEdgeNeighbors/" + s + "/real_time", "VTK edge neighbours", quick,
      s == "667900" ? 3.0 : 0.0 });
    rows.push_back({ "dual graph " + n + ", fresh, 1 thread", "BenchmarkTexture", one,
      "BM_DualGraphMeshopt/" + s + "/real_time", "meshopt_generateAdjacencyIndexBuffer",
      quick && s != "2560", 0.0 });
    if (s == "2560")
    {
      continue;
    }
    rows.push_back({ "dual graph " + n + ", fresh, all cores", "BenchmarkTexture",
      fast + s + "/threads:0/real_time", "BM_DualGraphVtkEdgeNeighbors/" + s + "/real_time",
      "VTK edge neighbours", quick, 0.0 });
    rows.push_back({ "dual graph " + n + ", reused, 1 thread", "BenchmarkTexture",
      reused + s + "/threads:1/real_time", "BM_DualGraphVtkEdgeNeighbors/" + s + "/real_time",
      "VTK edge neighbours", quick, 0.0 });
    rows.push_back({ "dual graph " + n + ", reused, all cores", "BenchmarkTexture",
      reused + s + "/threads:0/real_time", "BM_DualGraphVtkEdgeNeighbors/" + s + "/real_time",
      "VTK edge neighbours", quick, 0.0 });
  }
  const std::string map = "BM_LappedTexture/4007400/deferred:";
  const std::string cold = "BM_LappedTextureCold/4007400/threads:";
  const std::string suffix = "/process_time/real_time";
  const std::string everyStep = map + "0/threads:2" + suffix;
  const std::string stepLabel = "the overlap test at every step, 2 threads";
  rows.push_back({ "texture mapping 4,007,400, reused, 2 threads", "BenchmarkTexture",
    map + "1/threads:2" + suffix, everyStep, stepLabel, true, 0.0 });
  rows.push_back({ "texture mapping 4,007,400, reused, 1 thread", "BenchmarkTexture",
    map + "1/threads:1" + suffix, everyStep, stepLabel, false, 0.0 });
  rows.push_back({ "texture mapping 4,007,400, fresh, 2 threads", "BenchmarkTexture",
    cold + "2" + suffix, everyStep, stepLabel, true, 0.0 });
  rows.push_back({ "texture mapping 4,007,400, fresh, 1 thread", "BenchmarkTexture",
    cold + "1" + suffix, everyStep, stepLabel, false, 0.0 });
  rows.push_back({ "texture mapping 667,900, fresh, all cores", "BenchmarkTexture",
    "BM_LappedTextureCold/667900/threads:0" + suffix, "", "", true, 0.0 });
  for (const char* rings : { "1000", "2000" })
  {
    const std::string r = rings;
    const bool quick = r == "1000";
    const std::string t = quick ? "668,000" : "4,000,000";
    const std::string traced =
      "BM_LumenAdaptive200Planes/rings:" + r + "/iterations:10/manual_time";
    const std::string cut = "BM_LumenCut200Planes/rings:" + r + "/iterations:2/manual_time";
    const std::string cutter = "BM_VtkCutter50Of200Planes/rings:" + r + "/iterations:1/manual_time";
    const std::string planeCutter =
      "BM_VtkPlaneCutter50Of200Planes/rings:" + r + "/iterations:1/manual_time";
    rows.push_back({ "slice centroids " + t + ", traced, per plane", "BenchmarkPath", traced,
      cutter, "vtkCutter", quick, quick ? 50.0 : 0.0 });
    rows.push_back({ "slice centroids " + t + ", traced, per plane", "BenchmarkPath", traced,
      planeCutter, "vtkPlaneCutter", false, 0.0 });
    rows.push_back({ "slice centroids " + t + ", cut through the hierarchy, per plane",
      "BenchmarkPath", cut, cutter, "vtkCutter", false, 0.0 });
  }
  rows.push_back({ "slice index build, 4,000,000", "BenchmarkPath",
    "BM_LumenIndexBuild/rings:2000/iterations:1", "", "", false, 0.0 });
  rows.push_back(
    { "B-spline fit, 500 centroids", "BenchmarkPath", "BM_LumenSplineFit500", "", "", true, 0.0 });
  for (const char* rings : { "1000", "2000" })
  {
    const std::string r = rings;
    const std::string t = r == "1000" ? "668,000" : "4,000,000";
    const std::string tail = "/rings:" + r + "/iterations:5/repeats:5";
    rows.push_back({ "mesh topology check (pieces, holes, winding), " + t + " triangles",
      "BenchmarkMeshRead", "BM_DescribeTopology" + tail, "BM_ReadMesh" + tail,
      "reading the mesh's VTP", r == "1000", 0.0 });
    rows.push_back(
      { "whole mesh check of path and texture, " + t + " triangles", "BenchmarkMeshRead",
        "BM_CheckSurfaceMesh" + tail, "BM_ReadMesh" + tail, "reading the mesh's VTP", false, 0.0 });
  }
  AddPhantomAndSegmentationRows(rows);
  AddRenderingRows(rows);
  rows.push_back({ "lumen run phantom --size medium, end to end", "lumen",
    "run phantom --size medium", "", "", true, 0.0 });
  return rows;
}

struct Statistics
{
  double Median = 0.0, Min = 0.0, Max = 0.0; // milliseconds
  int Samples = 0;
};

Statistics Summarise(std::vector<double> ms)
{
  Statistics s;
  if (ms.empty())
  {
    return s;
  }
  std::sort(ms.begin(), ms.end());
  const size_t n = ms.size();
  s.Median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  s.Min = ms.front();
  s.Max = ms.back();
  s.Samples = static_cast<int>(n);
  return s;
}

double ToMilliseconds(double value, const std::string& unit)
{
  static const std::map<std::string, double> scale = { { "ns", 1e-6 }, { "us", 1e-3 },
    { "ms", 1.0 }, { "s", 1e3 } };
  const auto found = scale.find(unit);
  if (found == scale.end())
  {
    throw lumen::Error("bench: unknown time unit '" + unit + "' in a benchmark's output");
  }
  return value * found->second;
}

std::filesystem::path ProgramFolder()
{
  std::error_code error;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error)
  {
    throw lumen::Error("bench: cannot find the lumen binary's folder: " + error.message());
  }
  return self.parent_path();
}

/// Runs `command` through the shell; returns its standard output. Throws when it fails.
std::string Capture(const std::string& command, const std::string& what)
{
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe)
  {
    throw lumen::Error("bench: cannot run " + what);
  }
  std::string out;
  std::array<char, 65536> buffer;
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe.get())) > 0)
  {
    out.append(buffer.data(), n);
  }
  const int status = pclose(pipe.release());
  if (status != 0)
  {
    throw lumen::Error("bench: " + what + " failed (exit status " +
      std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : status) +
      "): a benchmark reported an error, see above");
  }
  return out;
}

std::string Quote(const std::string& s)
{
  std::string q = "'";
  for (char c : s)
  {
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return q + "'";
}

/// Google Benchmark writes a counter's NaN or infinite statistics (the coefficient of variation of
/// a counter that is 0 in every repetition) as bare NaN / inf, which is not JSON: null instead.
std::string WithoutNonFiniteNumbers(const std::string& json)
{
  static const std::regex nonFinite(R"((:\s*)-?(NaN|nan|inf|Infinity)\b)");
  return std::regex_replace(json, nonFinite, "$1null");
}

/// Runs one benchmark program on the names it is asked for; the repetitions' times (ms) by name.
std::map<std::string, std::vector<double>> RunProgram(const std::filesystem::path& program,
  const std::vector<std::string>& names, const std::string& prefix)
{
  if (!std::filesystem::exists(program))
  {
    throw lumen::Error("bench: " + program.filename().string() + " not found beside lumen (in " +
      program.parent_path().string() + "); build it: cmake --build build --target benchmarks");
  }
  std::string filter;
  for (const std::string& name : names)
  {
    filter += (filter.empty() ? "" : "|") + name;
  }
  const std::string command = prefix + Quote(program.string()) + " --benchmark_format=json" +
    " --benchmark_repetitions=" + std::to_string(Repetitions) +
    " --benchmark_filter=" + Quote("^(" + filter + ")$");
  lumen::log::Info("bench: running " + program.filename().string() + " (" +
    std::to_string(names.size()) + " benchmarks)");
  const lumen::Json output = lumen::Json::parse(
    WithoutNonFiniteNumbers(Capture(command, program.filename().string())), nullptr, false);
  if (output.is_discarded() || !output.contains("benchmarks"))
  {
    throw lumen::Error("bench: " + program.filename().string() + " wrote no benchmark JSON");
  }
  std::map<std::string, std::vector<double>> times;
  for (const lumen::Json& b : output["benchmarks"])
  {
    const std::string name = b.value("run_name", b.value("name", ""));
    if (b.value("error_occurred", false))
    {
      throw lumen::Error("bench: " + name + ": " + b.value("error_message", std::string()));
    }
    if (b.value("run_type", "") == "iteration")
    {
      times[name].push_back(ToMilliseconds(b.at("real_time").get<double>(), b.at("time_unit")));
      // Counters a row names as run_name@counter (those rows' counters are milliseconds).
      for (const auto& [key, value] : b.items())
      {
        if (value.is_number() && key.size() > 3 && key.compare(key.size() - 3, 3, "_ms") == 0)
        {
          times[name + "@" + key].push_back(value.get<double>());
        }
      }
    }
  }
  return times;
}

/// `lumen <arguments> --out <temporary>` `runs` times, wall time of each (ms), the process's
/// start and exit included.
std::vector<double> RunLumenCommand(
  const std::string& arguments, int runs, const std::string& prefix)
{
  const auto lumen = ProgramFolder() / "lumen";
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i)
  {
    const auto out = std::filesystem::temp_directory_path() /
      ("lumen-bench-" + std::to_string(getpid()) + "-" + std::to_string(i));
    const auto start = std::chrono::steady_clock::now();
    Capture(prefix + Quote(lumen.string()) + " -q " + arguments + " --out " + Quote(out.string()),
      "lumen " + arguments);
    ms.push_back(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    std::filesystem::remove_all(out);
  }
  return ms;
}

std::string FormatMs(double ms)
{
  std::ostringstream text;
  const double value = ms >= 1000.0 ? ms / 1000.0 : ms;
  text << std::setprecision(value >= 100.0 ? 0 : (value >= 10.0 ? 1 : (value >= 1.0 ? 2 : 3)))
       << std::fixed << value << (ms >= 1000.0 ? " s" : " ms");
  return text.str();
}

std::string FormatStatistics(const Statistics& s)
{
  return FormatMs(s.Median) + " (" + FormatMs(s.Min) + " – " + FormatMs(s.Max) + ")";
}

/// The programs that open a window (and `lumen run`, whose pictures render offscreen through X).
bool NeedsDisplay(const std::string& program)
{
  return program == "BenchmarkTextureRendering" || program == "BenchmarkViews" ||
    program == "BenchmarkViewer" || program == "BenchmarkCoverage" || program == "lumen";
}

/// What to run a program that needs a display under: nothing when there is a display, else
/// xvfb-run (a virtual X server on a free display number). Empty optional: no display and no
/// xvfb-run, so those rows are skipped.
std::optional<std::string> DisplayPrefix()
{
  const char* display = std::getenv("DISPLAY");
  if (display && *display)
  {
    return std::string();
  }
  const char* path = std::getenv("PATH");
  std::stringstream folders(path ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':'))
  {
    const auto xvfb = std::filesystem::path(folder) / "xvfb-run";
    if (!folder.empty() && access(xvfb.c_str(), X_OK) == 0)
    {
      return Quote(xvfb.string()) + " -a -s '-screen 0 1920x1200x24' ";
    }
  }
  return std::nullopt;
}

struct BenchOptions
{
  bool Quick = false;
  bool Guard = false;
  std::string Json;
  std::string Filter;
};

/// The table's rows that --quick and --filter choose, less those that need a display when there
/// is none and no xvfb-run (said in a message). `prefix`: what those programs run under.
std::vector<Row> ChooseRows(const BenchOptions& options, std::optional<std::string>& prefix)
{
  std::vector<Row> rows;
  std::regex filter;
  try
  {
    filter = std::regex(options.Filter.empty() ? std::string(".") : options.Filter);
  }
  catch (const std::regex_error& e)
  {
    throw lumen::ParameterError(std::string("--filter: not a regular expression: ") + e.what());
  }
  for (const Row& row : Rows())
  {
    const std::string text =
      row.Label + " | " + row.PeerLabel + (row.Guard > 0.0 ? " | guard" : "");
    if ((!options.Quick || row.Quick) && std::regex_search(text, filter))
    {
      rows.push_back(row);
    }
  }
  if (rows.empty())
  {
    throw lumen::ParameterError("--filter: no row of the table matches '" + options.Filter + "'");
  }
  prefix = DisplayPrefix();
  if (!prefix)
  {
    const auto skipped = std::remove_if(
      rows.begin(), rows.end(), [](const Row& row) { return NeedsDisplay(row.Program); });
    if (skipped != rows.end())
    {
      lumen::log::Warning("bench: skipped " + std::to_string(rows.end() - skipped) +
        " rows (the rendering programs and lumen run): no DISPLAY and no xvfb-run on the PATH");
      rows.erase(skipped, rows.end());
    }
    if (rows.empty())
    {
      throw lumen::Error("bench: every chosen row needs a display");
    }
  }
  return rows;
}

/// Runs each program once on every benchmark its rows name (peers in the same process and run);
/// the times (ms) by "program name".
std::map<std::string, std::vector<double>> Measure(
  const std::vector<Row>& rows, bool quick, const std::string& displayPrefix)
{
  std::map<std::string, std::vector<std::string>> names;
  for (const Row& row : rows)
  {
    auto& list = names[row.Program];
    for (const std::string& counter : { row.Lumen, row.Peer })
    {
      const std::string name = counter.substr(0, counter.find('@'));
      if (!name.empty() && std::find(list.begin(), list.end(), name) == list.end())
      {
        list.push_back(name);
      }
    }
  }
  const auto folder = ProgramFolder();
  // Every program is looked for before the first one runs.
  for (const auto& [program, list] : names)
  {
    if (program != "lumen" && !std::filesystem::exists(folder / program))
    {
      throw lumen::Error("bench: " + program + " not found beside lumen (in " + folder.string() +
        "); build it: cmake --build build --target benchmarks");
    }
  }
  std::map<std::string, std::vector<double>> times;
  for (const auto& [program, list] : names)
  {
    const std::string prefix = NeedsDisplay(program) ? displayPrefix : std::string();
    if (program == "lumen")
    {
      for (const std::string& arguments : list)
      {
        lumen::log::Info("bench: running lumen " + arguments);
        times["lumen " + arguments] =
          RunLumenCommand(arguments, quick ? QuickCommandRuns : Repetitions, prefix);
      }
      continue;
    }
    for (auto& [name, ms] : RunProgram(folder / program, list, prefix))
    {
      times[program + " " + name] = std::move(ms);
    }
  }
  return times;
}

void RunBench(const BenchOptions& options)
{
  std::optional<std::string> prefix;
  const std::vector<Row> rows = ChooseRows(options, prefix);
  const auto times = Measure(rows, options.Quick, prefix.value_or(std::string()));
  lumen::Json table = lumen::Json::array();
  std::vector<std::string> failures;
  std::cout << "| what | Lumen: median (min – max) | peer: median (min – max) | ratio |\n"
            << "|---|---|---|---|\n";
  for (const Row& row : rows)
  {
    auto get = [&](const std::string& name)
    {
      const auto found = times.find(row.Program + " " + name);
      if (found == times.end() || found->second.empty())
      {
        throw lumen::Error("bench: " + row.Program + " reported no times for " + name);
      }
      return Summarise(found->second);
    };
    const Statistics lumen = get(row.Lumen);
    lumen::Json j = { { "what", row.Label }, { "program", row.Program },
      { "lumen",
        { { "benchmark", row.Lumen }, { "median_ms", lumen.Median }, { "min_ms", lumen.Min },
          { "max_ms", lumen.Max }, { "repetitions", lumen.Samples } } } };
    std::string peerText;
    std::string ratioText;
    if (!row.Peer.empty())
    {
      const Statistics peer = get(row.Peer);
      const double ratio = peer.Median / lumen.Median;
      j["peer"] = { { "what", row.PeerLabel }, { "benchmark", row.Peer },
        { "median_ms", peer.Median }, { "min_ms", peer.Min }, { "max_ms", peer.Max },
        { "repetitions", peer.Samples } };
      j["ratio"] = ratio;
      std::ostringstream r;
      r << std::setprecision(ratio >= 10.0 ? 0 : 2) << std::fixed << ratio << "×";
      ratioText = r.str();
      peerText = row.PeerLabel + ", " + FormatStatistics(peer);
      if (row.Guard > 0.0)
      {
        j["guard"] = row.Guard;
        std::ostringstream g;
        g << std::setprecision(row.Guard == std::floor(row.Guard) ? 0 : 2) << std::fixed
          << row.Guard << "×";
        ratioText += " (guard ≥ " + g.str() + ")";
        if (options.Guard && !(ratio >= row.Guard))
        {
          failures.push_back(row.Label + " vs " + row.PeerLabel + ": " + r.str() + " < " + g.str());
        }
      }
    }
    std::cout << "| " << row.Label << " | " << FormatStatistics(lumen) << " | " << peerText << " | "
              << ratioText << " |\n";
    table.push_back(j);
  }
  std::cout.flush();
  if (!options.Json.empty())
  {
    lumen::Json document = { { "repetitions", Repetitions }, { "quick", options.Quick },
      { "rows", table } };
    lumen::WriteTextFile(options.Json, document.dump(2) + "\n");
  }
  if (!failures.empty())
  {
    std::string all;
    for (const std::string& f : failures)
    {
      all += (all.empty() ? "" : "; ") + f;
    }
    throw lumen::Error("bench: speed regression: " + all);
  }
}
} // namespace

lumen::cli::Command lumen::cli::AddBenchCommand(CLI::App& parent)
{
  auto options = std::make_shared<BenchOptions>();
  CLI::App* app = parent.add_subcommand(
    "bench", "Run every stage's benchmarks beside their peers and print the table");
  app->add_flag("--quick", options->Quick,
    "Only the rows marked quick (smaller meshes, no minutes-long peers): about 3 minutes on 2 "
    "cores");
  app->add_option("--json", options->Json, "Also write the table as JSON to this file");
  app->add_option("--filter", options->Filter,
    "Only the rows whose \"label | peer\" (with \" | guard\" on guarded rows) matches this "
    "regular expression");
  app->add_flag("--guard", options->Guard,
    "Fail (exit 1) when a row's ratio to its peer is below the row's guard");
  SetExample(app, "lumen bench --quick --json bench.json");
  Command command;
  command.App = app;
  command.Run = [options] { RunBench(*options); };
  return command;
}
