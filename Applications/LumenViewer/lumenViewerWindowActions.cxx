// What the window's menus, panels and clicks do: opening, running, saving and exporting, each
// through the document, the runner and the rendering library.
#include "lumenViewerWindow.h"

#include "lumenError.h"
#include "lumenJson.h"
#include "lumenOutput.h"
#include "lumenSceneExport.h"
#include "lumenSegmentation.h"
#include "lumenTextureIO.h"
#include "lumenViewerBookmarks.h"
#include "lumenViewerPanel.h"
#include "lumenViewerRunner.h"
#include "lumenViewerSlices.h"

#include <QAction>
#include <QApplication>
#include <QProgressDialog>
#include <QStatusBar>

#include <vtkImageData.h>

namespace fs = std::filesystem;

namespace lumen
{
namespace viewer
{

using pipeline::Stage;

bool MainWindow::Open(const fs::path& path)
{
  InputKind kind;
  try
  {
    kind = ClassifyInput(path);
  }
  catch (const Error& e)
  {
    this->Message("Open", e.what());
    return false;
  }
  if (this->Worker->IsRunning())
  {
    this->Message("Open",
      "a stage is running: cancel it or wait before opening " +
        QString::fromStdString(path.string()));
    return false;
  }
  return this->OpenInWorker(path, kind);
}

bool MainWindow::OpenInWorker(const fs::path& path, InputKind kind)
{
  // Reading (a DICOM series, a large mesh) runs in the worker; the document changes only when
  // it succeeded, so a bad file leaves what was open.
  auto current = std::make_shared<Document>(this->Doc);
  return this->Worker->StartTask("opening " + QString::fromStdString(path.filename().string()),
    [this, path, kind, current](const Progress&) -> std::function<void()>
    {
      auto document = std::make_shared<Document>();
      switch (kind)
      {
        case InputKind::RunFolder:
          *document = OpenRunFolder(path);
          break;
        case InputKind::Volume:
          *document = OpenVolume(path);
          break;
        case InputKind::Mesh:
          *document = *current;
          OpenMesh(*document, path);
          break;
        case InputKind::Path:
          *document = *current;
          OpenPath(*document, path);
          break;
        case InputKind::Texture:
          *document = *current;
          OpenTexture(*document, path);
          break;
      }
      auto views = std::make_shared<ViewBundle>(BuildViews(document->Result, nullptr, {}));
      auto slices = BuildSlices(document->Result.Volume, document->Result.Surface.Mesh);
      return [this, document, views, slices, path]
      {
        this->SetDocument(*document);
        this->Slices->SetSlices(slices);
        this->ApplyViews(views);
        this->Log("opened " + QString::fromStdString(path.string()));
        for (const std::string& warning : document->Warnings)
        {
          this->Message("Open", QString::fromStdString(warning), false);
        }
        if (!document->Result.Surface.Mesh && document->Parameters.Segmentation.Seeds.empty())
        {
          this->statusBar()->showMessage(
            "place seeds: set \"Slice click\" to \"add a seed\", click inside the organ on the "
            "slices, then Run all",
            10000);
        }
      };
    });
}

void MainWindow::OpenPhantom(const std::string& size)
{
  Document document;
  try
  {
    document = NewPhantomDocument(size);
  }
  catch (const Error& e)
  {
    this->Message("Phantom", e.what());
    return;
  }
  this->SetDocument(std::move(document));
  this->Slices->SetSlices(nullptr);
  this->ApplyViews(nullptr);
  this->RunFrom(Stage::Source);
}

void MainWindow::SetDocument(Document document)
{
  this->Doc = std::move(document);
  this->Panel->SetParameters(this->Doc.Parameters);
  this->Marks->SetBookmarks(this->Doc.Bookmarks);
  this->Marks->SetKeyframes(this->Doc.Keyframes);
  this->View->SetKeyframes({});
  this->FirstPath = true;
  this->UpdateMarkers();
  this->setWindowTitle("Lumen Viewer — " +
    QString::fromStdString(
      this->Doc.Folder.empty() ? this->Doc.Parameters.Source : this->Doc.Folder.string()));
}

void MainWindow::ApplyViews(std::shared_ptr<const ViewBundle> views)
{
  auto bundle = views ? std::make_shared<ViewBundle>(*views) : nullptr;
  const bool hadPath = this->View->HasPath();
  this->View->SetViews(bundle);
  if (bundle)
  {
    for (const std::string& warning : bundle->Warnings)
    {
      this->Log(QString("warning: ") + QString::fromStdString(warning));
    }
  }
  try
  {
    this->View->SetKeyframes(this->Doc.Keyframes);
  }
  catch (const Error& e)
  {
    this->Message("Keyframes", e.what(), false);
  }
  // A new user sees the organ, then its inside: the first path puts the camera in the lumen.
  if (this->View->HasPath() && !hadPath && this->FirstPath && !this->UserChoseView)
  {
    this->FirstPath = false;
    this->View->ScrubTo(0.1 * this->View->GetPathLength());
  }
  this->ViewActions[static_cast<size_t>(this->View->GetMode())]->setChecked(true);
  this->UpdateWalkControls();
  this->UpdateReadout();
}

void MainWindow::ShowStageOutput(const StageOutput& output)
{
  const pipeline::Stage stage = output.Stage;
  this->Doc.Parameters = output.Parameters;
  this->Doc.Result = output.Result;
  this->Panel->SetParameters(this->Doc.Parameters);
  QString line = QString("%1 done").arg(pipeline::StageName(stage));
  const pipeline::RunResult& r = this->Doc.Result;
  switch (stage)
  {
    case Stage::Segmentation:
      line += QString(": %1 mL, %2 iterations")
                .arg(r.Segmentation.Statistics.VolumeMl, 0, 'f', 1)
                .arg(r.Segmentation.Statistics.Iterations);
      if (const auto& leak = r.Segmentation.Statistics.LeakFound)
      {
        // A front that leaked is kept at its last good state, never shown as a plain success.
        this->Message("Segmentation",
          QString(
            "the front leaked (seen at iteration %1, %3 mL); the front of iteration %4 (%2 mL) "
            "is kept. Narrow the HU band (Upper), pick an organ preset or lower the "
            "balloon force.")
            .arg(leak->DetectedIteration)
            .arg(leak->VolumeBeforeMl, 0, 'f', 1)
            .arg(leak->VolumeAfterMl, 0, 'f', 1)
            .arg(leak->Iteration),
          false);
      }
      break;
    case Stage::Surface:
      line += QString(": %1 triangles").arg(r.Surface.Quality.Triangles);
      break;
    case Stage::Path:
      line += QString(": %1 samples, plane spacing %2 mm")
                .arg(r.Path.Path ? r.Path.Path->GetNumberOfPoints() : 0)
                .arg(this->Doc.Parameters.Path.PlaneSpacing);
      break;
    case Stage::Evaluation:
      if (r.Evaluation.contains("segmentation"))
      {
        line +=
          QString(": Dice %1").arg(r.Evaluation["segmentation"].value("dice", 0.0), 0, 'f', 3);
      }
      break;
    default:
      break;
  }
  this->Log(line);
  this->UpdateMarkers();
}

void MainWindow::UpdateMarkers()
{
  std::vector<std::pair<Eigen::Vector3d, double>> seeds;
  for (const segmentation::Seed& s : this->Doc.Parameters.Segmentation.Seeds)
  {
    seeds.emplace_back(Eigen::Vector3d(s.Point[0], s.Point[1], s.Point[2]), s.Radius);
  }
  this->Slices->SetSeeds(seeds);
  std::vector<Eigen::Vector3d> ends;
  for (const auto& end : { this->Doc.Parameters.Path.Start, this->Doc.Parameters.Path.End })
  {
    if (end)
    {
      ends.emplace_back((*end)[0], (*end)[1], (*end)[2]);
    }
  }
  this->Slices->SetPoints(ends);
}

bool MainWindow::RunFrom(Stage stage)
{
  if (this->Worker->IsRunning())
  {
    this->statusBar()->showMessage("a stage is running", 3000);
    return false;
  }
  pipeline::RunParameters parameters = this->Panel->GetParameters();
  try
  {
    parameters.Validate();
    if (static_cast<int>(stage) > static_cast<int>(Stage::Source) && !this->Doc.Result.Volume)
    {
      stage = Stage::Source;
    }
    const Stage missing = FirstMissingStage(this->Doc);
    if (static_cast<int>(missing) < static_cast<int>(stage))
    {
      stage = missing;
    }
    if (static_cast<int>(stage) <= static_cast<int>(Stage::Segmentation) && !parameters.IsPhantom())
    {
      parameters.CheckSeeds();
    }
  }
  catch (const Error& e)
  {
    this->Message("Parameters", e.what());
    return false;
  }
  this->Log(QString("running from the %1 stage").arg(pipeline::StageName(stage)));
  return this->Worker->Start(parameters, this->Doc.Result, stage);
}

void MainWindow::Cancel()
{
  this->Worker->Cancel();
}

bool MainWindow::SaveResults(const fs::path& folder)
{
  try
  {
    for (const std::string& line : SaveDocument(this->Doc, folder))
    {
      this->Log(QString::fromStdString(line));
    }
    this->Log("saved into " + QString::fromStdString(folder.string()));
    return true;
  }
  catch (const std::exception& e)
  {
    this->Message("Save results", e.what());
    return false;
  }
}

bool MainWindow::SaveParameters(const fs::path& file)
{
  try
  {
    WriteJsonFile(file, this->Panel->GetParameters().ToJson());
    this->Log("saved the parameters to " + QString::fromStdString(file.string()));
    return true;
  }
  catch (const std::exception& e)
  {
    this->Message("Save parameters", e.what());
    return false;
  }
}

bool MainWindow::LoadParameters(const fs::path& file)
{
  try
  {
    pipeline::RunParameters parameters =
      pipeline::RunParameters::FromJson(ReadJsonFile(file), file.string());
    parameters.Source = this->Doc.Parameters.Source; // the open volume stays the source
    this->Panel->SetParameters(parameters);
    this->Doc.Parameters = parameters;
    this->UpdateMarkers();
    this->Log("loaded the parameters of " + QString::fromStdString(file.string()));
    return true;
  }
  catch (const std::exception& e)
  {
    this->Message("Load parameters", e.what());
    return false;
  }
}

bool MainWindow::SaveScreenshot(const fs::path& file, int width, int height)
{
  const auto views = this->View->GetViews();
  try
  {
    if (!views || !views->Scene)
    {
      throw Error("nothing to take a screenshot of: no surface is open");
    }
    const rendering::Scene& scene = *views->Scene;
    switch (this->View->GetMode())
    {
      case ViewMode::Model:
        rendering::WriteScreenshot(scene, rendering::View::Model, 0.0, width, height, file);
        break;
      case ViewMode::External:
        rendering::WriteScreenshot(scene, rendering::View::External, 0.0, width, height, file);
        break;
      case ViewMode::FlyThrough:
        rendering::WriteInsideScreenshot(
          scene, this->View->GetEndoscopePose(), width, height, file);
        break;
      case ViewMode::WalkThrough:
        rendering::WriteScreenshot(
          scene, rendering::View::Walk, this->View->GetArcLength(), width, height, file);
        break;
      case ViewMode::Unfolded:
      {
        OutputTransaction transaction(file.has_parent_path() ? file.parent_path() : ".");
        io::WriteTexture(views->Unfolded->Image, transaction.Stage(file.filename().string()));
        transaction.Commit();
        break;
      }
    }
    this->Log("wrote " + QString::fromStdString(file.string()));
    this->View->Render();
    return true;
  }
  catch (const std::exception& e)
  {
    this->Message("Screenshot", e.what());
    return false;
  }
}

bool MainWindow::SaveVideo(const fs::path& file, const rendering::VideoParameters& parameters)
{
  const auto views = this->View->GetViews();
  if (!views || !views->Scene || !views->Scene->HasPath())
  {
    this->Message("Video", "a walk-through video needs a surface and a path");
    return false;
  }
  QProgressDialog dialog("Writing the walk-through video…", "Cancel", 0, 1000, this);
  dialog.setWindowModality(Qt::WindowModal);
  dialog.setMinimumDuration(0);
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  Progress progress(
    [&dialog, cancel](double fraction, const std::string&)
    {
      dialog.setValue(static_cast<int>(1000.0 * fraction));
      QApplication::processEvents();
      if (dialog.wasCanceled())
      {
        *cancel = true;
      }
    },
    cancel);
  try
  {
    rendering::WriteWalkThroughVideo(*views->Scene, parameters, file, progress);
    this->Log("wrote " + QString::fromStdString(file.string()));
    this->View->Render();
    return true;
  }
  catch (const CancelledError&)
  {
    this->Log("video cancelled: no file written");
  }
  catch (const std::exception& e)
  {
    this->Message("Video", e.what());
  }
  this->View->Render();
  return false;
}

void MainWindow::AddBookmark(const std::string& note)
{
  rendering::Bookmark bookmark;
  bookmark.Note = note;
  bookmark.Pose = this->View->GetEndoscopePose();
  bookmark.ArcLength =
    this->View->GetMode() == ViewMode::WalkThrough ? this->View->GetArcLength() : -1.0;
  this->Marks->AddBookmark(bookmark);
}

void MainWindow::SpeedPreview(bool on)
{
  if (!on || !this->Doc.Result.Volume)
  {
    this->Slices->SetOverlay(nullptr);
    return;
  }
  vtkSmartPointer<vtkImageData> volume = this->Doc.Result.Volume;
  const segmentation::SegmentationParameters parameters = this->Panel->GetParameters().Segmentation;
  this->Worker->StartTask("speed image",
    [this, volume, parameters](const Progress& progress) -> std::function<void()>
    {
      auto speed = segmentation::ComputeSpeedImage(volume, parameters, progress);
      return [this, speed] { this->Slices->SetOverlay(speed); };
    });
}

void MainWindow::OnSliceClick(double x, double y, double z)
{
  if (this->Panel->GetPickMode() != PickMode::Navigate)
  {
    this->Panel->PlacePoint({ x, y, z });
    return;
  }
  if (!this->View->FlyToPoint(Eigen::Vector3d(x, y, z)))
  {
    this->statusBar()->showMessage(QString("<%1, %2, %3> mm is not inside the lumen")
                                     .arg(x, 0, 'f', 1)
                                     .arg(y, 0, 'f', 1)
                                     .arg(z, 0, 'f', 1),
      4000);
  }
}

} // namespace viewer
} // namespace lumen
