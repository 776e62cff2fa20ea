#include "lumenJson.h"

#include "lumenError.h"
#include "lumenOutput.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace lumen
{

namespace
{
/// "line L, column C near '...'" for the byte at `position` (1-based, as nlohmann counts).
std::string Where(const std::string& text, size_t position)
{
  const size_t at = std::min(position > 0 ? position - 1 : 0, text.size());
  size_t line = 1;
  size_t start = 0;
  for (size_t i = 0; i < at; ++i)
  {
    if (text[i] == '\n')
    {
      ++line;
      start = i + 1;
    }
  }
  size_t end = text.find('\n', at);
  end = end == std::string::npos ? text.size() : end;
  const size_t from = at > start + 12 ? at - 12 : start;
  std::string where = "line " + std::to_string(line) + ", column " + std::to_string(at - start + 1);
  if (end > from)
  {
    where += " near '" + Excerpt(text.substr(from, end - from)) + "'";
  }
  return where;
}
} // namespace

std::string DescribeJson(const Json& value)
{
  switch (value.type())
  {
    case Json::value_t::string:
      return "a string";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::array:
      return "a list";
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      return Excerpt(value.dump());
    default:
      return "no value";
  }
}

std::string Excerpt(const std::string& text, size_t limit)
{
  std::string out;
  const size_t n = std::min(text.size(), limit);
  for (size_t i = 0; i < n; ++i)
  {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\')
    {
      out += static_cast<char>(c);
    }
    else
    {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02X", c);
      out += hex;
    }
  }
  return text.size() > limit ? out + "..." : out;
}

Json ReadJsonFile(const std::filesystem::path& path)
{
  std::ifstream stream(path, std::ios::binary);
  if (!stream)
  {
    throw Error("cannot open '" + path.string() + "'");
  }
  std::ostringstream buffer;
  buffer << stream.rdbuf();
  const std::string text = buffer.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
  {
    throw Error("'" + path.string() + "' is empty, not JSON");
  }
  try
  {
    return Json::parse(text);
  }
  catch (const nlohmann::json::parse_error& e)
  {
    throw Error(
      "'" + path.string() + "' is not valid JSON: syntax error at " + Where(text, e.byte));
  }
  catch (const nlohmann::json::exception&)
  {
    throw Error("'" + path.string() + "' is not valid JSON");
  }
}

void WriteJsonFile(const std::filesystem::path& path, const Json& value)
{
  WriteTextFile(path, value.dump(2) + "\n");
}

void CheckKnownKeys(
  const Json& object, std::initializer_list<const char*> known, const std::string& context)
{
  if (!object.is_object())
  {
    throw ParameterError(context + ": expected a JSON object");
  }
  for (auto it = object.begin(); it != object.end(); ++it)
  {
    bool found = false;
    for (const char* key : known)
    {
      found = found || it.key() == key;
    }
    if (!found)
    {
      std::ostringstream list;
      const char* separator = "";
      for (const char* key : known)
      {
        list << separator << key;
        separator = ", ";
      }
      throw ParameterError(
        context + ": unknown key '" + Excerpt(it.key(), 40) + "' (known: " + list.str() + ")");
    }
  }
}

namespace detail
{
void ThrowExpected(const Json& value, const std::string& expected)
{
  throw JsonValueError{ std::string(), "expected " + expected + ", got " + DescribeJson(value) };
}

long double IntegerIn(const Json& value, long double low, long double high, const char* type)
{
  if (!value.is_number())
  {
    ThrowExpected(value, type);
  }
  long double v = 0;
  if (value.is_number_unsigned())
  {
    v = static_cast<long double>(value.get<std::uint64_t>());
  }
  else if (value.is_number_integer())
  {
    v = static_cast<long double>(value.get<std::int64_t>());
  }
  else
  {
    const double d = value.get<double>();
    if (!std::isfinite(d) || d != std::floor(d))
    {
      ThrowExpected(value, type);
    }
    v = d;
  }
  if (v < low || v > high)
  {
    char range[96];
    std::snprintf(range, sizeof(range), "%.0Lf ... %.0Lf", low, high);
    throw JsonValueError{ std::string(),
      DescribeJson(value) + " is outside the range of " + type + " (" + range + ")" };
  }
  return v;
}
} // namespace detail

void ThrowKeyError(const std::string& context, const char* key, const std::string& reason)
{
  throw ParameterError(context + ": key '" + key + "': " + reason);
}

} // namespace lumen
