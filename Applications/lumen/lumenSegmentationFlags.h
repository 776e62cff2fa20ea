// The segmentation's flags, one set for `lumen segment` and `lumen run`: each bound to a member
// of SegmentationParameters through ParameterFlags (so the two commands cannot drift apart), plus
// the ones that need parsing (--band, --roi) and the named sets (--organ, --preset).
#ifndef lumenSegmentationFlags_h
#define lumenSegmentationFlags_h

#include "lumenCli.h"
#include "lumenSegmentation.h"

#include <string>
#include <vector>

namespace lumen
{
namespace cli
{

class SegmentationFlags
{
public:
  /// Adds the flags to `app`; `section` prefixes the JSON keys errors name ("segmentation" in
  /// `lumen run`, whose run.json holds the parameters under it).
  SegmentationFlags(CLI::App* app, const std::string& section);

  /// On `parameters` (from --config or the defaults): the organ's set, then the weights'
  /// preset, then every flag given, so a flag overrides the organ and the preset. Throws
  /// lumen::ParameterError naming the flag.
  void Apply(segmentation::SegmentationParameters& parameters) const;

  /// True when --organ or --mode was given (the phantom's own choice of speed is then not used).
  bool ModeChosen() const;
  /// The --organ given, or empty.
  const std::string& Organ() const { return this->OrganName; }

private:
  ParameterFlags<segmentation::SegmentationParameters> Flags;
  CLI::Option* Mode = nullptr;
  std::string OrganName;
  std::string Preset;
  std::string Roi;
  std::vector<std::string> Bands;
};

} // namespace cli
} // namespace lumen

#endif
