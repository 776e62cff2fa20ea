// `lumen run` stopped by a signal: SIGINT or SIGTERM mid-run ends it at the next cancel point
// with exit code 128 + the signal and one line saying so; every stage's files are whole (all
// there and loadable) or absent, and no staging folder is left behind.
#include "lumenMeshIO.h"
#include "lumenTestSupport.h"
#include "lumenTextureIO.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <set>
#include <spawn.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace fs = std::filesystem;

namespace
{
/// The files of each part of a run, in the order they are written.
const std::vector<std::vector<std::string>>& StageFiles()
{
  static const std::vector<std::vector<std::string>> files{
    { "volume.nrrd", "truth-mask.nrrd", "truth-centerline.vtp", "seeds.json", "phantom.json" },
    { "run.json" }, { "mask.nrrd", "levelset.nrrd" }, { "surface.vtp", "surface-model.vtp" },
    { "surface-textured.vtp", "surface-texture.png" }, { "centroids.vtp", "path.vtp" },
    { "evaluation.json" }, { "coverage.json", "view-unfolded.png" }
  };
  return files;
}

/// Starts `lumen run phantom --size medium --out out` with stdout and stderr in files and SIGINT
/// and SIGTERM at their default action (as from an interactive shell).
pid_t StartRun(const fs::path& out, const fs::path& log)
{
  std::vector<std::string> arguments{ LUMEN_EXECUTABLE, "run", "phantom", "--size", "medium",
    "--out", out.string() };
  std::vector<char*> argv;
  for (std::string& a : arguments)
  {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  const std::string logName = log.string();
  posix_spawn_file_actions_addopen(
    &actions, STDERR_FILENO, logName.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  posix_spawnattr_setsigdefault(&attributes, &signals);
  sigemptyset(&signals);
  posix_spawnattr_setsigmask(&attributes, &signals);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, argv[0], &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  return error == 0 ? pid : -1;
}

/// Loads a file of the run by its kind; false when it does not load.
bool Loads(const fs::path& file, std::string& why)
{
  try
  {
    const std::string ext = file.extension().string();
    if (ext == ".nrrd")
    {
      return lumen::io::ReadVolume(file)->GetNumberOfPoints() > 0;
    }
    if (ext == ".vtp")
    {
      return lumen::io::ReadMesh(file)->GetNumberOfPoints() > 0;
    }
    if (ext == ".png")
    {
      return lumen::io::ReadTexture(file)->GetNumberOfPoints() > 0;
    }
    return !nlohmann::json::parse(lumen::test::ReadFileText(file)).is_null();
  }
  catch (const std::exception& e)
  {
    why = e.what();
    return false;
  }
}

/// Runs the medium phantom, sends `signal` as soon as `trigger` appears in the output folder and
/// checks what the interrupted run left.
void ExpectInterruptedRunLeavesWholeStages(int signal, const std::string& trigger)
{
  lumen::test::ScratchFolder scratch;
  const fs::path out = scratch / "out";
  const fs::path log = scratch / "log.txt";
  const pid_t pid = StartRun(out, log);
  ASSERT_GT(pid, 0) << "could not start " << LUMEN_EXECUTABLE;
  const auto start = std::chrono::steady_clock::now();
  bool seen = false;
  int status = 0;
  bool exited = false;
  while (!seen && !exited && std::chrono::steady_clock::now() - start < std::chrono::minutes(3))
  {
    seen = fs::exists(out / trigger);
    exited = ::waitpid(pid, &status, WNOHANG) == pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!exited)
  {
    ::kill(pid, seen ? signal : SIGKILL);
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  }
  const std::string err = lumen::test::ReadFileText(log);
  ASSERT_TRUE(seen) << trigger << " never appeared; log:\n" << err;
  ASSERT_FALSE(exited) << "the run ended before the signal; log:\n" << err;

  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << "; log:\n" << err;
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal) << err;
  // One line says so, the last one.
  const std::string name = signal == SIGINT ? "SIGINT" : "SIGTERM";
  const size_t line = err.rfind('\n', err.size() >= 2 ? err.size() - 2 : 0);
  const std::string last = err.substr(line == std::string::npos ? 0 : line + 1);
  EXPECT_EQ(last.rfind("lumen: interrupted by " + name + " ", 0), 0u) << err;
  EXPECT_NE(last.find(out.string()), std::string::npos) << last;
  EXPECT_EQ(err.find("lumen: error:"), std::string::npos) << err;

  // No staging folder, no file that is not one of a stage's.
  std::set<std::string> known;
  for (const auto& files : StageFiles())
  {
    known.insert(files.begin(), files.end());
  }
  for (const auto& entry : fs::recursive_directory_iterator(out))
  {
    const std::string file = entry.path().filename().string();
    EXPECT_EQ(file.rfind(".lumen-staging", 0), std::string::npos) << entry.path();
    EXPECT_TRUE(entry.path().parent_path() == out && known.count(file)) << entry.path();
  }
  // Each stage whole or absent: the stages up to the trigger's whole, a later one absent.
  bool triggerStageDone = false;
  bool someStageAbsent = false;
  for (const auto& files : StageFiles())
  {
    size_t present = 0;
    for (const std::string& file : files)
    {
      present += fs::exists(out / file) ? 1 : 0;
    }
    EXPECT_TRUE(present == 0 || present == files.size())
      << present << " of the " << files.size() << " files of the stage of " << files.front();
    const bool hasTrigger = std::find(files.begin(), files.end(), trigger) != files.end();
    if (!triggerStageDone)
    {
      EXPECT_EQ(present, files.size()) << files.front() << " (written before " << trigger << ")";
    }
    triggerStageDone = triggerStageDone || hasTrigger;
    someStageAbsent = someStageAbsent || present == 0;
    for (const std::string& file : files)
    {
      std::string why;
      if (present == files.size())
      {
        EXPECT_TRUE(Loads(out / file, why)) << file << ": " << why;
      }
    }
  }
  EXPECT_TRUE(someStageAbsent) << "every stage's files are there: the run was not interrupted";
  EXPECT_FALSE(fs::exists(out / "evaluation.json"));
}
} // namespace

TEST(CliInterrupt, SigintAfterTheSegmentationLeavesEveryStageWholeOrAbsent)
{
  ExpectInterruptedRunLeavesWholeStages(SIGINT, "mask.nrrd");
}

TEST(CliInterrupt, SigtermAfterTheSurfaceLeavesEveryStageWholeOrAbsent)
{
  ExpectInterruptedRunLeavesWholeStages(SIGTERM, "surface.vtp");
}
