#include "lumenOutput.h"

#include "lumenError.h"

#include <atomic>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include <unistd.h>

namespace fs = std::filesystem;

namespace lumen
{
namespace
{
std::string UniqueSuffix()
{
  static std::atomic<unsigned> counter{ 0 };
  std::random_device device;
  std::ostringstream s;
  s << ::getpid() << '-' << counter++ << '-' << std::hex << device();
  return s.str();
}
} // namespace

namespace
{
const char* const StagingPrefix = ".lumen-staging-";
}

fs::path DisplayPath(const fs::path& path)
{
  fs::path folder = path.parent_path();
  while (folder.filename().string().rfind(StagingPrefix, 0) == 0)
  {
    folder = folder.parent_path();
  }
  return folder / path.filename();
}

bool SameFile(const fs::path& a, const fs::path& b)
{
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec))
  {
    return fs::equivalent(a, b, ec);
  }
  return fs::weakly_canonical(fs::absolute(a), ec) == fs::weakly_canonical(fs::absolute(b), ec);
}

void CheckOutputNotInput(
  const fs::path& output, const std::vector<fs::path>& inputs, const std::string& parameter)
{
  for (const fs::path& input : inputs)
  {
    if (!input.empty() && SameFile(output, input))
    {
      throw ParameterError(
        parameter, "'" + output.string() + "' is an input of this run; refusing to overwrite it");
    }
  }
}

OutputTransaction::OutputTransaction(const fs::path& folder, std::vector<fs::path> inputs)
  : Folder(folder.empty() ? fs::path(".") : folder)
  , Inputs(std::move(inputs))
{
  std::error_code ec;
  if (fs::exists(this->Folder, ec))
  {
    if (!fs::is_directory(this->Folder, ec))
    {
      throw Error("output folder '" + this->Folder.string() + "' exists and is not a folder");
    }
  }
  else
  {
    fs::create_directories(this->Folder, ec);
    if (ec)
    {
      throw Error("cannot create output folder '" + this->Folder.string() + "': " + ec.message());
    }
    this->CreatedFolder = true;
  }
  this->StagingFolder = this->Folder / (StagingPrefix + UniqueSuffix());
  fs::create_directory(this->StagingFolder, ec);
  if (ec)
  {
    this->Rollback();
    throw Error("cannot write into '" + this->Folder.string() + "': " + ec.message());
  }
}

OutputTransaction::~OutputTransaction()
{
  if (!this->Committed)
  {
    this->Rollback();
  }
}

fs::path OutputTransaction::Destination(const std::string& fileName) const
{
  return this->Folder / fileName;
}

fs::path OutputTransaction::Stage(const std::string& fileName)
{
  CheckOutputNotInput(this->Destination(fileName), this->Inputs);
  return this->StagingFolder / fileName;
}

void OutputTransaction::Commit()
{
  if (this->Committed)
  {
    return;
  }
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(this->StagingFolder, ec))
  {
    const fs::path target = this->Folder / entry.path().filename();
    CheckOutputNotInput(target, this->Inputs);
    fs::rename(entry.path(), target, ec);
    if (ec)
    {
      throw Error("cannot move '" + entry.path().filename().string() + "' into '" +
        this->Folder.string() + "': " + ec.message());
    }
  }
  if (ec)
  {
    throw Error("cannot list staged outputs in '" + this->Folder.string() + "': " + ec.message());
  }
  fs::remove_all(this->StagingFolder, ec);
  this->Committed = true;
}

void OutputTransaction::Rollback() noexcept
{
  std::error_code ec;
  if (!this->StagingFolder.empty())
  {
    fs::remove_all(this->StagingFolder, ec);
  }
  if (this->CreatedFolder && fs::is_empty(this->Folder, ec))
  {
    fs::remove(this->Folder, ec);
  }
}

void WriteTextFile(const fs::path& path, const std::string& text)
{
  OutputTransaction output(path.parent_path());
  const fs::path staged = output.Stage(path.filename().string());
  {
    std::ofstream stream(staged, std::ios::binary);
    stream << text;
    stream.close();
    if (!stream)
    {
      throw Error("cannot write '" + DisplayPath(path).string() +
        "' (is the folder writable and the disk not full?)");
    }
  }
  output.Commit();
}

} // namespace lumen
