#include "lumenRenderWindow.h"

#include "lumenError.h"

#include <vtkImageData.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXOpenGLRenderWindow.h>

#include <X11/Xlib.h>

#include <chrono>
#include <cstdlib>
#include <thread>

namespace lumen
{
namespace rendering
{

namespace
{

struct SharedDisplay
{
  Display* Connection = nullptr;
  std::string Problem;
};

const SharedDisplay& GetSharedDisplay()
{
  static const SharedDisplay shared = []
  {
    SharedDisplay d;
    const char* name = std::getenv("DISPLAY");
    if (!name || !*name)
    {
      d.Problem = "no X display (DISPLAY is not set); run under xvfb-run -a";
      return d;
    }
    for (int attempt = 0; attempt < 50 && !d.Connection; ++attempt)
    {
      d.Connection = XOpenDisplay(nullptr);
      if (!d.Connection)
      {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
    if (!d.Connection)
    {
      d.Problem =
        std::string("cannot open the X display ") + name + " in 5 s; run under xvfb-run -a";
    }
    return d;
  }();
  return shared;
}

} // namespace

bool HasDisplay(std::string* reason)
{
  const SharedDisplay& shared = GetSharedDisplay();
  if (reason)
  {
    *reason = shared.Problem;
  }
  return shared.Connection != nullptr;
}

vtkSmartPointer<vtkRenderWindow> NewOffscreenRenderWindow(int width, int height)
{
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
  {
    throw ParameterError("size",
      std::to_string(width) + " x " + std::to_string(height) +
        " pixels is outside [1, 16384] each way");
  }
  const SharedDisplay& shared = GetSharedDisplay();
  if (!shared.Connection)
  {
    throw Error(shared.Problem);
  }
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  if (auto* x = vtkXOpenGLRenderWindow::SafeDownCast(window))
  {
    x->SetDisplayId(shared.Connection); // VTK then opens no connection of its own
  }
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(width, height);
  return window;
}

vtkSmartPointer<vtkImageData> CaptureWindow(vtkRenderWindow* window)
{
  window->Render();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(capture->GetOutput());
  return image;
}

} // namespace rendering
} // namespace lumen
