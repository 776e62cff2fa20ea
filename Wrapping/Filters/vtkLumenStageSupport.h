// What the stage algorithms of this module share: their parameters from run.json text, and a
// lumen::Progress that reports through the algorithm's ProgressEvent and is cancelled by its
// AbortExecute flag (an observer of ProgressEvent may call SetAbortExecute(1), as in C++).
#ifndef vtkLumenStageSupport_h
#define vtkLumenStageSupport_h

#include "lumenError.h"
#include "lumenJson.h"
#include "lumenProgress.h"

#include <atomic>
#include <memory>
#include <string>

class vtkAlgorithm;

namespace lumen
{
namespace vtkwrap
{

/// The `section` of a run.json given as text (or the whole text when it is that section alone,
/// as every single-stage command reads --config). Throws lumen::Error naming `what` when the
/// text is not JSON or not an object.
Json StageJson(const char* text, const char* section, const std::string& what);

/// Reports `message` as one VTK error of `algorithm` (ErrorEvent and the error output).
void ReportError(vtkAlgorithm* algorithm, const std::string& message);

/// `target` = P::FromJson of the `section` of the run.json text `json`. False, with one VTK
/// error of `algorithm` naming the key, and `target` unchanged when it cannot be read.
template <class P>
bool ReadStageJson(vtkAlgorithm* algorithm, const char* json, const char* section, P& target)
{
  try
  {
    target = P::FromJson(StageJson(json, section, std::string(section) + " parameters"), section);
    return true;
  }
  catch (const Error& e)
  {
    ReportError(algorithm, e.what());
    return false;
  }
}

/// Reports [begin, end] of `algorithm`'s progress; cancelled once `cancel` is set.
Progress AlgorithmProgress(vtkAlgorithm* algorithm, std::shared_ptr<std::atomic<bool>> cancel,
  double begin = 0.0, double end = 1.0);

/// The JSON text of a value, indented as run.json is.
std::string JsonText(const Json& value);

} // namespace vtkwrap
} // namespace lumen

#endif
