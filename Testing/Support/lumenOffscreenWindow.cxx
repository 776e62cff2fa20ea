#include "lumenOffscreenWindow.h"

#include "lumenError.h"
#include "lumenRenderWindow.h"

#include <vtkRenderWindow.h>

#include <stdexcept>

namespace lumen
{
namespace test
{

vtkSmartPointer<vtkRenderWindow> NewOffscreenWindow(int width, int height)
{
  try
  {
    return rendering::NewOffscreenRenderWindow(width, height);
  }
  catch (const Error& e)
  {
    throw std::runtime_error(e.what());
  }
}

} // namespace test
} // namespace lumen
