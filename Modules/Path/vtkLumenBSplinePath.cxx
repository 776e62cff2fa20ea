#include "vtkLumenBSplinePath.h"

#include "lumenBSpline.h"
#include "lumenClearance.h"
#include "lumenError.h"
#include "lumenPathRefinement.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkLumenBSplinePath);

namespace
{
/// The rotation-minimising frames of the curve at the samples: positions, unit tangents
/// (the chord to the previous sample where the derivative vanishes) and normals.
void SampleFrames(const lumen::path::BSplineCurve& curve, const std::vector<double>& sampleU,
  lumen::path::PointMatrix& positions, lumen::path::PointMatrix& tangents,
  lumen::path::PointMatrix& normals)
{
  const Eigen::Index m = static_cast<Eigen::Index>(sampleU.size());
  positions.resize(m, 3);
  tangents.resize(m, 3);
  for (Eigen::Index k = 0; k < m; ++k)
  {
    Eigen::Vector3d x;
    Eigen::Vector3d dx;
    lumen::path::EvaluateWithDerivative(curve, sampleU[static_cast<size_t>(k)], x, dx);
    positions.row(k) = x.transpose();
    if (dx.norm() == 0.0 && k > 0)
    {
      dx = (positions.row(k) - positions.row(k - 1)).transpose();
    }
    tangents.row(k) = dx.normalized().transpose();
  }
  lumen::path::RotationMinimizingFrames(positions, tangents, normals);
}

/// The path's polyline and point data: "ArcLength", "Tangent", "Normal" (the normals),
/// "Binormal", and "Radius" with radii, "Clearance" and "Inside" with a clearance check.
void WritePath(const lumen::path::BSplineCurve& curve, const lumen::path::PathSamples& samples,
  bool withRadius, bool withClearance, vtkPolyData* output)
{
  lumen::path::PointMatrix positions;
  lumen::path::PointMatrix tangents;
  lumen::path::PointMatrix normals;
  SampleFrames(curve, samples.U, positions, tangents, normals);
  const Eigen::Index m = positions.rows();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(m);
  const auto makeArray = [](const char* name, int components)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(components);
    return vtkSmartPointer<vtkDoubleArray>(a);
  };
  auto arc = makeArray("ArcLength", 1);
  auto tangent = makeArray("Tangent", 3);
  auto normal = makeArray("Normal", 3);
  auto binormal = makeArray("Binormal", 3);
  auto radiusArray = makeArray("Radius", 1);
  auto clearanceArray = makeArray("Clearance", 1);
  vtkNew<vtkUnsignedCharArray> insideArray;
  insideArray->SetName("Inside");
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(m);
  for (Eigen::Index k = 0; k < m; ++k)
  {
    const size_t ks = static_cast<size_t>(k);
    points->SetPoint(k, positions(k, 0), positions(k, 1), positions(k, 2));
    arc->InsertNextValue(samples.ArcLengths[ks]);
    const Eigen::Vector3d t = tangents.row(k).transpose();
    const Eigen::Vector3d nn = normals.row(k).transpose();
    const Eigen::Vector3d b = t.cross(nn);
    tangent->InsertNextTuple(t.data());
    normal->InsertNextTuple(nn.data());
    binormal->InsertNextTuple(b.data());
    radiusArray->InsertNextValue(samples.Radius[ks]);
    clearanceArray->InsertNextValue(samples.Clearance[ks]);
    insideArray->InsertNextValue(samples.Clearance[ks] > 0.0 ? 1 : 0);
    lines->InsertCellPoint(k);
  }
  output->SetPoints(points);
  output->SetLines(lines);
  output->GetPointData()->AddArray(arc);
  output->GetPointData()->AddArray(tangent);
  output->GetPointData()->SetNormals(normal);
  output->GetPointData()->AddArray(binormal);
  if (withRadius)
  {
    output->GetPointData()->AddArray(radiusArray);
  }
  if (withClearance)
  {
    output->GetPointData()->AddArray(clearanceArray);
    output->GetPointData()->AddArray(insideArray);
  }
}
/// What the fit and the refinement did, for GetRefinementReport().
std::string ReportText(
  int degree, const lumen::path::RefinedPath& refined, int centroids, bool checked)
{
  std::ostringstream report;
  report.precision(3);
  report << "degree " << degree << ", " << refined.Controls << " control points, " << centroids
         << " centroids";
  if (checked)
  {
    report << "; " << refined.Rounds << " refinement rounds (" << refined.KnotsInserted
           << " knots inserted, " << refined.WeightsRaised << " centroid weights raised); minimum "
           << "clearance " << refined.Samples.MinimumRatio << " x local radius at "
           << refined.Samples.WorstArc << " mm, " << refined.Samples.Outside << " samples outside";
    if (refined.KeptRound >= 0)
    {
      report << "; kept round " << refined.KeptRound
             << (refined.Diverged ? " (the next fit ran away from the centroids)"
                                  : " (later rounds did not do better)");
    }
  }
  return report.str();
}
} // namespace

vtkLumenBSplinePath::vtkLumenBSplinePath()
{
  this->SetNumberOfInputPorts(2);
}

void vtkLumenBSplinePath::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Degree: " << this->Degree << "\n";
  os << indent << "NumberOfControlPoints: " << this->NumberOfControlPoints << "\n";
  os << indent << "Step: " << this->Step << "\n";
  os << indent << "MinimumClearanceRatio: " << this->MinimumClearanceRatio << "\n";
  os << indent << "MaximumNumberOfRefinements: " << this->MaximumNumberOfRefinements << "\n";
  os << indent << "AllowOutside: " << this->AllowOutside << "\n";
  os << indent << "Strict: " << this->Strict << "\n";
  os << indent << "Refinements: " << this->Refinements << "\n";
  os << indent << "ControlPointsUsed: " << this->ControlPointsUsed << "\n";
  os << indent << "MinimumRatio: " << this->MinimumRatio << "\n";
  os << indent << "SamplesOutside: " << this->SamplesOutside << "\n";
  os << indent << "RefinementReport: " << this->RefinementReport << "\n";
  os << indent << "Clearance: " << (this->Clearance ? "shared" : "(built per update)") << "\n";
}

void vtkLumenBSplinePath::SetClearance(std::shared_ptr<const lumen::path::LumenClearance> clearance)
{
  if (this->Clearance != clearance)
  {
    this->Clearance = std::move(clearance);
    this->Modified();
  }
}

int vtkLumenBSplinePath::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int vtkLumenBSplinePath::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  using lumen::path::PointMatrix;
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0]);
  vtkPolyData* surface = vtkPolyData::GetData(inputVector[1]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  this->Refinements = 0;
  this->ControlPointsUsed = 0;
  this->MinimumRatio = 0.0;
  this->SamplesOutside = 0;
  this->RefinementReport.clear();
  if (!input || input->GetNumberOfPoints() == 0)
  {
    return 1;
  }
  const int n = static_cast<int>(input->GetNumberOfPoints());
  const int p = this->Degree;
  if (n < p + 1)
  {
    vtkErrorMacro(
      "a degree " << p << " B-spline needs at least " << p + 1 << " centroids, got " << n);
    return 0;
  }
  if (this->NumberOfControlPoints > n)
  {
    vtkErrorMacro("NumberOfControlPoints "
      << this->NumberOfControlPoints << " is more than the number of centroids (" << n << ")");
    return 0;
  }
  int controls =
    this->NumberOfControlPoints > 0 ? this->NumberOfControlPoints : std::max(p + 1, (n + 2) / 3);
  controls = std::max(controls, p + 1);

  // Progress for the maths; an abort (VTK 9.1 has no CheckAbort) stops it by CancelledError.
  const lumen::Progress progress(
    [this](double fraction, const std::string&)
    {
      if (this->GetAbortExecute())
      {
        throw lumen::CancelledError();
      }
      this->UpdateProgress(fraction);
    });
  try
  {
    PointMatrix data(n, 3);
    for (int i = 0; i < n; ++i)
    {
      double x[3];
      input->GetPoint(i, x);
      data.row(i) << x[0], x[1], x[2];
    }
    const std::vector<double> parameters = lumen::path::ChordLengthParameters(data);

    std::shared_ptr<const lumen::path::LumenClearance> clearance;
    lumen::path::ClearanceFunction clearanceOf;
    if (surface && surface->GetNumberOfPolys() > 0)
    {
      clearance =
        this->Clearance ? this->Clearance : std::make_shared<lumen::path::LumenClearance>(surface);
      clearanceOf = [&clearance](const Eigen::Vector3d& x)
      { return -clearance->SignedDistance(x); };
    }
    // The local radius at each centroid: its distance to the wall when the surface is known,
    // else the cross-section's equivalent radius.
    std::vector<double> radius;
    vtkDataArray* equivalent = input->GetPointData()->GetArray("EquivalentRadius");
    for (int i = 0; i < n && (clearance || equivalent); ++i)
    {
      if (i % 64 == 0)
      {
        progress.Report(0.1 * i / n);
      }
      radius.push_back(
        clearance ? std::max(0.0, clearanceOf(data.row(i).transpose())) : equivalent->GetTuple1(i));
    }
    progress.Report(0.1);

    lumen::path::RefinementOptions options;
    options.Degree = p;
    options.Controls = controls;
    options.Step = this->Step;
    options.MinimumClearanceRatio = this->MinimumClearanceRatio;
    options.MaximumRounds = this->MaximumNumberOfRefinements;
    const lumen::path::RefinedPath refined = lumen::path::FitWithClearance(
      data, parameters, radius, clearanceOf, options, progress.Sub(0.1, 0.9));
    this->Refinements = refined.Rounds;
    this->ControlPointsUsed = refined.Controls;
    this->MinimumRatio = refined.Samples.MinimumRatio;
    this->SamplesOutside = refined.Samples.Outside;
    WritePath(refined.Curve, refined.Samples, !radius.empty(), clearance != nullptr, output);
    this->RefinementReport = ReportText(p, refined, n, clearance != nullptr);
    if (clearance && this->MinimumRatio < this->MinimumClearanceRatio)
    {
      std::ostringstream message;
      message.precision(3);
      message << "the path leaves the lumen or comes closer to the wall than "
              << this->MinimumClearanceRatio << " x the local radius at arc length "
              << refined.Samples.WorstArc << " mm (clearance " << this->MinimumRatio
              << " x radius, " << this->SamplesOutside << " of " << refined.Samples.U.size()
              << " samples outside) after " << this->Refinements << " refinement rounds";
      const bool inside = this->SamplesOutside == 0;
      if (inside && !this->Strict)
      {
        std::ostringstream warning;
        warning.precision(3);
        warning << "the clearance " << this->MinimumClearanceRatio
                << " x the local radius is not met at arc length " << refined.Samples.WorstArc
                << " mm: clearance reached " << this->MinimumRatio
                << " x radius there, every sample inside (--strict makes it an error)";
        vtkWarningMacro(<< warning.str());
      }
      else if (!this->AllowOutside)
      {
        output->Initialize();
        vtkErrorMacro(<< message.str());
        return 0;
      }
      else
      {
        vtkWarningMacro(<< message.str());
      }
    }
  }
  catch (const lumen::CancelledError&)
  {
    output->Initialize();
    return 1;
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    vtkErrorMacro(<< e.what());
    return 0;
  }
  this->UpdateProgress(1.0);
  return 1;
}
