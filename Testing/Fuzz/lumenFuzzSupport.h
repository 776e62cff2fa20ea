// What every fuzz target shares: the fuzz input written to a file of a given name in a fresh
// folder (the readers take a path, as users give them), and the one outcome a reader may have
// besides success: a lumen::Error whose message is one line. Anything else escaping a reader (a
// std::exception, an ITK exception, a crash, a sanitizer report, a leak) fails the fuzz run.
#ifndef lumenFuzzSupport_h
#define lumenFuzzSupport_h

#include "lumenError.h"
#include "lumenLog.h"

#include <vtkObject.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace lumen
{
namespace fuzz
{

/// A folder of its own under the system's temporary folder, removed with everything in it.
class ScratchFolder
{
public:
  ScratchFolder()
  {
    std::string pattern = (std::filesystem::temp_directory_path() / "lumen-fuzz-XXXXXX").string();
    if (!mkdtemp(pattern.data()))
    {
      std::perror("lumen-fuzz: mkdtemp");
      std::abort();
    }
    this->Path = pattern;
  }
  ~ScratchFolder()
  {
    std::error_code ec;
    std::filesystem::remove_all(this->Path, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  /// Writes `size` bytes into the file `name` in the folder and returns its path.
  std::filesystem::path Write(const std::string& name, const std::uint8_t* data, std::size_t size)
  {
    const std::filesystem::path file = this->Path / name;
    std::ofstream stream(file, std::ios::binary);
    stream.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!stream)
    {
      std::fprintf(stderr, "lumen-fuzz: cannot write %s\n", file.c_str());
      std::abort();
    }
    return file;
  }

  const std::filesystem::path& Get() const { return this->Path; }

private:
  std::filesystem::path Path;
};

/// Lumen's log and VTK's output window off, so a run is not slowed by messages about inputs
/// that are refused anyway.
inline void Quiet()
{
  log::SetLevel(log::Level::Quiet);
  vtkObject::GlobalWarningDisplayOff();
}

/// The error a reader gave is the kind a user may see: one line.
inline void CheckRefusal(const Error& e)
{
  if (std::strchr(e.what(), '\n'))
  {
    std::fprintf(stderr, "lumen-fuzz: an error message of more than one line:\n%s\n", e.what());
    std::abort();
  }
}

} // namespace fuzz
} // namespace lumen

#endif
