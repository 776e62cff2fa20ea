#include "lumenTextureStage.h"

#include "lumenError.h"
#include "lumenLog.h"
#include "lumenMucosaTexture.h"
#include "lumenVTKFilter.h"
#include "vtkLumenLappedTexture.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>

namespace lumen
{
namespace texture
{

void TextureStageParameters::Validate() const
{
  LappedTextureParameters mapping;
  mapping.PatchSize = this->PatchSize;
  mapping.TexelsPerMm = this->TexelsPerMm;
  mapping.MaxStretch = this->MaxStretch;
  mapping.Validate();
  if (this->TextureSize < MinimumMucosaTextureSize || this->TextureSize > MaximumMucosaTextureSize)
  {
    throw ParameterError("texture_size",
      std::to_string(this->TextureSize) + " is outside [" +
        std::to_string(MinimumMucosaTextureSize) + ", " + std::to_string(MaximumMucosaTextureSize) +
        "] texels");
  }
}

Json TextureStageParameters::ToJson() const
{
  Json j;
  j["enabled"] = this->Enabled;
  j["patch_size"] = this->PatchSize;
  j["texels_per_mm"] = this->TexelsPerMm;
  j["max_stretch"] = this->MaxStretch;
  j["seed"] = this->Seed;
  j["texture_size"] = this->TextureSize;
  return j;
}

TextureStageParameters TextureStageParameters::FromJson(const Json& j, const std::string& context)
{
  CheckKnownKeys(j,
    { "enabled", "patch_size", "texels_per_mm", "max_stretch", "seed", "texture_size" }, context);
  TextureStageParameters p;
  ReadIfPresent(j, "enabled", p.Enabled, context);
  ReadIfPresent(j, "patch_size", p.PatchSize, context);
  ReadIfPresent(j, "texels_per_mm", p.TexelsPerMm, context);
  ReadIfPresent(j, "max_stretch", p.MaxStretch, context);
  ReadIfPresent(j, "seed", p.Seed, context);
  ReadIfPresent(j, "texture_size", p.TextureSize, context);
  ValidateFromFile(p, context);
  return p;
}

vtkSmartPointer<vtkImageData> DefaultTexture(const TextureStageParameters& parameters)
{
  MucosaTextureParameters mucosa;
  mucosa.Size = parameters.TextureSize;
  mucosa.Seed = parameters.Seed;
  return GenerateMucosaTexture(mucosa);
}

TextureStageResult ApplyLappedTexture(vtkPolyData* mesh, int width, int height,
  vtkImageData* alphaMask, const TextureStageParameters& parameters, const Progress& progress,
  const std::string& what)
{
  parameters.Validate();
  if (!mesh || mesh->GetNumberOfPolys() == 0)
  {
    throw Error(what + " has no triangles to texture");
  }
  vtkNew<vtkLumenLappedTexture> filter;
  filter->SetInputData(mesh);
  filter->SetTexelsPerMm(parameters.TexelsPerMm);
  filter->SetPatchSize(parameters.PatchSize);
  filter->SetMaxStretch(parameters.MaxStretch);
  filter->SetSeed(parameters.Seed);
  filter->SetTextureWidth(width);
  filter->SetTextureHeight(height);
  if (alphaMask)
  {
    filter->SetAlphaMask(alphaMask);
  }
  const io::VTKFilterMessages messages =
    io::RunVTKFilter(filter, progress, "cannot texture " + what);
  for (const std::string& warning : messages.Warnings)
  {
    log::Warning(warning);
  }

  const LappedTextureResult& r = filter->GetResult();
  TextureStageResult result;
  result.Mesh = filter->GetOutput();
  result.OverlayCells = filter->GetNumberOfOverlayCells();
  // The base cells: every triangle once (overlay cells repeat some of them).
  result.Triangles = result.Mesh->GetNumberOfPolys() - result.OverlayCells;
  if (r.CoveredTriangles != result.Triangles || result.Triangles == 0)
  {
    throw Error("cannot texture " + what + ": " +
      std::to_string(result.Triangles - static_cast<long long>(r.CoveredTriangles)) +
      " triangles have no texture coordinates");
  }
  result.Patches = static_cast<long long>(r.Patches.size());
  result.Flipped = r.FlippedTriangles;
  result.Degenerate = r.DegenerateTriangles;
  result.Coverage = r.Coverage();
  result.AreaMean = r.Distortion.AreaMean;
  result.AreaP95 = r.Distortion.AreaP95;
  result.AngleMean = r.Distortion.AngleMean;
  result.AngleP95 = r.Distortion.AngleP95;
  for (const auto& patch : r.Patches)
  {
    result.WorstPatchAngleP95 = std::max(result.WorstPatchAngleP95, patch.Distortion.AngleP95);
  }
  return result;
}

} // namespace texture
} // namespace lumen
