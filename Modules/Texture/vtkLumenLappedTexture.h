// vtkLumenLappedTexture: texture coordinates for an arbitrary triangle mesh from lapped patches
// (Praun, Finkelstein and Hoppe, "Lapped Textures", SIGGRAPH 2000), as the 2013 report's §4.3
// Algorithm 2 does it: the dual graph (Algorithm 1), patches grown breadth-first from
// breadth-first seeds, each flattened by rotating triangles about their shared edges (§4.2)
// until it would overlap itself, stretch past MaxStretch or pass PatchSize, then placed in the
// texture square at TexelsPerMm with a random rotation.
//
// The output renders with a plain vtkTexture (repeat on): vertices are duplicated where patches
// meet, point data "TCoords" (the active texture coordinates) and point normals (computed when
// the input has none) are set, and the cell data gains "PatchId", "AreaDistortion" and
// "AngleDistortion". Input point and cell data are passed on. Polygons are triangulated first;
// lines and vertices are dropped.
//
// Splotches (Praun et al.'s overlapping patches, the report's appendBMP alpha): with an AlphaMask
// set, each patch also grows on over its neighbours' triangles up to the texture square's
// inscribed circle (0.5 min(TextureWidth, TextureHeight) / TexelsPerMm mm from its centre), and
// those triangles are output again as overlay cells carrying that patch's coordinates. Cell data
// "Layer" is 0 for the base cells (every input triangle once, in input order, first) and 1 for the
// overlays (after them, patch by patch); point data "SplotchAlpha" is the mask at each point's
// texture coordinates (in [0, 1]). Rendering: the Layer 0 cells opaque with the RGB texture, the
// Layer 1 cells on top with the RGBA texture (RGB + mask) and blending, so the borders between
// patches fade (lumen::rendering::AddLappedTextureActors does it). The mask should be opaque
// over the patch (PatchSize) and fade to 0 towards the square's rim.
//
// Error policy: empty input gives empty output; a mesh without polygons is an error; degenerate
// triangles and non-manifold edges are warnings (the triangles still get coordinates, each
// degenerate one in a patch of its own). Progress is reported at least every 0.1 s of work;
// SetAbortExecute(1), from any thread, stops the execution within about as long and leaves an
// empty output.
#ifndef vtkLumenLappedTexture_h
#define vtkLumenLappedTexture_h

#include "lumenLappedTexture.h"

#include <vtkPolyDataAlgorithm.h>
#include <vtkSmartPointer.h>

#include <atomic>
#include <memory>
#include <string>

class vtkImageData;

class vtkLumenLappedTexture : public vtkPolyDataAlgorithm
{
public:
  static vtkLumenLappedTexture* New();
  vtkTypeMacro(vtkLumenLappedTexture, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Diameter of a patch on the surface, in mm. Default 16, range [1e-3, 1e5].
  vtkSetClampMacro(
    PatchSize, double, lumen::texture::MinimumPatchSize, lumen::texture::MaximumPatchSize);
  vtkGetMacro(PatchSize, double);
  ///@}

  ///@{
  /// Texture resolution on the surface, in texels per mm. Default 24, range [1e-3, 1e4].
  vtkSetClampMacro(
    TexelsPerMm, double, lumen::texture::MinimumTexelsPerMm, lumen::texture::MaximumTexelsPerMm);
  vtkGetMacro(TexelsPerMm, double);
  ///@}

  ///@{
  /// Size of the texture image in texels (for the scale). Default 512 x 512, range [1, 65536].
  vtkSetClampMacro(
    TextureWidth, int, lumen::texture::MinimumTextureSize, lumen::texture::MaximumTextureSize);
  vtkGetMacro(TextureWidth, int);
  vtkSetClampMacro(
    TextureHeight, int, lumen::texture::MinimumTextureSize, lumen::texture::MaximumTextureSize);
  vtkGetMacro(TextureHeight, int);
  ///@}

  ///@{
  /// Largest stretch (singular value of the surface-to-plane map, or its inverse) a patch may
  /// reach before it stops growing. Default 1.5, range [1, 100].
  vtkSetClampMacro(
    MaxStretch, double, lumen::texture::MinimumMaxStretch, lumen::texture::MaximumMaxStretch);
  vtkGetMacro(MaxStretch, double);
  ///@}

  ///@{
  /// Stop a patch where its flattening would overlap itself. Default on.
  vtkSetMacro(CheckOverlap, bool);
  vtkGetMacro(CheckOverlap, bool);
  vtkBooleanMacro(CheckOverlap, bool);
  ///@}

  ///@{
  /// Rotate each patch by a random angle in the texture. Default on.
  vtkSetMacro(RandomRotation, bool);
  vtkGetMacro(RandomRotation, bool);
  vtkBooleanMacro(RandomRotation, bool);
  ///@}

  ///@{
  /// Seed of the random rotations (the same seed gives the same output). Default 1.
  vtkSetMacro(Seed, unsigned int);
  vtkGetMacro(Seed, unsigned int);
  ///@}

  ///@{
  /// The splotch alpha mask: an unsigned char image of TextureWidth x TextureHeight whose last
  /// component is the alpha (1 component: grey; 2: grey + alpha; 4: RGBA). Default none (no
  /// overlays).
  void SetAlphaMask(vtkImageData* mask);
  vtkImageData* GetAlphaMask() const;
  ///@}

  /// Number of overlay cells (Layer 1) in the last output.
  vtkIdType GetNumberOfOverlayCells() const { return this->NumberOfOverlayCells; }

  /// Patches, coverage, flipped triangles and distortion of the last run.
  const lumen::texture::LappedTextureResult& GetResult() const { return this->Result; }

  ///@{
  /// The last run's figures as the texture stage reports them (evaluation.json's "texture"):
  /// fraction of the input's triangles with valid coordinates, patches, triangles whose texture
  /// is mirrored, and the mean and 95th percentile of the area and angle distortion.
  double GetCoverage() const { return this->Result.Coverage(); }
  vtkIdType GetNumberOfPatches() const
  {
    return static_cast<vtkIdType>(this->Result.Patches.size());
  }
  vtkIdType GetNumberOfFlippedTriangles() const { return this->Result.FlippedTriangles; }
  double GetAreaDistortionMean() const { return this->Result.Distortion.AreaMean; }
  double GetAreaDistortionP95() const { return this->Result.Distortion.AreaP95; }
  double GetAngleDistortionMean() const { return this->Result.Distortion.AngleMean; }
  double GetAngleDistortionP95() const { return this->Result.Distortion.AngleP95; }
  ///@}

  ///@{
  /// The parameters as the "texture" section of run.json (patch_size, texels_per_mm,
  /// max_stretch, seed, texture_size: the texture's width and height). SetParametersJSON takes a
  /// whole run.json or the section alone, is strict, and returns false (an error naming the key,
  /// nothing changed) on a bad one. "enabled" is `lumen run`'s and does not change the filter.
  bool SetParametersJSON(const char* json);
  std::string GetParametersJSON();
  ///@}

  /// The parameters as the free function takes them.
  lumen::texture::LappedTextureParameters GetParameters() const;

  /// Also stops a running execution, from any thread: every loop of the filter and of the
  /// mapping looks at the flag (the mapping within a patch or a pass over the mesh), and the
  /// output is left empty with success returned, as VTK's convention for an aborted filter.
  void SetAbortExecute(vtkTypeBool abort) override;

protected:
  vtkLumenLappedTexture();
  ~vtkLumenLappedTexture() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  // The steps of RequestData. Each returns false (or null, or -1 for MapTriangles) when the
  // execution was aborted; MapTriangles returns 0 after an error.
  bool CheckAlphaMask();
  vtkSmartPointer<vtkPolyData> PrepareTriangles(vtkPolyData* input);
  vtkSmartPointer<vtkPolyData> AddPointNormals(vtkPolyData* mesh);
  void RunInnerFilter(vtkAlgorithm* inner, double begin, double end);
  int MapTriangles(
    vtkPolyData* mesh, const double* coordinates, lumen::texture::SplotchLayers& layers);
  bool FillPoints(
    vtkPolyData* mesh, const lumen::texture::SplotchLayers& layers, vtkPolyData* output);
  bool FillCells(
    vtkPolyData* mesh, const lumen::texture::SplotchLayers& layers, vtkPolyData* output);
  bool IsAborted() const;

  // The defaults are those of LappedTextureParameters.
  double PatchSize = lumen::texture::LappedTextureParameters().PatchSize;
  double TexelsPerMm = lumen::texture::LappedTextureParameters().TexelsPerMm;
  int TextureWidth = lumen::texture::LappedTextureParameters().TextureWidth;
  int TextureHeight = lumen::texture::LappedTextureParameters().TextureHeight;
  double MaxStretch = lumen::texture::LappedTextureParameters().MaxStretch;
  bool CheckOverlap = lumen::texture::LappedTextureParameters().CheckOverlap;
  bool RandomRotation = lumen::texture::LappedTextureParameters().RandomRotation;
  unsigned int Seed = lumen::texture::LappedTextureParameters().Seed;

  lumen::texture::LappedTextureResult Result;
  vtkSmartPointer<vtkImageData> AlphaMask;
  vtkIdType NumberOfOverlayCells = 0;
  // AbortExecute as the mapping's threads read it (the cancel flag of its lumen::Progress).
  std::shared_ptr<std::atomic<bool>> Cancel;

private:
  vtkLumenLappedTexture(const vtkLumenLappedTexture&) = delete;
  void operator=(const vtkLumenLappedTexture&) = delete;
};

#endif
