#include "vtkLumenLappedTexture.h"

#include "lumenError.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <string>

vtkStandardNewMacro(vtkLumenLappedTexture);

vtkLumenLappedTexture::vtkLumenLappedTexture() = default;

void vtkLumenLappedTexture::SetAlphaMask(vtkImageData* mask)
{
  if (this->AlphaMask != mask)
  {
    this->AlphaMask = mask;
    this->Modified();
  }
}

namespace
{
// The mask's alpha at texture coordinates (u, v), bilinear, repeating like vtkTexture.
double SampleAlpha(vtkImageData* mask, double u, double v)
{
  int dims[3];
  mask->GetDimensions(dims);
  const int nc = mask->GetNumberOfScalarComponents();
  const auto* data = static_cast<const unsigned char*>(mask->GetScalarPointer());
  auto at = [&](int x, int y)
  {
    x = ((x % dims[0]) + dims[0]) % dims[0];
    y = ((y % dims[1]) + dims[1]) % dims[1];
    return data[(static_cast<size_t>(y) * dims[0] + x) * nc + nc - 1] / 255.0;
  };
  const double x = u * dims[0] - 0.5, y = v * dims[1] - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const double ax = x - fx, ay = y - fy;
  return (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) +
    ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
}
} // namespace

lumen::texture::LappedTextureParameters vtkLumenLappedTexture::GetParameters() const
{
  lumen::texture::LappedTextureParameters p;
  p.PatchSize = this->PatchSize;
  p.TexelsPerMm = this->TexelsPerMm;
  p.TextureWidth = this->TextureWidth;
  p.TextureHeight = this->TextureHeight;
  p.MaxStretch = this->MaxStretch;
  p.CheckOverlap = this->CheckOverlap;
  p.RandomRotation = this->RandomRotation;
  p.Seed = this->Seed;
  return p;
}

int vtkLumenLappedTexture::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  this->Result = lumen::texture::LappedTextureResult();
  this->NumberOfOverlayCells = 0;
  if (!input || input->GetNumberOfPoints() == 0)
  {
    return 1;
  }
  if (!input->GetPolys() || input->GetPolys()->GetNumberOfCells() == 0)
  {
    vtkErrorMacro(
      "input has " << input->GetNumberOfPoints() << " points but no polygons to texture");
    return 0;
  }

  if (this->AlphaMask)
  {
    int dims[3];
    this->AlphaMask->GetDimensions(dims);
    if (this->AlphaMask->GetScalarType() != VTK_UNSIGNED_CHAR ||
      this->AlphaMask->GetNumberOfScalarComponents() < 1 ||
      this->AlphaMask->GetNumberOfScalarComponents() == 3 || !this->AlphaMask->GetScalarPointer())
    {
      vtkErrorMacro("the alpha mask must be an unsigned char image with an alpha (1, 2 or 4 "
                    "components)");
      return 0;
    }
    if (dims[0] != this->TextureWidth || dims[1] != this->TextureHeight)
    {
      vtkErrorMacro("the alpha mask is " << dims[0] << " x " << dims[1]
                                         << " texels but the texture is " << this->TextureWidth
                                         << " x " << this->TextureHeight);
      return 0;
    }
  }

  // Triangles only, with point normals for smooth shading across the duplicated vertices.
  vtkSmartPointer<vtkPolyData> mesh = input;
  bool allTriangles = input->GetNumberOfLines() == 0 && input->GetNumberOfVerts() == 0 &&
    input->GetNumberOfStrips() == 0 &&
    input->GetPolys()->GetNumberOfConnectivityIds() == 3 * input->GetPolys()->GetNumberOfCells();
  for (vtkIdType c = 0; allTriangles && c < input->GetPolys()->GetNumberOfCells(); ++c)
  {
    allTriangles = input->GetPolys()->GetCellSize(c) == 3;
  }
  if (!allTriangles)
  {
    vtkNew<vtkTriangleFilter> triangulate;
    triangulate->SetInputData(input);
    triangulate->PassLinesOff();
    triangulate->PassVertsOff();
    triangulate->Update();
    mesh = triangulate->GetOutput();
  }
  if (!mesh->GetPointData()->GetNormals())
  {
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputData(mesh);
    normals->SplittingOff();
    normals->ConsistencyOff();
    normals->ComputePointNormalsOn();
    normals->ComputeCellNormalsOff();
    normals->Update();
    mesh = normals->GetOutput();
  }

  vtkNew<vtkDoubleArray> coordinates;
  coordinates->DeepCopy(mesh->GetPoints()->GetData());
  std::vector<vtkIdType> storage;
  lumen::texture::SplotchLayers layers;
  try
  {
    const lumen::mesh::TriangleMesh triangles = lumen::mesh::ViewTriangles(mesh, storage);
    this->UpdateProgress(0.0);
    const lumen::mesh::DualGraph graph = lumen::mesh::BuildDualGraph(triangles);
    if (!graph.NonManifoldEdges.empty())
    {
      vtkWarningMacro(<< graph.NonManifoldEdges.size()
                      << " non-manifold edges (three or more triangles): patches stop there");
    }
    this->UpdateProgress(0.1);
    lumen::Progress progress(
      [this](double f, const std::string&) { this->UpdateProgress(0.1 + 0.8 * f); });
    this->Result = lumen::texture::ComputeLappedTexture(
      coordinates->GetPointer(0), triangles, graph, this->GetParameters(), progress);
    if (this->AlphaMask)
    {
      const double outer =
        0.5 * std::min(this->TextureWidth, this->TextureHeight) / this->TexelsPerMm;
      if (outer <= 0.5 * this->PatchSize)
      {
        vtkWarningMacro("no room for splotches: the texture square covers "
          << 2.0 * outer << " mm of surface, not more than the patch size " << this->PatchSize
          << " mm (lower texels_per_mm or patch_size)");
      }
      layers = lumen::texture::ComputeSplotchLayers(
        coordinates->GetPointer(0), triangles, graph, this->Result, this->GetParameters(), outer);
    }
  }
  catch (const lumen::ParameterError& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  catch (const lumen::Error& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  const lumen::texture::LappedTextureResult& r = this->Result;
  if (r.DegenerateTriangles > 0)
  {
    vtkWarningMacro(<< r.DegenerateTriangles
                    << " degenerate triangles (zero area or a repeated vertex): each gets a "
                       "patch of its own");
  }
  if (r.CoveredTriangles != mesh->GetNumberOfPolys())
  {
    vtkErrorMacro(<< (mesh->GetNumberOfPolys() - r.CoveredTriangles) << " of "
                  << mesh->GetNumberOfPolys() << " triangles got no valid texture coordinates");
    return 0;
  }

  // Points: one per (patch, vertex), copying the input vertex's point data.
  const vtkIdType nBase = static_cast<vtkIdType>(r.PointSource.size());
  const vtkIdType nOut = nBase + static_cast<vtkIdType>(layers.PointSource.size());
  auto source = [&](vtkIdType i)
  { return i < nBase ? r.PointSource[i] : layers.PointSource[i - nBase]; };
  vtkNew<vtkPoints> points;
  points->SetDataType(mesh->GetPoints()->GetDataType());
  points->SetNumberOfPoints(nOut);
  vtkPointData* inPD = mesh->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  outPD->CopyTCoordsOff();
  outPD->CopyAllocate(inPD, nOut);
  for (vtkIdType i = 0; i < nOut; ++i)
  {
    points->SetPoint(i, mesh->GetPoint(source(i)));
    outPD->CopyData(inPD, source(i), i);
  }
  vtkNew<vtkFloatArray> tcoords;
  tcoords->SetName("TCoords");
  tcoords->SetNumberOfComponents(2);
  tcoords->SetNumberOfTuples(nOut);
  for (vtkIdType i = 0; i < nOut; ++i)
  {
    tcoords->SetTypedTuple(
      i, i < nBase ? r.PointTCoords[i].data() : layers.PointTCoords[i - nBase].data());
  }
  outPD->SetTCoords(tcoords);
  if (this->AlphaMask)
  {
    vtkNew<vtkFloatArray> alpha;
    alpha->SetName("SplotchAlpha");
    alpha->SetNumberOfTuples(nOut);
    for (vtkIdType i = 0; i < nOut; ++i)
    {
      const float* uv = tcoords->GetPointer(2 * i);
      alpha->SetValue(i, static_cast<float>(SampleAlpha(this->AlphaMask, uv[0], uv[1])));
    }
    outPD->AddArray(alpha);
  }
  this->UpdateProgress(0.95);

  const vtkIdType nt = mesh->GetNumberOfPolys();
  const vtkIdType nOverlay = static_cast<vtkIdType>(layers.Triangle.size());
  const vtkIdType nCells = nt + nOverlay;
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfTuples(nCells + 1);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfTuples(3 * nCells);
  for (vtkIdType t = 0; t <= nCells; ++t)
  {
    offsets->SetValue(t, 3 * t);
  }
  for (vtkIdType i = 0; i < 3 * nt; ++i)
  {
    connectivity->SetValue(i, r.CornerPoint[i]);
  }
  for (vtkIdType i = 0; i < 3 * nOverlay; ++i)
  {
    connectivity->SetValue(3 * nt + i, layers.CornerPoint[i]);
  }
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  output->SetPoints(points);
  output->SetPolys(polys);

  // The mesh's polys are its only cells, so cell ids match triangle ids; an overlay cell copies
  // the data of the triangle it repeats.
  this->NumberOfOverlayCells = nOverlay;
  vtkCellData* outCD = output->GetCellData();
  if (nOverlay == 0)
  {
    outCD->PassData(mesh->GetCellData());
  }
  else
  {
    outCD->CopyAllocate(mesh->GetCellData(), nCells);
    for (vtkIdType c = 0; c < nCells; ++c)
    {
      outCD->CopyData(mesh->GetCellData(), c < nt ? c : layers.Triangle[c - nt], c);
    }
  }
  vtkNew<vtkIdTypeArray> patchId;
  patchId->SetName("PatchId");
  patchId->SetNumberOfTuples(nCells);
  vtkNew<vtkFloatArray> area;
  area->SetName("AreaDistortion");
  area->SetNumberOfTuples(nCells);
  vtkNew<vtkFloatArray> angle;
  angle->SetName("AngleDistortion");
  angle->SetNumberOfTuples(nCells);
  for (vtkIdType c = 0; c < nCells; ++c)
  {
    const vtkIdType t = c < nt ? c : layers.Triangle[c - nt];
    patchId->SetValue(c, c < nt ? r.PatchOfTriangle[t] : layers.Patch[c - nt]);
    area->SetValue(c, r.AreaDistortion[t]);
    angle->SetValue(c, r.AngleDistortion[t]);
  }
  outCD->AddArray(patchId);
  outCD->AddArray(area);
  outCD->AddArray(angle);
  if (this->AlphaMask)
  {
    vtkNew<vtkUnsignedCharArray> layer;
    layer->SetName("Layer");
    layer->SetNumberOfTuples(nCells);
    for (vtkIdType c = 0; c < nCells; ++c)
    {
      layer->SetValue(c, c < nt ? 0 : 1);
    }
    outCD->AddArray(layer);
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkLumenLappedTexture::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PatchSize: " << this->PatchSize << "\n";
  os << indent << "TexelsPerMm: " << this->TexelsPerMm << "\n";
  os << indent << "TextureWidth: " << this->TextureWidth << "\n";
  os << indent << "TextureHeight: " << this->TextureHeight << "\n";
  os << indent << "MaxStretch: " << this->MaxStretch << "\n";
  os << indent << "CheckOverlap: " << (this->CheckOverlap ? "On" : "Off") << "\n";
  os << indent << "RandomRotation: " << (this->RandomRotation ? "On" : "Off") << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "AlphaMask: " << (this->AlphaMask ? "set" : "none") << "\n";
  os << indent << "OverlayCells: " << this->NumberOfOverlayCells << "\n";
  os << indent << "Patches: " << this->Result.Patches.size() << "\n";
  os << indent << "Coverage: " << this->Result.Coverage() << "\n";
  os << indent << "FlippedTriangles: " << this->Result.FlippedTriangles << "\n";
}
