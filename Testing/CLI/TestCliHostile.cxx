// Hostile and broken inputs through the `lumen` command (the README's table of bad inputs):
// each gets one "lumen: error:" line naming the file, a non-zero exit, no output file and an
// unchanged input. A full disk is simulated with RLIMIT_FSIZE in the child process (writes past
// the limit fail with EFBIG, SIGXFSZ ignored), which needs no root rights and no mount.
#include "lumenJson.h"
#include "lumenTestSupport.h"

#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <functional>
#include <sys/resource.h>
#include <unistd.h>

using lumen::test::CountFiles;
using lumen::test::ReadFileText;
using lumen::test::RunLumen;
using lumen::test::RunResult;
using lumen::test::ScratchFolder;
using lumen::test::WriteBytes;

namespace
{
/// Runs `lumen` in a child process that calls `setup` first (after its output is redirected).
RunResult RunLumenInChild(const std::vector<std::string>& arguments, const ScratchFolder& scratch,
  const std::function<void()>& setup)
{
  const std::string out = (scratch / "stdout.txt").string();
  const std::string err = (scratch / "stderr.txt").string();
  const pid_t child = ::fork();
  if (child == 0)
  {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1);
    ::dup2(e, 2);
    setup();
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(LUMEN_EXECUTABLE));
    for (const std::string& a : arguments)
    {
      argv.push_back(const_cast<char*>(a.c_str()));
    }
    argv.push_back(nullptr);
    ::execv(LUMEN_EXECUTABLE, argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  RunResult result;
  result.ExitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.Out = ReadFileText(out);
  result.Err = ReadFileText(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

/// Runs `lumen` with the size of every file it writes limited to `bytes`.
RunResult RunLumenWithFileSizeLimit(
  const std::vector<std::string>& arguments, rlim_t bytes, const ScratchFolder& scratch)
{
  return RunLumenInChild(arguments, scratch,
    [bytes]
    {
      std::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{ bytes, bytes };
      ::setrlimit(RLIMIT_FSIZE, &limit);
    });
}

/// The last line of stderr (progress lines come before it).
std::string LastLine(const std::string& text)
{
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r'))
  {
    t.pop_back();
  }
  const size_t at = t.find_last_of("\r\n");
  return at == std::string::npos ? t : t.substr(at + 1);
}

/// A 16 x 16 x 16 short NRRD with the given space directions.
std::string Nrrd(const std::string& directions, int size = 16)
{
  std::string text = "NRRD0004\ntype: short\ndimension: 3\nspace: left-posterior-superior\n"
                     "sizes: " +
    std::to_string(size) + " " + std::to_string(size) + " " + std::to_string(size) +
    "\nspace directions: " + directions +
    "\nendian: little\nencoding: raw\nspace origin: (0,0,0)\n\n";
  text.append(static_cast<size_t>(2 * size * size * size), '\0');
  return text;
}
} // namespace

TEST(CliHostile, ZeroSpacingIsRefusedNamingTheFile)
{
  ScratchFolder scratch;
  WriteBytes(scratch / "flat.nrrd", Nrrd("(0,0,0) (0,1,0) (0,0,1)"));
  const auto r = RunLumen({ "info", (scratch / "flat.nrrd").string() });
  EXPECT_EQ(r.ExitCode, 1) << r.Err;
  EXPECT_NE(
    LastLine(r.Err).find("flat.nrrd': its voxel spacing is 0 x 1 x 1 mm"), std::string::npos)
    << r.Err;
}

TEST(CliHostile, FullDiskLeavesNoPartialOutput)
{
  ScratchFolder scratch;
  // Noise, so that compression cannot bring it under the limit.
  std::string noisy = Nrrd("(1,0,0) (0,1,0) (0,0,1)", 64);
  std::uint32_t state = 12345;
  for (size_t i = noisy.size() - 2 * 64 * 64 * 64; i < noisy.size(); ++i)
  {
    state = state * 1664525u + 1013904223u;
    noisy[i] = static_cast<char>(state >> 24);
  }
  WriteBytes(scratch / "in.nrrd", noisy);
  std::filesystem::create_directories(scratch / "out");
  // These writers reported success with a truncated file before.
  for (const char* name : { "v.mha", "v.mhd", "v.nii", "v.nii.gz", "v.nrrd" })
  {
    const auto r = RunLumenWithFileSizeLimit(
      { "convert", (scratch / "in.nrrd").string(), (scratch / "out" / name).string() }, 16384,
      scratch);
    EXPECT_EQ(r.ExitCode, 1) << name << ": " << r.Err;
    EXPECT_NE(LastLine(r.Err).find("cannot write '" + (scratch / "out" / name).string() + "'"),
      std::string::npos)
      << r.Err;
    EXPECT_EQ(r.Err.find(".lumen-staging"), std::string::npos) << r.Err;
    EXPECT_EQ(CountFiles(scratch / "out"), 0u) << name;
    std::filesystem::remove(scratch / "out" / name);
  }
  // A mesh big enough to pass the limit: the surface of a box mask.
  std::string mask = Nrrd("(1,0,0) (0,1,0) (0,0,1)", 64);
  const size_t header = mask.size() - 2 * 64 * 64 * 64;
  for (int z = 8; z < 56; ++z)
  {
    for (int y = 8; y < 56; ++y)
    {
      for (int x = 8; x < 56; ++x)
      {
        mask[header + 2 * ((z * 64 + y) * 64 + x)] = 1;
      }
    }
  }
  WriteBytes(scratch / "mask.nrrd", mask);
  ASSERT_EQ(RunLumen({ "surface", (scratch / "mask.nrrd").string(), "--out",
                       (scratch / "box.vtp").string() })
              .ExitCode,
    0);
  for (const char* name : { "box.obj", "box.ply", "box.stl", "box.vtk", "box.objbin" })
  {
    const auto r = RunLumenWithFileSizeLimit(
      { "convert", (scratch / "box.vtp").string(), (scratch / "out" / name).string() }, 16384,
      scratch);
    EXPECT_EQ(r.ExitCode, 1) << name << ": " << r.Err;
    EXPECT_NE(LastLine(r.Err).find("disk not full"), std::string::npos) << r.Err;
    EXPECT_EQ(CountFiles(scratch / "out"), 0u) << name;
    std::filesystem::remove(scratch / "out" / name);
  }
}

namespace
{
/// Copies the chest CT's slices into `folder`, leaving out the file names in `skip`.
void CopyChestCT(const std::filesystem::path& folder, const std::vector<std::string>& skip)
{
  std::filesystem::create_directories(folder);
  for (const auto& entry :
    std::filesystem::directory_iterator(lumen::test::SharedDataDir() / "chest-ct-dicom"))
  {
    const std::string name = entry.path().filename().string();
    if (std::find(skip.begin(), skip.end(), name) == skip.end())
    {
      std::filesystem::copy_file(entry.path(), folder / name);
    }
  }
}
} // namespace

TEST(CliHostile, DicomSeriesWithAMissingOrDuplicateSliceIsRefusedNamingTheGap)
{
  LUMEN_REQUIRE_SHARED_DATA("chest-ct-dicom");
  ScratchFolder scratch;
  CopyChestCT(scratch / "gap", { "00-slice037.dcm" });
  auto r = RunLumen({ "convert", (scratch / "gap").string(), (scratch / "gap.nrrd").string() });
  EXPECT_EQ(r.ExitCode, 1) << r.Err;
  const std::string line = LastLine(r.Err);
  EXPECT_NE(line.find("slice spacing jumps from 2 to 4 mm between slice"), std::string::npos)
    << line;
  EXPECT_NE(line.find("00-slice038.dcm, 00-slice036.dcm"), std::string::npos) << line;
  EXPECT_NE(line.find((scratch / "gap").string()), std::string::npos) << line;
  EXPECT_FALSE(std::filesystem::exists(scratch / "gap.nrrd"));

  CopyChestCT(scratch / "dup", {});
  std::filesystem::copy_file(scratch / "dup" / "00-slice050.dcm", scratch / "dup" / "copy.dcm");
  r = RunLumen({ "info", (scratch / "dup").string() });
  EXPECT_EQ(r.ExitCode, 1) << r.Err;
  EXPECT_NE(LastLine(r.Err).find("are slices at the same position"), std::string::npos) << r.Err;
  EXPECT_NE(LastLine(r.Err).find("copy.dcm"), std::string::npos) << r.Err;
}

TEST(CliHostile, ThreeDSWithABogusChunkLengthIsRefused)
{
  ScratchFolder scratch;
  // A main chunk that claims 4 GB: vtk3DSImporter looped forever on it.
  std::string bytes = { 0x4D, 0x4D, char(0xFF), char(0xFF), char(0xFF), char(0xFF) };
  bytes += std::string("\x3D\x3D\x06\x00\x00\x00", 6);
  WriteBytes(scratch / "scene.3ds", bytes);
  const auto r =
    RunLumen({ "convert", (scratch / "scene.3ds").string(), (scratch / "scene.vtp").string() });
  EXPECT_EQ(r.ExitCode, 1) << r.Err;
  EXPECT_NE(LastLine(r.Err).find("scene.3ds': not a valid 3DS file (chunk 0x4D4D at byte 0"),
    std::string::npos)
    << r.Err;
  EXPECT_EQ(CountFiles(scratch.path()), 1u);
}

TEST(CliHostile, SurfaceOfAVolumeWithNaNVoxelsIsRefused)
{
  ScratchFolder scratch;
  std::string text = "NRRD0004\ntype: float\ndimension: 3\nsizes: 8 8 8\n"
                     "spacings: 1 1 1\nendian: little\nencoding: raw\n\n";
  for (int i = 0; i < 512; ++i)
  {
    const int x = i % 8;
    const int y = (i / 8) % 8;
    float v = (x - 4) * (x - 4) + (y - 4) * (y - 4) < 5 ? 1.0f : 0.0f;
    v = (i % 37 == 0) ? std::nanf("") : v;
    text.append(reinterpret_cast<const char*>(&v), 4);
  }
  WriteBytes(scratch / "nan.nrrd", text);
  const auto r =
    RunLumen({ "surface", (scratch / "nan.nrrd").string(), "--out", (scratch / "s.vtp").string() });
  EXPECT_EQ(r.ExitCode, 1) << r.Err;
  EXPECT_NE(LastLine(r.Err).find("NaN/infinite voxels"), std::string::npos) << r.Err;
  EXPECT_FALSE(std::filesystem::exists(scratch / "s.vtp"));
}

TEST(CliHostile, AnOutputFolderThatCannotBeWrittenIsOneLineAndNothingIsWritten)
{
  ScratchFolder scratch;
  WriteBytes(scratch / "in.nrrd", Nrrd("(1,0,0) (0,1,0) (0,0,1)", 8));
  // A folder whose path goes through a regular file: refused for root too.
  WriteBytes(scratch / "file.txt", "not a folder");
  auto r = RunLumen({ "convert", "-q", (scratch / "in.nrrd").string(),
    (scratch / "file.txt" / "sub" / "out.nrrd").string() });
  EXPECT_EQ(r.ExitCode, 1) << r.Err;
  EXPECT_EQ(lumen::test::CountLines(r.Err), 1) << r.Err;
  EXPECT_NE(r.Err.find("cannot create output folder '" + (scratch / "file.txt" / "sub").string() +
              "': Not a directory"),
    std::string::npos)
    << r.Err;
  EXPECT_EQ(ReadFileText(scratch / "file.txt"), "not a folder");

  // A read-only folder. Root writes into it regardless, so as root the command runs in a child
  // that has given up its rights for those of 'nobody' (uid and gid 65534).
  const std::filesystem::path folder = scratch / "read-only";
  std::filesystem::create_directories(folder);
  namespace fs = std::filesystem;
  fs::permissions(scratch.path(),
    fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
      fs::perms::others_exec);
  fs::permissions(scratch / "in.nrrd",
    fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
      fs::perms::others_read);
  fs::permissions(folder,
    fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
      fs::perms::others_read | fs::perms::others_exec);
  const bool root = ::geteuid() == 0;
  r = RunLumenInChild(
    { "convert", "-q", (scratch / "in.nrrd").string(), (folder / "out.nrrd").string() }, scratch,
    [root]
    {
      if (root && (::setgid(65534) != 0 || ::setuid(65534) != 0))
      {
        ::_exit(126);
      }
    });
  fs::permissions(folder, fs::perms::owner_all);
  if (r.ExitCode == 126 || r.ExitCode == 127)
  {
    GTEST_SKIP() << "could not run lumen as 'nobody' (exit " << r.ExitCode
                 << "): the build folder is not readable by it";
  }
  EXPECT_EQ(r.ExitCode, 1) << r.Err;
  EXPECT_EQ(lumen::test::CountLines(r.Err), 1) << r.Err;
  EXPECT_NE(
    r.Err.find("lumen: error: cannot write into '" + folder.string() + "': Permission denied"),
    std::string::npos)
    << r.Err;
  EXPECT_EQ(CountFiles(folder), 0u);
}

TEST(CliHostile, AOneVoxelVolumeIsRefusedBySegmentAndRunNamingTheMinimumSize)
{
  ScratchFolder scratch;
  WriteBytes(scratch / "tiny.nrrd", Nrrd("(1,0,0) (0,1,0) (0,0,1)", 1));
  const std::string needle = "tiny.nrrd: the volume is 1 x 1 x 1 voxels; segmentation needs at "
                             "least 4 along each axis";
  auto r = RunLumen({ "segment", (scratch / "tiny.nrrd").string(), "--seed", "0,0,0,1", "--out",
    (scratch / "mask.nrrd").string() });
  EXPECT_EQ(r.ExitCode, 1) << r.Err;
  EXPECT_NE(LastLine(r.Err).find(needle), std::string::npos) << r.Err;
  EXPECT_EQ(r.Err.find("ITK"), std::string::npos) << r.Err;
  r = RunLumen({ "run", (scratch / "tiny.nrrd").string(), "--seed", "0,0,0,1", "--out",
    (scratch / "out").string() });
  EXPECT_EQ(r.ExitCode, 1) << r.Err;
  EXPECT_NE(LastLine(r.Err).find(needle), std::string::npos) << r.Err;
  EXPECT_FALSE(std::filesystem::exists(scratch / "mask.nrrd"));
  // `run` keeps its completed source stage (run.json and the volume it read); the refused
  // segmentation leaves nothing.
  EXPECT_TRUE(std::filesystem::exists(scratch / "out" / "volume.nrrd"));
  EXPECT_TRUE(std::filesystem::exists(scratch / "out" / "run.json"));
  EXPECT_EQ(CountFiles(scratch / "out"), 2u);
  EXPECT_EQ(CountFiles(scratch.path()), 3u);
}

TEST(CliHostile, ParameterFilesWithFractionsHugeNumbersWrongTypesOrNoiseAreNamed)
{
  ScratchFolder scratch;
  const std::string config = (scratch / "path.json").string();
  const std::string mesh = (scratch / "m.vtp").string();
  const auto run = [&](const std::string& text)
  {
    WriteBytes(config, text);
    return RunLumen({ "path", mesh, "--out", (scratch / "p.vtp").string(), "--config", config });
  };
  auto r = run(R"({"degree": 3.5})");
  EXPECT_LUMEN_ERROR(r, 2, "key 'degree': expected an integer, got 3.5");
  r = run(R"({"refinements": 1e30})");
  EXPECT_LUMEN_ERROR(r, 2,
    "key 'refinements': 1e+30 is outside the range of an integer (-2147483648 ... 2147483647)");
  r = run(R"({"planes": 7})");
  EXPECT_LUMEN_ERROR(r, 2, "key 'planes': expected a string, got 7");
  EXPECT_EQ(r.Err.find("json.exception"), std::string::npos) << r.Err;
  r = run(R"({"step": "fast"})");
  EXPECT_LUMEN_ERROR(r, 2, "key 'step': expected a number, got a string");
  EXPECT_EQ(r.Err.find("fast"), std::string::npos) << r.Err;
  std::string noise = "{\"degree\": ";
  std::uint32_t state = 99;
  for (int i = 0; i < 4096; ++i)
  {
    state = state * 1664525u + 1013904223u;
    noise += static_cast<char>(state >> 24);
  }
  r = run(noise);
  EXPECT_EQ(r.ExitCode, 1) << r.Err;
  EXPECT_EQ(lumen::test::CountLines(r.Err), 1) << r.Err;
  EXPECT_NE(r.Err.find("path.json' is not valid JSON: syntax error at line 1"), std::string::npos)
    << r.Err;
  EXPECT_LT(r.Err.size(), config.size() + 160) << r.Err;
  for (const char c : r.Err)
  {
    EXPECT_TRUE(c == '\n' || (c >= 0x20 && c < 0x7f)) << int(static_cast<unsigned char>(c));
  }
  EXPECT_EQ(CountFiles(scratch.path()), 1u);
}
