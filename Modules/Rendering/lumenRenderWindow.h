// Offscreen render windows for Lumen's pictures (`lumen render`, `lumen run`'s views, tests and
// benchmarks), all on one X connection per process, opened with retries: Debian's VTK renders
// through GLX only, Xvfb now and then refuses a connection for a moment ("bad X server
// connection"), and VTK aborts the whole process when its own attempt fails. A missing display
// is a lumen::Error the caller can report (or skip the pictures for) instead.
#ifndef lumenRenderWindow_h
#define lumenRenderWindow_h

#include <vtkSmartPointer.h>

#include <string>

class vtkImageData;
class vtkRenderWindow;

namespace lumen
{
namespace rendering
{

/// True when an X display can be opened (the first call tries for up to 5 s, later calls
/// answer at once). `reason` gets the message NewOffscreenRenderWindow would throw.
bool HasDisplay(std::string* reason = nullptr);

/// An offscreen window of width x height pixels (each in [1, 16384]), multisampling off, on the
/// process's shared X display. Throws lumen::Error naming $DISPLAY when there is no display,
/// lumen::ParameterError("size", ...) for a size out of range.
vtkSmartPointer<vtkRenderWindow> NewOffscreenRenderWindow(int width, int height);

/// Renders `window` and returns its pixels (RGB, unsigned char, bottom row first).
vtkSmartPointer<vtkImageData> CaptureWindow(vtkRenderWindow* window);

} // namespace rendering
} // namespace lumen

#endif
