// Internal: runs a reader that hands a file to a library Lumen cannot fully check beforehand
// (GDCM, for DICOM) in a child process, so that the library's abort (an assertion) or crash on a
// hostile file ends the child with a signal and the caller gets a one-line lumen::Error, while
// the program (the CLI's run, the viewer's session, a Python interpreter) goes on. The image, an
// error's message and the progress come back over a pipe; a cancel kills the child.
#ifndef lumenChildProcessRead_h
#define lumenChildProcessRead_h

#include "lumenProgress.h"

#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <functional>
#include <string>

namespace lumen
{
namespace io
{
namespace detail
{

using ImageReadFunction = std::function<vtkSmartPointer<vtkImageData>(const Progress&)>;

/// Runs `read` in a forked child process and returns its image (scalars, their name, spacing,
/// origin and direction as the child had them). A lumen::Error the child throws is thrown here
/// with its message; a child that dies (a signal, an exit without a result) becomes
/// Error("cannot read WHAT: LIBRARY crashed on it (SIGNAL) ..."). The child's progress reports
/// reach `progress`; once `progress` is cancelled the child is killed and CancelledError thrown.
/// When the system cannot fork, `read` runs in this process.
vtkSmartPointer<vtkImageData> ReadInChildProcess(const std::string& what,
  const std::string& library, const ImageReadFunction& read, const Progress& progress);

} // namespace detail
} // namespace io
} // namespace lumen

#endif
