// Writing results without losing anything. Every output goes first to a hidden staging folder
// inside its destination folder and is moved into place only when all of it was written, so a
// failed or cancelled run leaves the previous results (and every input) as they were. Formats
// that write more than one file (.mhd + .raw, .nhdr + .raw) keep their own file names, so the
// header still points at its data after the move.
#ifndef lumenOutput_h
#define lumenOutput_h

#include <filesystem>
#include <string>
#include <vector>

namespace lumen
{

class OutputTransaction
{
public:
  /// Outputs go into `folder`, which is created when missing (and removed again on rollback if
  /// it is still empty). `inputs` are files this run reads: staging a file over one is an error.
  explicit OutputTransaction(
    const std::filesystem::path& folder, std::vector<std::filesystem::path> inputs = {});
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;

  /// The path a writer should write `fileName` to; it reaches `folder` on Commit().
  std::filesystem::path Stage(const std::string& fileName);

  /// The final path of `fileName` in the destination folder.
  std::filesystem::path Destination(const std::string& fileName) const;

  /// Moves every staged file into the destination folder. Throws lumen::Error on failure.
  void Commit();

  const std::filesystem::path& GetFolder() const { return this->Folder; }

private:
  void Rollback() noexcept;

  std::filesystem::path Folder;
  std::filesystem::path StagingFolder;
  std::vector<std::filesystem::path> Inputs;
  bool CreatedFolder = false;
  bool Committed = false;
};

/// Throws lumen::ParameterError when `output` names the same file as one of `inputs`.
void CheckOutputNotInput(const std::filesystem::path& output,
  const std::vector<std::filesystem::path>& inputs, const std::string& parameter = "--out");

/// True when the two paths name the same file (or would, once created).
bool SameFile(const std::filesystem::path& a, const std::filesystem::path& b);

/// The path a user knows a file by: a path inside a staging folder (however deeply nested)
/// becomes the path it will have once committed. Writers name files this way in their errors.
std::filesystem::path DisplayPath(const std::filesystem::path& path);

/// Writes a whole text file atomically (staging + rename).
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

} // namespace lumen

#endif
