// Regression images for the rendering tests: a window compared with a PNG baseline by VTK's own
// vtkTesting (the threshold VTK's tests use), and a window written as a new baseline.
#ifndef lumenRegressionImage_h
#define lumenRegressionImage_h

#include "lumenRenderWindow.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkTesting.h>

#include <filesystem>
#include <string>

namespace lumen
{
namespace test
{

/// vtkTesting::PASSED when `window` matches `baseline` within VTK's threshold of 10.
inline int CompareWithBaseline(vtkRenderWindow* window, const std::string& baseline)
{
  const auto temp = std::filesystem::temp_directory_path() / "lumen-rendering-test";
  std::filesystem::create_directories(temp);
  vtkNew<vtkTesting> testing;
  testing->AddArgument("-V");
  testing->AddArgument(baseline.c_str());
  testing->AddArgument("-T");
  testing->AddArgument(temp.string().c_str());
  testing->SetRenderWindow(window);
  testing->FrontBufferOff();
  return testing->RegressionTest(10.0);
}

/// Writes what `window` shows as a PNG (a new baseline, or a README picture).
inline void WriteWindowPng(vtkRenderWindow* window, const std::string& path)
{
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(rendering::CaptureWindow(window));
  writer->SetFileName(path.c_str());
  writer->Write();
}

} // namespace test
} // namespace lumen

#endif
