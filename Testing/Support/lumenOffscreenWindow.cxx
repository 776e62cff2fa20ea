#include "lumenOffscreenWindow.h"

#include <vtkXOpenGLRenderWindow.h>

#include <X11/Xlib.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>

namespace lumen
{
namespace test
{

namespace
{

Display* OpenDisplay()
{
  for (int attempt = 0; attempt < 50; ++attempt)
  {
    if (Display* display = XOpenDisplay(nullptr))
    {
      return display;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const char* name = std::getenv("DISPLAY");
  throw std::runtime_error(std::string("cannot open the X display ") +
    (name ? name : "(DISPLAY is not set)") +
    " in 5 s; run the rendering programs under xvfb-run -a");
}

} // namespace

vtkSmartPointer<vtkRenderWindow> NewOffscreenWindow(int width, int height)
{
  static Display* const display = OpenDisplay(); // kept open for the process
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  if (auto* x = vtkXOpenGLRenderWindow::SafeDownCast(window))
  {
    x->SetDisplayId(display); // VTK then opens no connection of its own
  }
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(width, height);
  return window;
}

} // namespace test
} // namespace lumen
