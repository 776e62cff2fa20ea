#include "lumenLappedTextureActors.h"

#include "lumenError.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkTexture.h>

#include <string>

namespace lumen
{
namespace rendering
{
namespace
{

// The cells of `textured` whose Layer is `value`, on the same points.
vtkSmartPointer<vtkPolyData> ExtractLayer(vtkPolyData* textured, vtkDataArray* layer, int value)
{
  auto part = vtkSmartPointer<vtkPolyData>::New();
  part->SetPoints(textured->GetPoints());
  part->GetPointData()->ShallowCopy(textured->GetPointData());
  vtkCellArray* polys = textured->GetPolys();
  vtkNew<vtkCellArray> kept;
  // Polygons are the textured mesh's only cells, so cell ids are polygon ids.
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
  {
    if (static_cast<int>(layer->GetComponent(c, 0)) == value)
    {
      vtkIdType size;
      const vtkIdType* ids;
      polys->GetCellAtId(c, size, ids);
      kept->InsertNextCell(size, ids);
    }
  }
  part->SetPolys(kept);
  return part;
}

vtkSmartPointer<vtkActor> MakeActor(vtkPolyData* mesh, vtkImageData* image)
{
  vtkNew<vtkTexture> texture;
  texture->SetInputData(image);
  texture->InterpolateOn();
  texture->RepeatOn();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(mesh);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetTexture(texture);
  actor->GetProperty()->SetColor(1.0, 1.0, 1.0);
  return actor;
}

vtkSmartPointer<vtkImageData> Components(vtkImageData* image, int count)
{
  int dims[3];
  image->GetDimensions(dims);
  const int nc = image->GetNumberOfScalarComponents();
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetDimensions(dims);
  out->AllocateScalars(VTK_UNSIGNED_CHAR, count);
  const auto* in = static_cast<const unsigned char*>(image->GetScalarPointer());
  auto* o = static_cast<unsigned char*>(out->GetScalarPointer());
  const size_t n = static_cast<size_t>(dims[0]) * dims[1] * dims[2];
  // Components the image lacks (the alpha of an RGB texture) are opaque.
  for (size_t i = 0; i < n; ++i)
  {
    for (int k = 0; k < count; ++k)
    {
      o[count * i + k] = k < nc ? in[nc * i + k] : 255;
    }
  }
  return out;
}

void CheckUnsignedChar(vtkImageData* image, const char* what)
{
  if (!image || !image->GetPointData()->GetScalars() || image->GetScalarType() != VTK_UNSIGNED_CHAR)
  {
    throw lumen::Error(std::string(what) + " must be an unsigned char image");
  }
}

} // namespace

vtkSmartPointer<vtkImageData> CombineTextureAndMask(vtkImageData* rgb, vtkImageData* mask)
{
  CheckUnsignedChar(rgb, "the texture");
  CheckUnsignedChar(mask, "the alpha mask");
  if (rgb->GetNumberOfScalarComponents() < 3)
  {
    throw lumen::Error("the texture must be RGB or RGBA");
  }
  int a[3], b[3];
  rgb->GetDimensions(a);
  mask->GetDimensions(b);
  if (a[0] != b[0] || a[1] != b[1] || a[2] != b[2])
  {
    throw lumen::Error("the alpha mask is " + std::to_string(b[0]) + " x " + std::to_string(b[1]) +
      " texels but the texture is " + std::to_string(a[0]) + " x " + std::to_string(a[1]));
  }
  auto out = Components(rgb, 4);
  const int nc = mask->GetNumberOfScalarComponents();
  const auto* m = static_cast<const unsigned char*>(mask->GetScalarPointer());
  auto* o = static_cast<unsigned char*>(out->GetScalarPointer());
  const size_t n = static_cast<size_t>(a[0]) * a[1] * a[2];
  for (size_t i = 0; i < n; ++i)
  {
    o[4 * i + 3] = m[nc * i + nc - 1];
  }
  return out;
}

std::vector<vtkSmartPointer<vtkActor>> MakeLappedTextureActors(
  vtkPolyData* textured, vtkImageData* texture)
{
  CheckUnsignedChar(texture, "the texture");
  if (!textured || !textured->GetPointData()->GetTCoords())
  {
    throw lumen::Error("the mesh has no texture coordinates (run the lapped texture first)");
  }
  const int nc = texture->GetNumberOfScalarComponents();
  vtkDataArray* layer = textured->GetCellData()->GetArray("Layer");
  if (!layer)
  {
    return { MakeActor(textured, texture) };
  }
  if (nc != 4)
  {
    throw lumen::Error("the mesh has splotch overlays but the texture has no alpha channel");
  }
  if (layer->GetNumberOfTuples() != textured->GetNumberOfPolys() ||
    textured->GetNumberOfCells() != textured->GetNumberOfPolys())
  {
    throw lumen::Error("the mesh's Layer array does not match its triangles");
  }
  auto base = MakeActor(ExtractLayer(textured, layer, 0), Components(texture, 3));
  auto overlayMesh = ExtractLayer(textured, layer, 1);
  auto overlay = MakeActor(overlayMesh, texture);
  auto* mapper = vtkPolyDataMapper::SafeDownCast(overlay->GetMapper());
  mapper->SetRelativeCoincidentTopologyPolygonOffsetParameters(-2.0, -2.0);
  return { base, overlay };
}

} // namespace rendering
} // namespace lumen
