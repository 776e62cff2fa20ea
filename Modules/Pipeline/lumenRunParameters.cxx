#include "lumenRunParameters.h"

#include "lumenError.h"

#include <cmath>

namespace lumen
{
namespace pipeline
{

namespace
{
/// Runs a section's Validate and qualifies the parameter it names with the section.
template <class P>
void ValidateSection(const P& parameters, const char* section)
{
  try
  {
    parameters.Validate();
  }
  catch (const ParameterError& e)
  {
    throw e.Within(section);
  }
}
} // namespace

std::vector<std::string> OrganNames()
{
  return segmentation::SegmentationParameters::OrganNames();
}

std::string PhantomOrgan(const std::string& organ)
{
  return organ == "airway" || organ == "colon" ? organ : "upper-gi";
}

void ApplyOrgan(RunParameters& parameters, const std::string& organ, const std::string& name)
{
  parameters.Segmentation.ApplyOrgan(organ, name);
  parameters.Path.ApplyOrgan(organ, name);
  parameters.SegmentationModeChosen = true;
}

void RunParameters::Validate() const
{
  if (this->Source.empty())
  {
    throw ParameterError("source", "is empty (give 'phantom' or a volume)");
  }
  if (this->IsPhantom())
  {
    ValidateSection(this->Phantom, "phantom");
  }
  if (this->StackSpacing)
  {
    for (double s : *this->StackSpacing)
    {
      if (!(std::isfinite(s) && s > 0.0))
      {
        throw ParameterError("stack_spacing", "every spacing must be a positive number (mm)");
      }
    }
  }
  {
    // The seeds may come later (from the phantom or typed on the command line): every other
    // value is checked now, before a volume is read or a phantom built.
    segmentation::SegmentationParameters check = this->Segmentation;
    if (check.Seeds.empty())
    {
      check.Seeds.emplace_back();
    }
    ValidateSection(check, "segmentation");
  }
  ValidateSection(this->Surface, "surface");
  ValidateSection(this->Texture, "texture");
  ValidateSection(this->Path, "path");
}

void RunParameters::CheckSeeds() const
{
  if (this->Segmentation.Seeds.empty())
  {
    throw ParameterError("segmentation.seeds",
      "segmenting '" + this->Source +
        "' needs at least one seed inside the organ (x,y,z[,r] in mm, or voxel indices)");
  }
  ValidateSection(this->Segmentation, "segmentation");
}

Json RunParameters::ToJson() const
{
  Json j;
  j["source"] = this->Source;
  if (this->IsPhantom())
  {
    j["phantom"] = this->Phantom.ToJson();
  }
  if (this->StackSpacing)
  {
    j["stack_spacing"] = *this->StackSpacing;
  }
  if (!this->SeriesUid.empty())
  {
    j["series"] = this->SeriesUid;
  }
  j["segmentation"] = this->Segmentation.ToJson();
  j["surface"] = this->Surface.ToJson();
  j["texture"] = this->Texture.ToJson();
  j["path"] = this->Path.ToJson();
  return j;
}

RunParameters RunParameters::FromJson(const Json& j, const std::string& context)
{
  CheckKnownKeys(j,
    { "source", "phantom", "stack_spacing", "series", "segmentation", "surface", "texture",
      "path" },
    context);
  RunParameters p;
  ReadIfPresent(j, "source", p.Source, context);
  if (j.contains("phantom"))
  {
    p.Phantom = phantom::PhantomParameters::FromJson(j["phantom"], context + ": phantom");
  }
  if (j.contains("stack_spacing"))
  {
    std::array<double, 3> spacing{};
    ReadIfPresent(j, "stack_spacing", spacing, context);
    p.StackSpacing = spacing;
  }
  ReadIfPresent(j, "series", p.SeriesUid, context);
  if (j.contains("segmentation"))
  {
    p.Segmentation =
      segmentation::SegmentationParameters::FromJson(j["segmentation"], context + ": segmentation");
  }
  if (j.contains("surface"))
  {
    p.Surface = surface::SurfaceParameters::FromJson(j["surface"], context + ": surface");
  }
  if (j.contains("texture"))
  {
    p.Texture = texture::TextureStageParameters::FromJson(j["texture"], context + ": texture");
  }
  if (j.contains("path"))
  {
    p.Path = path::PathParameters::FromJson(j["path"], context + ": path");
  }
  return p;
}

const Json& StageSection(const Json& json, const char* section)
{
  if (json.is_object() && json.contains("source") && json.contains(section))
  {
    return json[section];
  }
  return json;
}

} // namespace pipeline
} // namespace lumen
