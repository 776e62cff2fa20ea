#include "lumenParse.h"

#include <sstream>

#include "lumenError.h"
#include "lumenJson.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace lumen
{

std::vector<double> ParseNumberList(const std::string& text, const std::string& parameter)
{
  std::vector<double> values;
  size_t start = 0;
  while (true)
  {
    const size_t comma = text.find(',', start);
    const std::string item =
      text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const char* begin = item.c_str();
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(begin, &end);
    while (end && *end == ' ')
    {
      ++end;
    }
    if (item.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value))
    {
      throw ParameterError(
        parameter + ": '" + Excerpt(text, 40) + "' is not a comma-separated list of numbers");
    }
    values.push_back(value);
    if (comma == std::string::npos)
    {
      break;
    }
    start = comma + 1;
  }
  return values;
}

std::array<double, 3> ParseTriple(const std::string& text, const std::string& parameter)
{
  const std::vector<double> v = ParseNumberList(text, parameter);
  if (v.size() != 3)
  {
    throw ParameterError(
      parameter + ": expected three numbers 'x,y,z', got '" + Excerpt(text, 40) + "'");
  }
  return { v[0], v[1], v[2] };
}

std::array<double, 3> ParsePoint(
  const std::string& text, const std::string& parameter, double* fourth)
{
  const std::vector<double> v = ParseNumberList(text, parameter);
  if (v.size() == 3 || (v.size() == 4 && fourth))
  {
    if (v.size() == 4)
    {
      *fourth = v[3];
    }
    return { v[0], v[1], v[2] };
  }
  throw ParameterError(parameter + ": expected " +
    std::string(fourth ? "'x,y,z' or 'x,y,z,r'" : "'x,y,z'") + ", got '" + Excerpt(text, 40) + "'");
}

std::string FormatNumber(double value)
{
  std::ostringstream s;
  s << value;
  return s.str();
}

} // namespace lumen
