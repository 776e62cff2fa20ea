// Helpers shared by Lumen's GoogleTest programs: scratch folders, the real data beside the
// repository (tests skip with a message when it is absent), running the `lumen` binary, and the
// check that a reader refuses a bad file with one line naming it.
#ifndef lumenTestSupport_h
#define lumenTestSupport_h

#include "lumenError.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace lumen
{
namespace test
{

/// True in a build with AddressSanitizer (the asan preset). Its slowdown, several times and
/// uneven across the code, voids the time bounds (progress gaps, cancel latency) the timed tests
/// hold the optimized build to: they check everything else there and leave those bounds out.
constexpr bool SanitizedBuild()
{
#if defined(__SANITIZE_ADDRESS__)
  return true;
#else
  return false;
#endif
}

/// A fresh, empty folder removed at the end of the test.
class ScratchFolder
{
public:
  ScratchFolder()
  {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "lumen";
    for (char& c : name)
    {
      if (c == '/')
      {
        c = '_';
      }
    }
    this->Path = std::filesystem::temp_directory_path() /
      ("lumen-test-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(this->Path);
    std::filesystem::create_directories(this->Path);
  }
  ~ScratchFolder()
  {
    std::error_code ec;
    std::filesystem::remove_all(this->Path, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  std::filesystem::path operator/(const std::string& name) const { return this->Path / name; }
  const std::filesystem::path& path() const { return this->Path; }

private:
  std::filesystem::path Path;
};

/// The folder of real data (`../shared/data` from the project's root, or $LUMEN_SHARED_DATA).
inline std::filesystem::path SharedDataDir()
{
  if (const char* env = std::getenv("LUMEN_SHARED_DATA"))
  {
    return env;
  }
  return LUMEN_SHARED_DATA_DIR;
}

/// The project's own Data/ folder.
inline std::filesystem::path DataDir()
{
  return LUMEN_DATA_DIR;
}

/// Number of regular files (recursively) under a folder: used to check "nothing written".
inline size_t CountFiles(const std::filesystem::path& folder)
{
  size_t n = 0;
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec))
  {
    return 0;
  }
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder, ec))
  {
    n += entry.is_regular_file() ? 1 : 0;
  }
  return n;
}

inline std::string ReadFileText(const std::filesystem::path& path)
{
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream s;
  s << stream.rdbuf();
  return s.str();
}

/// Writes bytes exactly as given (binary formats built by hand in a test).
inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes)
{
  std::ofstream stream(path, std::ios::binary);
  stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Appends a little-endian uint32 / float32 (the ObjBIN layout).
inline void PutU32(std::string& out, std::uint32_t v)
{
  for (int i = 0; i < 4; ++i)
  {
    out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
}

inline void PutF32(std::string& out, float f)
{
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  PutU32(out, v);
}

struct RunResult
{
  int ExitCode = -1;
  std::string Out;
  std::string Err;
};

/// Runs the built `lumen` binary with `arguments` (each quoted for the shell).
inline RunResult RunLumen(const std::vector<std::string>& arguments)
{
  const auto scratch = std::filesystem::temp_directory_path() /
    ("lumen-run-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand()));
  std::filesystem::create_directories(scratch);
  std::string command = std::string("'") + LUMEN_EXECUTABLE + "'";
  for (const std::string& a : arguments)
  {
    std::string quoted = "'";
    for (char c : a)
    {
      quoted += (c == '\'') ? std::string("'\\''") : std::string(1, c);
    }
    command += " " + quoted + "'";
  }
  command +=
    " >'" + (scratch / "out").string() + "' 2>'" + (scratch / "err").string() + "' </dev/null";
  const int status = std::system(command.c_str());
  RunResult result;
  result.ExitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.Out = ReadFileText(scratch / "out");
  result.Err = ReadFileText(scratch / "err");
  std::filesystem::remove_all(scratch);
  return result;
}

/// Expects `read` (a reader run on `file`) to throw one lumen::Error of one line that names
/// `file` and says `why`. What the libraries print to stderr meanwhile is captured and dropped;
/// any other exception is let through, and so fails the test.
template <typename Read>
void ExpectRefused(Read&& read, const std::filesystem::path& file, const std::string& why)
{
  ::testing::internal::CaptureStderr();
  std::string message;
  bool refused = false;
  try
  {
    read();
  }
  catch (const ::lumen::Error& e)
  {
    refused = true;
    message = e.what();
  }
  catch (...)
  {
    ::testing::internal::GetCapturedStderr();
    throw;
  }
  ::testing::internal::GetCapturedStderr();
  if (!refused)
  {
    ADD_FAILURE() << file << " was read";
    return;
  }
  EXPECT_NE(message.find(file.filename().string()), std::string::npos) << message;
  EXPECT_NE(message.find(why), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

/// Counts lines in `text` (a trailing newline does not start a new line).
inline int CountLines(const std::string& text)
{
  int n = 0;
  for (char c : text)
  {
    n += c == '\n';
  }
  return n + (!text.empty() && text.back() != '\n');
}

} // namespace test
} // namespace lumen

namespace lumen
{
namespace test
{
/// True when running in CI (CI=true), where the real data must be there.
inline bool InContinuousIntegration()
{
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}
} // namespace test
} // namespace lumen

/// Skips the current test with a message when `sub` is missing from the shared data folder; in
/// CI (CI=true) a missing data folder fails the test instead, so no accuracy check is skipped
/// there unnoticed.
#define LUMEN_REQUIRE_SHARED_DATA(sub)                                                             \
  do                                                                                               \
  {                                                                                                \
    if (!std::filesystem::exists(::lumen::test::SharedDataDir() / (sub)))                          \
    {                                                                                              \
      if (::lumen::test::InContinuousIntegration())                                                \
      {                                                                                            \
        FAIL() << "real data '" << (sub) << "' not found under " << ::lumen::test::SharedDataDir() \
               << " (CI=true: the data must be there)";                                            \
      }                                                                                            \
      GTEST_SKIP() << "real data '" << (sub) << "' not found under "                               \
                   << ::lumen::test::SharedDataDir() << "; skipping";                              \
    }                                                                                              \
  } while (0)

/// Expects a failed CLI run: exit code `code`, exactly one stderr line starting
/// "lumen: error: " and containing `needle`.
#define EXPECT_LUMEN_ERROR(result, code, needle)                                                   \
  do                                                                                               \
  {                                                                                                \
    const ::lumen::test::RunResult& r_ = (result);                                                 \
    EXPECT_EQ(r_.ExitCode, (code)) << r_.Err;                                                      \
    EXPECT_EQ(::lumen::test::CountLines(r_.Err), 1) << r_.Err;                                     \
    EXPECT_EQ(r_.Err.rfind("lumen: error: ", 0), 0u) << r_.Err;                                    \
    EXPECT_NE(r_.Err.find(needle), std::string::npos)                                              \
      << "expected '" << (needle) << "' in: " << r_.Err;                                           \
  } while (0)

#endif
