// JSON helpers for the per-stage parameter structs: strict reading (an unknown key is an error
// that names it, a value of the wrong type names its key) and atomic writing.
#ifndef lumenJson_h
#define lumenJson_h

#include "lumenError.h"

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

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

/// What a JSON value is, for an error message: "a string", "an object", "an array", "null",
/// "true", or the number itself as written ("3.5", "1e+30"). Never the text of a string.
std::string DescribeJson(const Json& value);

/// At most `limit` bytes of `text` for an error message: printable ASCII kept, any other byte
/// shown as \xNN, "..." appended when cut.
std::string Excerpt(const std::string& text, size_t limit = 24);

namespace detail
{
/// A value of the wrong type or range: `where` is the element's index path ("[2]" in a list),
/// `reason` the message ("expected an integer, got 3.5").
struct JsonValueError
{
  std::string Where;
  std::string Reason;
};

[[noreturn]] void ThrowExpected(const Json& value, const std::string& expected);

/// Range check of an integer JSON value for a C++ integer type [low, high].
long double IntegerIn(const Json& value, long double low, long double high, const char* type);

template <class T>
struct JsonReader
{
  static void Read(const Json& value, T& out)
  {
    if constexpr (std::is_same_v<T, bool>)
    {
      if (!value.is_boolean())
      {
        ThrowExpected(value, "true or false");
      }
      out = value.get<bool>();
    }
    else if constexpr (std::is_integral_v<T>)
    {
      out = static_cast<T>(IntegerIn(value, static_cast<long double>(std::numeric_limits<T>::min()),
        static_cast<long double>(std::numeric_limits<T>::max()),
        std::is_signed_v<T> ? "an integer" : "a non-negative integer"));
    }
    else if constexpr (std::is_floating_point_v<T>)
    {
      if (!value.is_number())
      {
        ThrowExpected(value, "a number");
      }
      out = value.get<T>();
    }
    else if constexpr (std::is_same_v<T, std::string>)
    {
      if (!value.is_string())
      {
        ThrowExpected(value, "a string");
      }
      out = value.get<std::string>();
    }
    else
    {
      out = value.get<T>(); // a type without a reader here: nlohmann's conversion
    }
  }
};

template <class E>
void ReadElement(const Json& value, size_t index, E& out)
{
  try
  {
    JsonReader<E>::Read(value, out);
  }
  catch (JsonValueError& e)
  {
    e.Where = "[" + std::to_string(index) + "]" + e.Where;
    throw;
  }
}

template <class E, size_t N>
struct JsonReader<std::array<E, N>>
{
  static void Read(const Json& value, std::array<E, N>& out)
  {
    if (!value.is_array() || value.size() != N)
    {
      ThrowExpected(value, "a list of " + std::to_string(N));
    }
    for (size_t i = 0; i < N; ++i)
    {
      ReadElement(value[i], i, out[i]);
    }
  }
};

template <class E>
struct JsonReader<std::vector<E>>
{
  static void Read(const Json& value, std::vector<E>& out)
  {
    if (!value.is_array())
    {
      ThrowExpected(value, "a list");
    }
    std::vector<E> read(value.size());
    for (size_t i = 0; i < value.size(); ++i)
    {
      ReadElement(value[i], i, read[i]);
    }
    out = std::move(read);
  }
};
} // namespace detail

/// Reads `object[key]` into `value` when present. A value of the wrong type (3.5 or "3" for an
/// integer, a string for a number, a list of the wrong length) or out of the type's range (1e30
/// or -1 for an unsigned int) is a ParameterError "<context>: key '<key>': expected an integer,
/// got 3.5" or "...: 1e+30 is outside the range of an integer (-2147483648 ... 2147483647)", in
/// Lumen's own words and never quoting a string's text.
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
    detail::JsonReader<T>::Read(*it, value);
  }
  catch (const detail::JsonValueError& e)
  {
    ThrowKeyError(context, (key + e.Where).c_str(), e.Reason);
  }
  catch (const nlohmann::json::exception&)
  {
    ThrowKeyError(context, key, "has the wrong type (got " + DescribeJson(*it) + ")");
  }
}

} // namespace lumen

#endif
