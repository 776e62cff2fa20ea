#include "vtkLumenBSplinePath.h"

#include "lumenBSpline.h"
#include "lumenClearance.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

vtkStandardNewMacro(vtkLumenBSplinePath);

namespace
{
/// Linear interpolation of per-centroid values at parameter u.
double Interpolate(
  const std::vector<double>& parameters, const std::vector<double>& values, double u)
{
  const auto it = std::upper_bound(parameters.begin(), parameters.end(), u);
  if (it == parameters.begin())
  {
    return values.front();
  }
  if (it == parameters.end())
  {
    return values.back();
  }
  const size_t j = static_cast<size_t>(it - parameters.begin());
  const double u0 = parameters[j - 1];
  const double u1 = parameters[j];
  const double t = u1 > u0 ? (u - u0) / (u1 - u0) : 0.0;
  return (1.0 - t) * values[j - 1] + t * values[j];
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
  os << indent << "Refinements: " << this->Refinements << "\n";
  os << indent << "ControlPointsUsed: " << this->ControlPointsUsed << "\n";
  os << indent << "MinimumRatio: " << this->MinimumRatio << "\n";
  os << indent << "SamplesOutside: " << this->SamplesOutside << "\n";
  os << indent << "RefinementReport: " << this->RefinementReport << "\n";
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

    std::unique_ptr<lumen::path::LumenClearance> clearance;
    if (surface && surface->GetNumberOfPolys() > 0)
    {
      clearance = std::make_unique<lumen::path::LumenClearance>(surface);
    }
    // The local radius at each centroid: its distance to the wall when the surface is known,
    // else the cross-section's equivalent radius.
    std::vector<double> radius;
    vtkDataArray* equivalent = input->GetPointData()->GetArray("EquivalentRadius");
    if (clearance)
    {
      for (int i = 0; i < n; ++i)
      {
        radius.push_back(std::max(0.0, -clearance->SignedDistance(data.row(i).transpose())));
      }
    }
    else if (equivalent)
    {
      for (int i = 0; i < n; ++i)
      {
        radius.push_back(equivalent->GetTuple1(i));
      }
    }

    std::vector<double> weights(static_cast<size_t>(n), 1.0);
    std::vector<double> knots = lumen::path::LeastSquaresKnots(parameters, p, controls);
    lumen::path::BSplineCurve curve;
    std::vector<double> sampleU;
    std::vector<double> arcLengths;
    std::vector<double> sampleClearance;
    std::vector<double> sampleRadius;
    int knotsInserted = 0;
    int weightsRaised = 0;
    double worstArc = 0.0;
    // The length of the centroid polyline: a fit several times longer has lost the data (an
    // ill-conditioned refinement), and its far-off samples make the clearance check slow.
    double dataLength = 0.0;
    for (int i = 0; i + 1 < n; ++i)
    {
      dataLength += (data.row(i + 1) - data.row(i)).norm();
    }
    // The best round so far (fewest samples outside, then the largest clearance ratio): a
    // refinement that makes the path worse is undone, and a few rounds without progress end it.
    struct Round
    {
      lumen::path::BSplineCurve Curve;
      std::vector<double> SampleU, ArcLengths, SampleClearance, SampleRadius;
      int Controls = 0;
      int Outside = 0;
      double Ratio = 0.0;
      double WorstArc = 0.0;
      int Number = 0;
    };
    std::unique_ptr<Round> best;
    int bestRound = 0;
    bool diverged = false;
    for (int round = 0;; ++round)
    {
      curve = lumen::path::FitBSpline(data, parameters, p, controls, weights, knots);
      sampleU = lumen::path::ArcLengthSamples(curve, this->Step, arcLengths);
      if (best && !arcLengths.empty() && arcLengths.back() > 3.0 * dataLength + 10.0 * this->Step)
      {
        diverged = true;
        break;
      }
      sampleClearance.assign(sampleU.size(), 0.0);
      sampleRadius.assign(sampleU.size(), 0.0);
      if (!radius.empty())
      {
        for (size_t k = 0; k < sampleU.size(); ++k)
        {
          sampleRadius[k] = Interpolate(parameters, radius, sampleU[k]);
        }
      }
      if (!clearance)
      {
        break;
      }
      std::set<int> badSpans;
      this->MinimumRatio = std::numeric_limits<double>::max();
      this->SamplesOutside = 0;
      for (size_t k = 0; k < sampleU.size(); ++k)
      {
        const double c = -clearance->SignedDistance(lumen::path::Evaluate(curve, sampleU[k]));
        sampleClearance[k] = c;
        const double ratio = sampleRadius[k] > 0.0 ? c / sampleRadius[k] : (c > 0.0 ? 1.0 : -1.0);
        if (ratio < this->MinimumRatio)
        {
          this->MinimumRatio = ratio;
          worstArc = arcLengths[k];
        }
        this->SamplesOutside += c <= 0.0;
        if (c <= 0.0 || c < this->MinimumClearanceRatio * sampleRadius[k])
        {
          badSpans.insert(lumen::path::FindKnotSpan(p, knots, controls, sampleU[k]));
        }
      }
      if (!best || this->SamplesOutside < best->Outside ||
        (this->SamplesOutside == best->Outside && this->MinimumRatio > best->Ratio))
      {
        best = std::make_unique<Round>(Round{ curve, sampleU, arcLengths, sampleClearance,
          sampleRadius, controls, this->SamplesOutside, this->MinimumRatio, worstArc, round });
        bestRound = round;
      }
      if (badSpans.empty() || round >= this->MaximumNumberOfRefinements || round - bestRound >= 3)
      {
        break;
      }
      ++this->Refinements;
      std::vector<double> newKnots;
      for (const int span : badSpans)
      {
        std::vector<int> inside;
        for (int i = 0; i < n; ++i)
        {
          const double u = parameters[static_cast<size_t>(i)];
          if (u >= knots[static_cast<size_t>(span)] && u < knots[static_cast<size_t>(span) + 1])
          {
            inside.push_back(i);
          }
        }
        if (inside.size() >= 2 && controls + static_cast<int>(newKnots.size()) < n)
        {
          const double mid = parameters[static_cast<size_t>(inside[inside.size() / 2])];
          if (mid > knots[static_cast<size_t>(span)])
          {
            newKnots.push_back(mid);
            continue;
          }
        }
        // No room for a knot: pull the curve to the centroids this span's basis reaches.
        const double lo = knots[static_cast<size_t>(std::max(0, span - p))];
        const double hi = knots[static_cast<size_t>(std::min<int>(span + p + 1, knots.size() - 1))];
        for (int i = 0; i < n; ++i)
        {
          const double u = parameters[static_cast<size_t>(i)];
          if (u >= lo && u <= hi)
          {
            weights[static_cast<size_t>(i)] *= 4.0;
            ++weightsRaised;
          }
        }
      }
      knots.insert(knots.end(), newKnots.begin(), newKnots.end());
      std::sort(knots.begin(), knots.end());
      controls += static_cast<int>(newKnots.size());
      knotsInserted += static_cast<int>(newKnots.size());
    }
    if (best && best->Number != this->Refinements)
    {
      curve = std::move(best->Curve);
      sampleU = std::move(best->SampleU);
      arcLengths = std::move(best->ArcLengths);
      sampleClearance = std::move(best->SampleClearance);
      sampleRadius = std::move(best->SampleRadius);
      controls = best->Controls;
      this->SamplesOutside = best->Outside;
      this->MinimumRatio = best->Ratio;
      worstArc = best->WorstArc;
    }
    this->ControlPointsUsed = controls;

    // Samples, tangents and rotation-minimising frames.
    const Eigen::Index m = static_cast<Eigen::Index>(sampleU.size());
    PointMatrix positions(m, 3);
    PointMatrix tangents(m, 3);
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
    PointMatrix normals;
    lumen::path::RotationMinimizingFrames(positions, tangents, normals);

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
      arc->InsertNextValue(arcLengths[ks]);
      const Eigen::Vector3d t = tangents.row(k).transpose();
      const Eigen::Vector3d nn = normals.row(k).transpose();
      const Eigen::Vector3d b = t.cross(nn);
      tangent->InsertNextTuple(t.data());
      normal->InsertNextTuple(nn.data());
      binormal->InsertNextTuple(b.data());
      radiusArray->InsertNextValue(sampleRadius[ks]);
      clearanceArray->InsertNextValue(sampleClearance[ks]);
      insideArray->InsertNextValue(sampleClearance[ks] > 0.0 ? 1 : 0);
      lines->InsertCellPoint(k);
    }
    output->SetPoints(points);
    output->SetLines(lines);
    output->GetPointData()->AddArray(arc);
    output->GetPointData()->AddArray(tangent);
    output->GetPointData()->SetNormals(normal);
    output->GetPointData()->AddArray(binormal);
    if (!radius.empty())
    {
      output->GetPointData()->AddArray(radiusArray);
    }
    if (clearance)
    {
      output->GetPointData()->AddArray(clearanceArray);
      output->GetPointData()->AddArray(insideArray);
    }

    std::ostringstream report;
    report.precision(3);
    report << "degree " << p << ", " << controls << " control points, " << n << " centroids";
    if (clearance)
    {
      report << "; " << this->Refinements << " refinement rounds (" << knotsInserted
             << " knots inserted, " << weightsRaised << " centroid weights raised); minimum "
             << "clearance " << this->MinimumRatio << " x local radius at " << worstArc << " mm, "
             << this->SamplesOutside << " samples outside";
      if (best && best->Number != this->Refinements)
      {
        report << "; kept round " << best->Number
               << (diverged ? " (the next fit ran away from the centroids)"
                            : " (later rounds did not do better)");
      }
    }
    this->RefinementReport = report.str();
    if (clearance && this->MinimumRatio < this->MinimumClearanceRatio)
    {
      std::ostringstream message;
      message.precision(3);
      message << "the path leaves the lumen or comes closer to the wall than "
              << this->MinimumClearanceRatio << " x the local radius at arc length " << worstArc
              << " mm (clearance " << this->MinimumRatio << " x radius, " << this->SamplesOutside
              << " of " << m << " samples outside) after " << this->Refinements
              << " refinement rounds";
      if (!this->AllowOutside)
      {
        output->Initialize();
        vtkErrorMacro(<< message.str());
        return 0;
      }
      vtkWarningMacro(<< message.str());
    }
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}
