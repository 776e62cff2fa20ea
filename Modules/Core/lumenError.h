// Lumen's error types. Library code throws lumen::Error with a message that names the file or
// parameter and the reason; the CLI prints it as one "lumen: error: ..." line and exits 1, the
// viewer shows it in a dialog. ITK exceptions are caught where ITK hands over and rethrown as
// lumen::Error, so none escapes through a VTK pipeline or a Qt event loop.
#ifndef lumenError_h
#define lumenError_h

#include <filesystem>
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

/// A parameter that is malformed or out of range (the CLI exits 2 for these). When it names the
/// parameter by its JSON key (the same name in run.json, e.g. "plane_spacing" or "seeds[2]"),
/// the front end can say where the value came from: the CLI prints the flag that set it, the
/// viewer marks the field.
class ParameterError : public Error
{
public:
  using Error::Error;
  /// what() is "<parameter>: <reason>".
  ParameterError(const std::string& parameter, const std::string& reason)
    : Error(parameter + ": " + reason)
    , Parameter(parameter)
    , Reason(reason)
  {
  }

  /// The parameter's key (empty when the message does not name a single parameter).
  const std::string& GetParameter() const { return this->Parameter; }
  /// The message without the parameter's name.
  const std::string& GetReason() const { return this->Reason; }

  /// The same error with the key qualified by its section ("path" + "plane_spacing" ->
  /// "path.plane_spacing"); an error without a key is returned as it is.
  ParameterError Within(const std::string& section) const
  {
    return this->Parameter.empty() ? *this
                                   : ParameterError(section + "." + this->Parameter, this->Reason);
  }

private:
  std::string Parameter;
  std::string Reason;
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

/// A file or folder name as error messages quote it: 'name'.
inline std::string Quoted(const std::filesystem::path& path)
{
  return "'" + path.string() + "'";
}

} // namespace lumen

#endif
