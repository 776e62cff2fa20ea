// Offscreen render windows for the rendering tests and benchmarks (the Rendering module's, see
// lumenRenderWindow.h), all on one X connection per
// process, opened with retries: Xvfb now and then refuses a connection for a moment ("bad X
// server connection"), and VTK aborts the whole process when its own attempt fails.
#ifndef lumenOffscreenWindow_h
#define lumenOffscreenWindow_h

#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>

namespace lumen
{
namespace test
{

/// An offscreen window of width x height pixels, multisampling off, on the process's shared X
/// display (opened at the first call: up to 50 tries 0.1 s apart). Throws std::runtime_error
/// naming $DISPLAY when the display cannot be opened.
vtkSmartPointer<vtkRenderWindow> NewOffscreenWindow(int width, int height);

} // namespace test
} // namespace lumen

#endif
