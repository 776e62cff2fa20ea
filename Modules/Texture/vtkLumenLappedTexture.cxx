#include "vtkLumenLappedTexture.h"

#include "lumenError.h"
#include "lumenTextureStage.h"
#include "lumenTwoHalves.h"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTriangle.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkLumenLappedTexture);

vtkLumenLappedTexture::vtkLumenLappedTexture()
  : Cancel(std::make_shared<std::atomic<bool>>(false))
{
}

void vtkLumenLappedTexture::SetAlphaMask(vtkImageData* mask)
{
  if (this->AlphaMask != mask)
  {
    this->AlphaMask = mask;
    this->Modified();
  }
}

vtkImageData* vtkLumenLappedTexture::GetAlphaMask() const
{
  return this->AlphaMask;
}

bool vtkLumenLappedTexture::SetParametersJSON(const char* text)
{
  lumen::texture::TextureStageParameters p;
  try
  {
    lumen::Json json = text ? lumen::Json::parse(text) : lumen::Json();
    // A whole run.json (it has a "source"): its section, as the single-stage commands read it.
    if (json.is_object() && json.contains("source") && json.contains("texture"))
    {
      json = json["texture"];
    }
    p = lumen::texture::TextureStageParameters::FromJson(json, "texture");
  }
  catch (const lumen::Json::exception& e)
  {
    vtkErrorMacro(<< "texture parameters: not valid JSON (" << e.what() << ")");
    return false;
  }
  catch (const lumen::Error& e)
  {
    vtkErrorMacro(<< e.what());
    return false;
  }
  this->SetPatchSize(p.PatchSize);
  this->SetTexelsPerMm(p.TexelsPerMm);
  this->SetMaxStretch(p.MaxStretch);
  this->SetSeed(p.Seed);
  this->SetTextureWidth(p.TextureSize);
  this->SetTextureHeight(p.TextureSize);
  return true;
}

std::string vtkLumenLappedTexture::GetParametersJSON()
{
  lumen::texture::TextureStageParameters p;
  p.PatchSize = this->PatchSize;
  p.TexelsPerMm = this->TexelsPerMm;
  p.MaxStretch = this->MaxStretch;
  p.Seed = this->Seed;
  p.TextureSize = std::max(this->TextureWidth, this->TextureHeight);
  return p.ToJson().dump(2);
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

bool vtkLumenLappedTexture::IsAborted() const
{
  return this->Cancel->load();
}

void vtkLumenLappedTexture::SetAbortExecute(vtkTypeBool abort)
{
  // The flag the mapping's threads look at, set first: this may be called from another thread.
  this->Cancel->store(abort != 0);
  this->Superclass::SetAbortExecute(abort);
}

namespace
{
// How many points or cells the output loops make between two looks at the abort flag.
constexpr vtkIdType OutputChunk = 16384;
} // namespace

bool vtkLumenLappedTexture::CheckAlphaMask()
{
  if (!this->AlphaMask)
  {
    return true;
  }
  int dims[3];
  this->AlphaMask->GetDimensions(dims);
  if (this->AlphaMask->GetScalarType() != VTK_UNSIGNED_CHAR ||
    this->AlphaMask->GetNumberOfScalarComponents() < 1 ||
    this->AlphaMask->GetNumberOfScalarComponents() == 3 || !this->AlphaMask->GetScalarPointer())
  {
    vtkErrorMacro("the alpha mask must be an unsigned char image with an alpha (1, 2 or 4 "
                  "components)");
    return false;
  }
  if (dims[0] != this->TextureWidth || dims[1] != this->TextureHeight)
  {
    vtkErrorMacro("the alpha mask is "
      << dims[0] << " x " << dims[1] << " texels but the texture is " << this->TextureWidth << " x "
      << this->TextureHeight);
    return false;
  }
  return true;
}

void vtkLumenLappedTexture::RunInnerFilter(vtkAlgorithm* inner, double begin, double end)
{
  // The inner filter's progress becomes this filter's [begin, end]; this filter's abort is
  // passed on to it at its next progress event.
  struct Context
  {
    vtkLumenLappedTexture* Self;
    vtkAlgorithm* Inner;
    double Begin, End;
  } context{ this, inner, begin, end };
  vtkNew<vtkCallbackCommand> forward;
  forward->SetClientData(&context);
  forward->SetCallback(
    [](vtkObject*, unsigned long, void* data, void*)
    {
      auto* c = static_cast<Context*>(data);
      if (c->Self->IsAborted())
      {
        c->Inner->SetAbortExecute(1);
        return;
      }
      c->Self->UpdateProgress(c->Begin + (c->End - c->Begin) * c->Inner->GetProgress());
    });
  inner->AddObserver(vtkCommand::ProgressEvent, forward);
  inner->Update();
  inner->RemoveObserver(forward);
}

vtkSmartPointer<vtkPolyData> vtkLumenLappedTexture::PrepareTriangles(vtkPolyData* input)
{
  vtkSmartPointer<vtkPolyData> mesh = input;
  vtkCellArray* polys = input->GetPolys();
  bool allTriangles = input->GetNumberOfLines() == 0 && input->GetNumberOfVerts() == 0 &&
    input->GetNumberOfStrips() == 0 &&
    polys->GetNumberOfConnectivityIds() == 3 * polys->GetNumberOfCells();
  const vtkIdType nc = polys->GetNumberOfCells();
  for (vtkIdType c = 0; allTriangles && c < nc; ++c)
  {
    if (c % OutputChunk == 0)
    {
      if (this->IsAborted())
      {
        return nullptr;
      }
      this->UpdateProgress(0.01 * static_cast<double>(c) / static_cast<double>(nc));
    }
    allTriangles = polys->GetCellSize(c) == 3;
  }
  if (!allTriangles)
  {
    vtkNew<vtkTriangleFilter> triangulate;
    triangulate->SetInputData(input);
    triangulate->PassLinesOff();
    triangulate->PassVertsOff();
    this->RunInnerFilter(triangulate, 0.01, 0.02);
    mesh = triangulate->GetOutput();
  }
  if (this->IsAborted())
  {
    return nullptr;
  }
  if (this->IsAborted())
  {
    return nullptr;
  }
  return mesh->GetPointData()->GetNormals() ? mesh : this->AddPointNormals(mesh);
}

vtkSmartPointer<vtkPolyData> vtkLumenLappedTexture::AddPointNormals(vtkPolyData* mesh)
{
  // What vtkPolyDataNormals computes with splitting and consistency off (each point's normal
  // the normalised sum of its triangles' unit normals), here because that filter reports
  // progress and looks at its abort flag only a few times in seconds of work on a mesh of
  // millions of triangles.
  const vtkIdType np = mesh->GetNumberOfPoints();
  const vtkIdType nt = mesh->GetNumberOfPolys();
  std::vector<double> sum;
  try
  {
    lumen::Progress progress(
      [this](double f, const std::string&) { this->UpdateProgress(f); }, this->Cancel);
    lumen::mesh::detail::ResizeInSteps(sum, 3 * static_cast<size_t>(np), progress, 0.02);
  }
  catch (const lumen::CancelledError&)
  {
    return nullptr;
  }
  vtkPoints* points = mesh->GetPoints();
  vtkCellArray* polys = mesh->GetPolys();
  vtkNew<vtkIdList> ids;
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (t % OutputChunk == 0)
    {
      if (this->IsAborted())
      {
        return nullptr;
      }
      this->UpdateProgress(0.02 + 0.025 * static_cast<double>(t) / static_cast<double>(nt));
    }
    polys->GetCellAtId(t, ids);
    double p[3][3];
    for (int k = 0; k < 3; ++k)
    {
      points->GetPoint(ids->GetId(k), p[k]);
    }
    double n[3];
    vtkTriangle::ComputeNormal(p[0], p[1], p[2], n);
    for (int k = 0; k < 3; ++k)
    {
      double* s = &sum[3 * static_cast<size_t>(ids->GetId(k))];
      s[0] += n[0];
      s[1] += n[1];
      s[2] += n[2];
    }
  }
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(np);
  for (vtkIdType v = 0; v < np; ++v)
  {
    if (v % OutputChunk == 0)
    {
      if (this->IsAborted())
      {
        return nullptr;
      }
      this->UpdateProgress(0.045 + 0.005 * static_cast<double>(v) / static_cast<double>(np));
    }
    double* s = &sum[3 * static_cast<size_t>(v)];
    vtkMath::Normalize(s);
    normals->SetTuple(v, s);
  }
  auto withNormals = vtkSmartPointer<vtkPolyData>::New();
  withNormals->ShallowCopy(mesh);
  withNormals->GetPointData()->SetNormals(normals);
  this->UpdateProgress(0.05);
  return withNormals;
}

int vtkLumenLappedTexture::MapTriangles(
  vtkPolyData* mesh, const double* coordinates, lumen::texture::SplotchLayers& layers)
{
  std::vector<vtkIdType> storage;
  // The mapping's share of this filter's progress; its cancel flag is the abort flag.
  lumen::Progress progress(
    [this](double f, const std::string&) { this->UpdateProgress(f); }, this->Cancel);
  try
  {
    const lumen::mesh::TriangleMesh triangles =
      lumen::mesh::ViewTriangles(mesh, storage, progress.Sub(0.05, 0.06));
    const lumen::mesh::DualGraph graph =
      lumen::mesh::BuildDualGraph(triangles, progress.Sub(0.06, 0.15));
    if (!graph.NonManifoldEdges.empty())
    {
      vtkWarningMacro(<< graph.NonManifoldEdges.size()
                      << " non-manifold edges (three or more triangles): patches stop there");
    }
    const double mapped = this->AlphaMask ? 0.8 : 0.9;
    this->Result = lumen::texture::ComputeLappedTexture(
      coordinates, triangles, graph, this->GetParameters(), progress.Sub(0.15, mapped));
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
      layers = lumen::texture::ComputeSplotchLayers(coordinates, triangles, graph, this->Result,
        this->GetParameters(), outer, progress.Sub(mapped, 0.9));
    }
  }
  catch (const lumen::CancelledError&)
  {
    return -1;
  }
  catch (const lumen::Error& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

bool vtkLumenLappedTexture::FillPoints(
  vtkPolyData* mesh, const lumen::texture::SplotchLayers& layers, vtkPolyData* output)
{
  // One point per (patch, vertex), copying the input vertex's point data.
  const lumen::texture::LappedTextureResult& r = this->Result;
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
  vtkNew<vtkFloatArray> tcoords;
  tcoords->SetName("TCoords");
  tcoords->SetNumberOfComponents(2);
  tcoords->SetNumberOfTuples(nOut);
  for (vtkIdType chunk = 0; chunk < nOut; chunk += OutputChunk)
  {
    if (this->IsAborted())
    {
      return false;
    }
    this->UpdateProgress(0.9 + 0.04 * static_cast<double>(chunk) / static_cast<double>(nOut));
    for (vtkIdType i = chunk; i < std::min(nOut, chunk + OutputChunk); ++i)
    {
      points->SetPoint(i, mesh->GetPoint(source(i)));
      outPD->CopyData(inPD, source(i), i);
      tcoords->SetTypedTuple(
        i, i < nBase ? r.PointTCoords[i].data() : layers.PointTCoords[i - nBase].data());
    }
  }
  outPD->SetTCoords(tcoords);
  if (this->AlphaMask)
  {
    vtkNew<vtkFloatArray> alpha;
    alpha->SetName("SplotchAlpha");
    alpha->SetNumberOfTuples(nOut);
    for (vtkIdType i = 0; i < nOut; ++i)
    {
      if (i % OutputChunk == 0)
      {
        if (this->IsAborted())
        {
          return false;
        }
        this->UpdateProgress(0.94 + 0.01 * static_cast<double>(i) / static_cast<double>(nOut));
      }
      const float* uv = tcoords->GetPointer(2 * i);
      alpha->SetValue(i, static_cast<float>(SampleAlpha(this->AlphaMask, uv[0], uv[1])));
    }
    outPD->AddArray(alpha);
  }
  output->SetPoints(points);
  return true;
}

bool vtkLumenLappedTexture::FillCells(
  vtkPolyData* mesh, const lumen::texture::SplotchLayers& layers, vtkPolyData* output)
{
  const lumen::texture::LappedTextureResult& r = this->Result;
  const vtkIdType nt = mesh->GetNumberOfPolys();
  const vtkIdType nOverlay = static_cast<vtkIdType>(layers.Triangle.size());
  const vtkIdType nCells = nt + nOverlay;
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfTuples(nCells + 1);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfTuples(3 * nCells);
  for (vtkIdType chunk = 0; chunk < nCells; chunk += OutputChunk)
  {
    if (this->IsAborted())
    {
      return false;
    }
    this->UpdateProgress(0.95 + 0.02 * static_cast<double>(chunk) / static_cast<double>(nCells));
    for (vtkIdType c = chunk; c < std::min(nCells, chunk + OutputChunk); ++c)
    {
      offsets->SetValue(c, 3 * c);
      const std::int32_t* corner = c < nt ? &r.CornerPoint[3 * c] : nullptr;
      for (int k = 0; k < 3; ++k)
      {
        connectivity->SetValue(
          3 * c + k, corner ? corner[k] : layers.CornerPoint[3 * (c - nt) + k]);
      }
    }
  }
  offsets->SetValue(nCells, 3 * nCells);
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  output->SetPolys(polys);

  // The mesh's polys are its only cells, so cell ids match triangle ids; an overlay cell copies
  // the data of the triangle it repeats.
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
      if (c % OutputChunk == 0)
      {
        if (this->IsAborted())
        {
          return false;
        }
        this->UpdateProgress(0.97 + 0.01 * static_cast<double>(c) / static_cast<double>(nCells));
      }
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
    if (c % OutputChunk == 0)
    {
      if (this->IsAborted())
      {
        return false;
      }
      this->UpdateProgress(0.98 + 0.02 * static_cast<double>(c) / static_cast<double>(nCells));
    }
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
  return true;
}

int vtkLumenLappedTexture::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  this->Result = lumen::texture::LappedTextureResult();
  this->NumberOfOverlayCells = 0;
  // An abort leaves the output empty and reports success, as VTK's filters do.
  auto aborted = [this, output]()
  {
    output->Initialize();
    this->Result = lumen::texture::LappedTextureResult();
    this->NumberOfOverlayCells = 0;
    return 1;
  };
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
  if (!this->CheckAlphaMask())
  {
    return 0;
  }
  // Triangles only, with point normals for smooth shading across the duplicated vertices.
  vtkSmartPointer<vtkPolyData> mesh = this->PrepareTriangles(input);
  if (!mesh)
  {
    return aborted();
  }
  // The mapping reads the points as doubles: those of the mesh when they are.
  vtkSmartPointer<vtkDoubleArray> coordinates =
    vtkDoubleArray::SafeDownCast(mesh->GetPoints()->GetData());
  if (!coordinates || coordinates->GetNumberOfComponents() != 3)
  {
    coordinates = vtkSmartPointer<vtkDoubleArray>::New();
    coordinates->DeepCopy(mesh->GetPoints()->GetData());
  }
  lumen::texture::SplotchLayers layers;
  const int mapped = this->MapTriangles(mesh, coordinates->GetPointer(0), layers);
  if (mapped <= 0)
  {
    return mapped < 0 ? aborted() : 0;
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
  if (!this->FillPoints(mesh, layers, output) || !this->FillCells(mesh, layers, output))
  {
    return aborted();
  }
  this->NumberOfOverlayCells = static_cast<vtkIdType>(layers.Triangle.size());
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
