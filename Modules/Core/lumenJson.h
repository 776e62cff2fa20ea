// JSON helpers for the per-stage parameter structs: strict reading (an unknown key is an error
// that names it, a value of the wrong type names its key) and atomic writing.
#ifndef lumenJson_h
#define lumenJson_h

#include "lumenError.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <initializer_list>
#include <string>

namespace lumen
{

using Json = nlohmann::json;

/// Reads a JSON file; throws lumen::Error naming the file and the parse error.
Json ReadJsonFile(const std::filesystem::path& path);

/// Writes `value` pretty-printed, atomically.
void WriteJsonFile(const std::filesystem::path& path, const Json& value);

/// Throws lumen::ParameterError when `object` is not an object or has a key not in `known`.
/// `context` names where the object came from (a file and/or a section).
void CheckKnownKeys(
  const Json& object, std::initializer_list<const char*> known, const std::string& context);

/// Throws lumen::ParameterError "<context>: key '<key>': <reason>".
[[noreturn]] void ThrowKeyError(
  const std::string& context, const char* key, const std::string& reason);

/// Runs `parameters.Validate()` on parameters read from `context` (a file and section): an error
/// is rethrown with the context in front, so it reads as coming from the file, not a flag.
template <class P>
void ValidateFromFile(const P& parameters, const std::string& context)
{
  try
  {
    parameters.Validate();
  }
  catch (const ParameterError& e)
  {
    throw ParameterError(context + ": " + e.what());
  }
}

/// Reads `object[key]` into `value` when present; a value of the wrong type is a ParameterError
/// naming `context` and `key`.
template <class T>
void ReadIfPresent(const Json& object, const char* key, T& value, const std::string& context)
{
  const auto it = object.find(key);
  if (it == object.end())
  {
    return;
  }
  try
  {
    value = it->template get<T>();
  }
  catch (const nlohmann::json::exception& e)
  {
    ThrowKeyError(context, key, e.what());
  }
}

} // namespace lumen

#endif
