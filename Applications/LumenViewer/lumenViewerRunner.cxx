#include "lumenViewerRunner.h"

#include "lumenError.h"
#include "lumenRunViews.h"

#include <QMetaObject>

#include <chrono>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace lumen
{
namespace viewer
{

using pipeline::Stage;

namespace
{
vtkSmartPointer<vtkPolyData> Copy(vtkPolyData* mesh)
{
  if (!mesh)
  {
    return nullptr;
  }
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->DeepCopy(mesh);
  return copy;
}
} // namespace

pipeline::RunResult IndependentCopy(const pipeline::RunResult& result)
{
  pipeline::RunResult copy = result;
  copy.Surface.Mesh = Copy(result.Surface.Mesh);
  copy.Surface.Decimated = Copy(result.Surface.Decimated);
  copy.Path.Path = Copy(result.Path.Path);
  copy.Path.Centroids = Copy(result.Path.Centroids);
  if (copy.Texture)
  {
    copy.Texture->Mesh = Copy(result.Texture->Mesh);
  }
  return copy;
}

std::shared_ptr<SliceSet> BuildSlices(vtkImageData* volume, vtkPolyData* surface)
{
  auto slices = std::make_shared<SliceSet>();
  slices->Volume = volume;
  slices->Surface = surface;
  if (!volume)
  {
    return slices;
  }
  for (auto orientation : { rendering::SliceOrientation::Axial,
         rendering::SliceOrientation::Coronal, rendering::SliceOrientation::Sagittal })
  {
    slices->Views.push_back(std::make_unique<rendering::SliceView>(volume, orientation));
    slices->Views.back()->SetSurface(surface);
  }
  return slices;
}

ViewBundle BuildViews(
  const pipeline::RunResult& result, vtkPolyData* bones, const Progress& progress)
{
  ViewBundle views;
  vtkPolyData* surface = result.Surface.Mesh;
  if (!surface)
  {
    return views;
  }
  rendering::SceneData data = rendering::SceneFromRun(result);
  data.Bones = bones;
  try
  {
    views.Scene = std::make_shared<rendering::Scene>(data);
  }
  catch (const Error& e)
  {
    if (!data.Path)
    {
      throw;
    }
    // A path the scene refuses (outside the surface) must not hide the surface itself.
    views.Warnings.push_back(std::string("the path is not shown: ") + e.what());
    data.Path = nullptr;
    views.Scene = std::make_shared<rendering::Scene>(data);
  }
  progress.Report(0.3);
  vtkPolyData* path = views.Scene->GetPath();
  if (!result.Surface.Quality.Closed && result.Surface.Quality.Triangles > 0)
  {
    views.Warnings.push_back(
      "the surface is open: the endoscope flies without collision and no coverage is kept");
    return views;
  }
  views.Collision = std::make_shared<rendering::WallCollision>(surface, path);
  progress.Report(0.5);
  if (path)
  {
    views.Coverage = std::make_shared<rendering::Coverage>(surface);
    progress.Report(0.7);
    rendering::UnfoldedViewColouring colouring;
    colouring.Texture = data.Texture;
    views.Unfolded = std::make_shared<rendering::UnfoldedView>(rendering::ComputeUnfoldedView(
      data.Textured ? data.Textured.Get() : surface, path, {}, colouring));
  }
  progress.Report(1.0);
  return views;
}

Runner::Runner(QObject* parent)
  : QObject(parent)
{
}

Runner::~Runner()
{
  this->Cancel();
  this->Wait();
}

void Runner::Cancel()
{
  if (this->CancelFlag)
  {
    *this->CancelFlag = true;
  }
}

void Runner::Wait()
{
  if (this->Worker.joinable())
  {
    this->Worker.join();
  }
}

Progress Runner::MakeProgress(const QString& stage)
{
  // Reports at most every 40 ms (and at the end), so a fast loop cannot flood the event queue.
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return Progress(
    [this, stage, last](double fraction, const std::string& what)
    {
      const auto now = std::chrono::steady_clock::now();
      if (fraction < 1.0 && now - *last < std::chrono::milliseconds(40))
      {
        return;
      }
      *last = now;
      const QString text = what.empty() ? stage : QString::fromStdString(what);
      QMetaObject::invokeMethod(
        this, [this, fraction, text] { emit this->Progressed(fraction, text); },
        Qt::QueuedConnection);
    },
    this->CancelFlag);
}

bool Runner::Launch(std::function<void(const Progress&)> job)
{
  if (this->Running)
  {
    return false;
  }
  this->Wait();
  this->CancelFlag = std::make_shared<std::atomic<bool>>(false);
  this->Running = true;
  this->Worker = std::thread(
    [this, job]
    {
      // Below the UI thread, so the window answers while a stage uses every core (the ITK and
      // VTK thread pools a stage starts inherit it).
      setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
      bool ok = false;
      bool cancelled = false;
      QString message;
      try
      {
        job(this->MakeProgress("views"));
        ok = true;
      }
      catch (const CancelledError&)
      {
        cancelled = true;
      }
      catch (const std::exception& e)
      {
        message = QString::fromStdString(e.what());
      }
      QMetaObject::invokeMethod(
        this,
        [this, ok, cancelled, message]
        {
          this->Running = false;
          emit this->Finished(ok, cancelled, message);
        },
        Qt::QueuedConnection);
    });
  return true;
}

bool Runner::Start(
  const pipeline::RunParameters& parameters, const pipeline::RunResult& result, Stage first)
{
  auto state = std::make_shared<StageOutput>();
  state->Parameters = parameters;
  state->Result = result;
  return this->Launch(
    [this, state, first](const Progress&)
    {
      pipeline::RunParameters& p = state->Parameters;
      pipeline::RunResult& r = state->Result;
      r = IndependentCopy(r); // the UI keeps drawing and reading its own meshes
      const auto stage =
        [&](
          Stage s, const std::function<void(const Progress&)>& run) -> std::shared_ptr<StageOutput>
      {
        if (static_cast<int>(s) < static_cast<int>(first))
        {
          return nullptr;
        }
        const QString name = pipeline::StageName(s);
        QMetaObject::invokeMethod(
          this, [this, s, name] { emit this->StageStarted(static_cast<int>(s), name); },
          Qt::QueuedConnection);
        run(this->MakeProgress(name));
        auto output = std::make_shared<StageOutput>(*state);
        output->Stage = s;
        output->Result = IndependentCopy(r);
        QMetaObject::invokeMethod(
          this, [this, output] { emit this->StageFinished(output); }, Qt::QueuedConnection);
        return output;
      };
      if (stage(Stage::Source, [&](const Progress& pr) { r = pipeline::LoadSource(p, pr); }))
      {
        this->BuildAndSendSlices(r.Volume, nullptr);
      }
      stage(
        Stage::Segmentation, [&](const Progress& pr) { pipeline::RunSegmentationStage(p, r, pr); });
      const auto surface =
        stage(Stage::Surface, [&](const Progress& pr) { pipeline::RunSurfaceStage(p, r, pr); });
      if (surface)
      {
        // The organ appears (on the UI's copy of the surface) while the texture and the path
        // are computed.
        const pipeline::RunResult copy = IndependentCopy(r);
        this->BuildAndSendSlices(copy.Volume, copy.Surface.Mesh);
        this->BuildAndSendViews(copy);
      }
      if (p.Texture.Enabled)
      {
        stage(Stage::Texture, [&](const Progress& pr) { pipeline::RunTextureStage(p, r, pr); });
      }
      else if (static_cast<int>(first) <= static_cast<int>(Stage::Texture))
      {
        r.Texture.reset();
        r.TextureImage = nullptr;
      }
      stage(Stage::Path, [&](const Progress& pr) { pipeline::RunPathStage(p, r, pr); });
      if (r.Truth)
      {
        stage(
          Stage::Evaluation, [&](const Progress& pr) { pipeline::RunEvaluationStage(p, r, pr); });
      }
      this->BuildAndSendViews(r);
    });
}

bool Runner::StartTask(
  const QString& name, std::function<std::function<void()>(const Progress&)> work)
{
  return this->Launch(
    [this, name, work](const Progress&)
    {
      QMetaObject::invokeMethod(
        this, [this, name] { emit this->StageStarted(-1, name); }, Qt::QueuedConnection);
      std::function<void()> then = work(this->MakeProgress(name));
      if (then)
      {
        QMetaObject::invokeMethod(this, then, Qt::QueuedConnection);
      }
    });
}

bool Runner::StartViews(const pipeline::RunResult& result)
{
  return this->Launch([this, result](const Progress&) { this->BuildAndSendViews(result); });
}

void Runner::BuildAndSendSlices(vtkImageData* volume, vtkPolyData* surface)
{
  auto slices = BuildSlices(volume, surface);
  QMetaObject::invokeMethod(
    this, [this, slices] { emit this->SlicesReady(slices); }, Qt::QueuedConnection);
}

void Runner::BuildAndSendViews(const pipeline::RunResult& result)
{
  QMetaObject::invokeMethod(
    this, [this] { emit this->StageStarted(-1, "views"); }, Qt::QueuedConnection);
  vtkPolyData* bones = result.Volume.Get() == this->BonesVolume ? this->Bones.Get() : nullptr;
  auto views = std::make_shared<ViewBundle>(BuildViews(result, bones, this->MakeProgress("views")));
  if (views->Scene)
  {
    this->Bones = views->Scene->GetBones();
    this->BonesVolume = result.Volume;
  }
  QMetaObject::invokeMethod(
    this, [this, views] { emit this->ViewsReady(views); }, Qt::QueuedConnection);
}

} // namespace viewer
} // namespace lumen
