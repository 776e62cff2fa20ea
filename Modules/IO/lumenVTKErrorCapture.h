// Internal: keeps VTK's error and warning text off the console while a reader or writer runs,
// and remembers whether any was raised, so the caller can turn it into one lumen::Error that
// names the file. VTK readers often report a damaged file only through vtkErrorMacro and return
// an empty output; this is how Lumen notices.
#ifndef lumenVTKErrorCapture_h
#define lumenVTKErrorCapture_h

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <string>

namespace lumen
{
namespace io
{
namespace detail
{

/// An output window that keeps the messages instead of printing them.
class vtkLumenCaptureWindow : public vtkOutputWindow
{
public:
  static vtkLumenCaptureWindow* New();
  vtkTypeMacro(vtkLumenCaptureWindow, vtkOutputWindow);

  void DisplayText(const char*) override {}
  void DisplayErrorText(const char* text) override { this->Record(text); }
  // Readers report some failures as warnings ("Error reading binary data!").
  void DisplayWarningText(const char* text) override { this->RecordWarning(text); }
  void DisplayGenericWarningText(const char* text) override { this->RecordWarning(text); }
  void DisplayDebugText(const char*) override {}

  int Errors = 0;
  std::string FirstError;

protected:
  vtkLumenCaptureWindow() = default;
  ~vtkLumenCaptureWindow() override = default;

private:
  void RecordWarning(const char* text)
  {
    if (text && (std::string(text).find("rror") != std::string::npos))
    {
      this->Record(text);
    }
  }
  void Record(const char* text)
  {
    if (this->Errors++ == 0 && text)
    {
      this->FirstError = text;
    }
  }
  vtkLumenCaptureWindow(const vtkLumenCaptureWindow&) = delete;
  void operator=(const vtkLumenCaptureWindow&) = delete;
};

/// While alive: VTK messages go to a capture window (and not through vtkLogger to stderr);
/// ErrorEvents of watched objects are counted.
class VTKErrorCapture
{
public:
  VTKErrorCapture();
  ~VTKErrorCapture();
  VTKErrorCapture(const VTKErrorCapture&) = delete;
  VTKErrorCapture& operator=(const VTKErrorCapture&) = delete;

  /// Counts `object`'s ErrorEvents (and keeps its message off the console).
  void Watch(vtkObject* object);

  bool HasError() const { return this->Window->Errors > 0 || this->EventErrors > 0; }

private:
  vtkSmartPointer<vtkOutputWindow> Previous;
  vtkLogger::Verbosity PreviousVerbosity;
  vtkNew<vtkLumenCaptureWindow> Window;
  vtkNew<vtkCallbackCommand> Observer;
  int EventErrors = 0;
};

} // namespace detail
} // namespace io
} // namespace lumen

#endif
