#include "lumenSceneExport.h"

#include "lumenError.h"
#include "lumenOutput.h"
#include "lumenRenderWindow.h"
#include "lumenTextureIO.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOggTheoraWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>

namespace lumen
{
namespace rendering
{

vtkSmartPointer<vtkImageData> RenderView(
  const Scene& scene, View view, double arcLength, int width, int height)
{
  vtkSmartPointer<vtkRenderWindow> window = NewOffscreenRenderWindow(width, height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  scene.Show(view, renderer, arcLength);
  return CaptureWindow(window);
}

void WriteScreenshot(const Scene& scene, View view, double arcLength, int width, int height,
  const std::filesystem::path& path)
{
  vtkSmartPointer<vtkImageData> image = RenderView(scene, view, arcLength, width, height);
  OutputTransaction transaction(path.has_parent_path() ? path.parent_path() : ".");
  io::WriteTexture(image, transaction.Stage(path.filename().string()));
  transaction.Commit();
}

vtkSmartPointer<vtkImageData> RenderInside(
  const Scene& scene, const CameraPose& pose, int width, int height)
{
  vtkSmartPointer<vtkRenderWindow> window = NewOffscreenRenderWindow(width, height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  scene.ShowInside(renderer, pose);
  return CaptureWindow(window);
}

void WriteInsideScreenshot(const Scene& scene, const CameraPose& pose, int width, int height,
  const std::filesystem::path& path)
{
  vtkSmartPointer<vtkImageData> image = RenderInside(scene, pose, width, height);
  OutputTransaction transaction(path.has_parent_path() ? path.parent_path() : ".");
  io::WriteTexture(image, transaction.Stage(path.filename().string()));
  transaction.Commit();
}

void VideoParameters::Validate() const
{
  if (this->Frames < 2 || this->Frames > 100000)
  {
    throw ParameterError("frames", std::to_string(this->Frames) + " is outside [2, 100000]");
  }
  if (this->Rate < 1 || this->Rate > 120)
  {
    throw ParameterError("fps", std::to_string(this->Rate) + " is outside [1, 120]");
  }
  if (this->Width < 16 || this->Height < 16 || this->Width > 8192 || this->Height > 8192 ||
    this->Width % 2 || this->Height % 2)
  {
    throw ParameterError("size",
      std::to_string(this->Width) + " x " + std::to_string(this->Height) +
        ": a video needs even sizes in [16, 8192]");
  }
}

void WriteWalkThroughVideo(const Scene& scene, const VideoParameters& parameters,
  const std::filesystem::path& path, const Progress& progress)
{
  parameters.Validate();
  const double length = scene.GetPathLength();
  if (!scene.HasPath() || length <= 0.0)
  {
    throw ParameterError("path", "a walk-through video needs a path");
  }
  vtkSmartPointer<vtkRenderWindow> window =
    NewOffscreenRenderWindow(parameters.Width, parameters.Height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  scene.Show(View::Walk, renderer, parameters.Reverse ? length : 0.0);
  // The walk-through's own camera: reversed it looks back along the path; keyframes turn it.
  WalkThrough walk(scene.GetPath());
  walk.SetReverse(parameters.Reverse);
  walk.SetKeyframes(parameters.Keyframes);

  OutputTransaction transaction(path.has_parent_path() ? path.parent_path() : ".");
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  vtkNew<vtkOggTheoraWriter> writer;
  writer->SetInputConnection(capture->GetOutputPort());
  writer->SetFileName(transaction.Stage(path.filename().string()).string().c_str());
  writer->SetRate(parameters.Rate);
  writer->SetQuality(2);
  writer->Start();
  for (int frame = 0; frame < parameters.Frames; ++frame)
  {
    progress.Report(static_cast<double>(frame) / parameters.Frames);
    const double u = static_cast<double>(frame) / (parameters.Frames - 1);
    const double s = (parameters.Reverse ? 1.0 - u : u) * length;
    scene.PlaceEndoscope(renderer, walk.GetPose(s));
    window->Render();
    capture->Modified();
    writer->Write();
    if (writer->GetError())
    {
      throw Error("cannot write the video '" + path.string() +
        "': " + vtkGenericMovieWriter::GetStringFromErrorCode(writer->GetErrorCode()));
    }
  }
  writer->End();
  transaction.Commit();
  progress.Report(1.0);
}

} // namespace rendering
} // namespace lumen
