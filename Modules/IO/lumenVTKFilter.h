// The one adapter between a VTK filter and a Lumen stage: progress, cancel and errors. Every
// stage that runs a VTK filter runs it through RunVTKFilter, so that
// - the filter's ProgressEvents reach the stage's lumen::Progress;
// - a cancel request sets the filter's AbortExecute flag (from a watcher, within about 10 ms,
//   whether the filter reports progress then or not); Lumen's filters poll GetAbortExecute() in
//   their loops and return early;
// - no observer ever throws through VTK: after Update() returns, a cancelled step ends with
//   lumen::CancelledError and a failed one with lumen::Error, both raised here;
// - the filter's (and its executive's) error and warning messages are collected instead of
//   printed, the errors turned into the exception's message and the warnings handed back.
#ifndef lumenVTKFilter_h
#define lumenVTKFilter_h

#include "lumenProgress.h"

#include <string>
#include <vector>

class vtkAlgorithm;

namespace lumen
{
namespace io
{

/// What a filter said while it ran (VTK's "ERROR: In file, line n / class (address): " prefix
/// removed).
struct VTKFilterMessages
{
  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
};

/// Runs `filter->Update()` as a step reporting to `progress`. Throws lumen::CancelledError when
/// the step was cancelled, lumen::Error("<what>: <the filter's first error>") when the filter
/// reported an error. Returns the filter's warnings (also the errors when `throwOnError` is
/// false, for a caller that words them itself).
VTKFilterMessages RunVTKFilter(vtkAlgorithm* filter, const Progress& progress,
  const std::string& what, bool throwOnError = true);

} // namespace io
} // namespace lumen

#endif
