// Parsing the small textual values users type: "x,y,z" points, "sx,sy,sz" spacings, number lists.
// Errors are lumen::ParameterError naming the parameter and quoting what was given.
#ifndef lumenParse_h
#define lumenParse_h

#include <array>
#include <string>
#include <vector>

namespace lumen
{

/// Comma-separated finite numbers; throws ParameterError naming `parameter`.
std::vector<double> ParseNumberList(const std::string& text, const std::string& parameter);

/// Exactly three comma-separated finite numbers.
std::array<double, 3> ParseTriple(const std::string& text, const std::string& parameter);

/// Three numbers, or four when `allowFourth` (the fourth, e.g. a radius, goes to `fourth`).
std::array<double, 3> ParsePoint(
  const std::string& text, const std::string& parameter, double* fourth = nullptr);

/// A number as a user would write it in a message (20, not 20.000000; 0.35; 1e+06).
std::string FormatNumber(double value);

} // namespace lumen

#endif
