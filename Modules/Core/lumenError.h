// Lumen's error types. Library code throws lumen::Error with a message that names the file or
// parameter and the reason; the CLI prints it as one "lumen: error: ..." line and exits 1, the
// viewer shows it in a dialog. ITK exceptions are caught where ITK hands over and rethrown as
// lumen::Error, so none escapes through a VTK pipeline or a Qt event loop.
#ifndef lumenError_h
#define lumenError_h

#include <stdexcept>
#include <string>

namespace lumen
{

/// A processing error: bad input data, a failed read or write, a result that cannot be trusted.
class Error : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A parameter that is malformed or out of range (the CLI exits 2 for these).
class ParameterError : public Error
{
public:
  using Error::Error;
};

/// Thrown by Progress::Report once the user has asked to cancel.
class CancelledError : public Error
{
public:
  CancelledError()
    : Error("cancelled by the user")
  {
  }
};

} // namespace lumen

#endif
