// The Lumen Viewer's main window: the pipeline panel (left), the 3D view with its five views
// and the linked slices (centre), bookmarks and keyframes (right), the log (bottom), a toolbar
// for the views, the walk-through and the coverage, and a status bar with the endoscope's
// readout and the running stage's progress and Cancel. It binds widgets to the pipeline's and
// the rendering library's structs and calls them; stages run off the UI thread (Runner).
#ifndef lumenViewerWindow_h
#define lumenViewerWindow_h

#include "lumenSceneExport.h"
#include "lumenViewerDocument.h"
#include "lumenViewerView3D.h"

#include <QMainWindow>
#include <QTimer>

#include <filesystem>
#include <memory>

class QAction;
class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSlider;

namespace lumen
{
namespace viewer
{

class BookmarksPanel;
class PipelinePanel;
class Runner;
class MiniMapView;
class SlicePanel;

class MainWindow : public QMainWindow
{
  Q_OBJECT
public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  ///@{
  /// Opens a run folder, a volume (file or folder), a mesh, a path or a texture. False, with a
  /// message box and a log line saying what and why, when it cannot; what was open stays.
  /// Reading runs off the UI thread; the result appears when it is read.
  bool Open(const std::filesystem::path& path);
  /// The built-in phantom, and runs the whole pipeline on it.
  void OpenPhantom(const std::string& size = "small");
  ///@}

  /// Runs the pipeline from `stage` (earlier when an earlier stage has no result yet). False
  /// (with a message) for invalid parameters or while a stage runs.
  bool RunFrom(pipeline::Stage stage);
  void Cancel();

  /// Writes the files `lumen run` writes, run.json, the keyframes and the bookmarks.
  bool SaveResults(const std::filesystem::path& folder);
  bool SaveParameters(const std::filesystem::path& file);
  bool LoadParameters(const std::filesystem::path& file);
  /// The 3D view's current view as a PNG of width x height, through the rendering library.
  bool SaveScreenshot(const std::filesystem::path& file, int width, int height);
  /// The walk-through (with its keyframes) as an Ogg Theora video, with a progress dialog.
  bool SaveVideo(const std::filesystem::path& file, const rendering::VideoParameters& parameters);

  void AddBookmark(const std::string& note);
  void ShowView(ViewMode mode);

  ///@{
  /// For tests and scripts.
  View3D* GetView3D() const { return this->View; }
  SlicePanel* GetSlices() const { return this->Slices; }
  MiniMapView* GetMiniMap() const { return this->MiniMap; }
  PipelinePanel* GetPanel() const { return this->Panel; }
  BookmarksPanel* GetBookmarks() const { return this->Marks; }
  Runner* GetRunner() const { return this->Worker; }
  const Document& GetDocument() const { return this->Doc; }
  QString GetReadout() const;
  /// The text of the last message box shown (errors and warnings), empty when none.
  const QString& GetLastMessage() const { return this->LastMessage; }
  bool IsBusy() const;
  ///@}

signals:
  /// A job (stages, opening, views) ended; `ok` false when it failed or was cancelled.
  void JobFinished(bool ok);

protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void closeEvent(QCloseEvent* event) override;
  /// Files dragged over the views, which are native windows of their own, open as anywhere
  /// else in the window.
  bool eventFilter(QObject* watched, QEvent* event) override;

private:
  void BuildActions();
  void BuildToolBar();
  void BuildDocks();
  void BuildStatusBar();
  void ConnectRunner();
  void SetDocument(Document document);
  void ApplyViews(std::shared_ptr<const ViewBundle> views);
  void ShowStageOutput(const StageOutput& output);
  void UpdateReadout();
  void UpdateWalkControls();
  void UpdateMarkers();
  void Message(const QString& title, const QString& text, bool error = true);
  void Log(const QString& line);
  void SpeedPreview(bool on);
  void OnSliceClick(double x, double y, double z);
  bool OpenInWorker(const std::filesystem::path& path, InputKind kind);

  Document Doc;
  Runner* Worker;
  View3D* View;
  SlicePanel* Slices;
  MiniMapView* MiniMap;
  PipelinePanel* Panel;
  BookmarksPanel* Marks;
  QPlainTextEdit* LogView;
  QLabel* ReadoutLabel;
  QLabel* CoverageLabel;
  QProgressBar* ProgressBar;
  QPushButton* CancelButton;
  QSlider* Scrub;
  QDoubleSpinBox* Speed;
  QCheckBox* Reverse;
  QAction* PlayAction;
  QAction* SeenAction;
  std::vector<QAction*> ViewActions;
  QTimer ReadoutTimer;
  QString LastMessage;
  bool FirstPath = true;
  bool UserChoseView = false;
};

/// What the viewer's process sets before it makes its QApplication: VTK's OpenGL format without
/// an alpha channel in the windows, and Qt's update requests answered at once (Qt waits 5 ms by
/// default before it shows a frame drawn, 8 % of a 60 ms frame on a software renderer).
void PrepareApplication();

} // namespace viewer
} // namespace lumen

#endif
