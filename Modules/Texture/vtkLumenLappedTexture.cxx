#include "vtkLumenLappedTexture.h"

#include "lumenError.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkTriangleFilter.h>

#include <string>

vtkStandardNewMacro(vtkLumenLappedTexture);

vtkLumenLappedTexture::vtkLumenLappedTexture() = default;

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
  try
  {
    const lumen::texture::TriangleMesh triangles = lumen::texture::ViewTriangles(mesh, storage);
    this->UpdateProgress(0.0);
    const lumen::texture::DualGraph graph = lumen::texture::BuildDualGraph(triangles);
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
  const vtkIdType nOut = static_cast<vtkIdType>(r.PointSource.size());
  vtkNew<vtkPoints> points;
  points->SetDataType(mesh->GetPoints()->GetDataType());
  points->SetNumberOfPoints(nOut);
  vtkPointData* inPD = mesh->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  outPD->CopyTCoordsOff();
  outPD->CopyAllocate(inPD, nOut);
  for (vtkIdType i = 0; i < nOut; ++i)
  {
    points->SetPoint(i, mesh->GetPoint(r.PointSource[i]));
    outPD->CopyData(inPD, r.PointSource[i], i);
  }
  vtkNew<vtkFloatArray> tcoords;
  tcoords->SetName("TCoords");
  tcoords->SetNumberOfComponents(2);
  tcoords->SetNumberOfTuples(nOut);
  for (vtkIdType i = 0; i < nOut; ++i)
  {
    tcoords->SetTypedTuple(i, r.PointTCoords[i].data());
  }
  outPD->SetTCoords(tcoords);
  this->UpdateProgress(0.95);

  const vtkIdType nt = mesh->GetNumberOfPolys();
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfTuples(nt + 1);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfTuples(3 * nt);
  for (vtkIdType t = 0; t <= nt; ++t)
  {
    offsets->SetValue(t, 3 * t);
  }
  for (vtkIdType i = 0; i < 3 * nt; ++i)
  {
    connectivity->SetValue(i, r.CornerPoint[i]);
  }
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  output->SetPoints(points);
  output->SetPolys(polys);

  // The mesh's polys are its only cells, so cell ids match triangle ids.
  output->GetCellData()->PassData(mesh->GetCellData());
  vtkNew<vtkIdTypeArray> patchId;
  patchId->SetName("PatchId");
  patchId->SetNumberOfTuples(nt);
  vtkNew<vtkFloatArray> area;
  area->SetName("AreaDistortion");
  area->SetNumberOfTuples(nt);
  vtkNew<vtkFloatArray> angle;
  angle->SetName("AngleDistortion");
  angle->SetNumberOfTuples(nt);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    patchId->SetValue(t, r.PatchOfTriangle[t]);
    area->SetValue(t, r.AreaDistortion[t]);
    angle->SetValue(t, r.AngleDistortion[t]);
  }
  output->GetCellData()->AddArray(patchId);
  output->GetCellData()->AddArray(area);
  output->GetCellData()->AddArray(angle);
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
  os << indent << "Patches: " << this->Result.Patches.size() << "\n";
  os << indent << "Coverage: " << this->Result.Coverage() << "\n";
  os << indent << "FlippedTriangles: " << this->Result.FlippedTriangles << "\n";
}
