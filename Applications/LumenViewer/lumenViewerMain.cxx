// lumen-viewer [RUN_FOLDER | VOLUME | MESH]: the Lumen Viewer. Without an argument it opens the
// built-in phantom and runs the pipeline on it.
#include "lumenViewerWindow.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QVTKOpenGLStereoWidget.h>

#include <cstdio>

int main(int argc, char* argv[])
{
  lumen::viewer::PrepareApplication();
  QApplication application(argc, argv);
  QApplication::setApplicationName("lumen-viewer");
  QApplication::setApplicationVersion(LUMEN_VERSION);
  QCommandLineParser parser;
  parser.setApplicationDescription(
    "Lumen Viewer: segment a hollow organ, extract its surface and fly through it.");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("input",
    "A lumen run output folder, a volume (file, DICOM folder or folder of slices) or a mesh. "
    "Without one: the built-in phantom, with the pipeline run on it.");
  QCommandLineOption phantom(
    "phantom", "Phantom size when no input is given: small or medium.", "size", "small");
  parser.addOption(phantom);
  parser.process(application);

  lumen::viewer::MainWindow window;
  window.show();
  const QStringList inputs = parser.positionalArguments();
  if (inputs.size() > 1)
  {
    std::fprintf(
      stderr, "lumen-viewer: give one input (got %d)\n", static_cast<int>(inputs.size()));
    return 2;
  }
  if (inputs.isEmpty())
  {
    window.OpenPhantom(parser.value(phantom).toStdString());
  }
  else if (!window.Open(inputs.front().toStdString()))
  {
    std::fprintf(stderr, "lumen-viewer: %s\n", window.GetLastMessage().toLocal8Bit().constData());
  }
  return application.exec();
}
