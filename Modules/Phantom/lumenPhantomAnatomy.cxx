#include "lumenPhantomAnatomy.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lumen
{
namespace phantom
{
namespace
{

constexpr double Pi = 3.14159265358979323846;

Eigen::Vector3d Rotate(const Eigen::Vector3d& v, const Eigen::Vector3d& axis, double angle)
{
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return v * c + axis.cross(v) * s + axis * axis.dot(v) * (1.0 - c);
}

double SmoothStep(double t)
{
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

/// Lays the centreline down like a turtle: straight runs and circular turns, each cut into short
/// pieces so that the rasteriser's bounding spheres stay tight.
class CurveBuilder
{
public:
  CurveBuilder(const Eigen::Vector3d& start, const Eigen::Vector3d& tangent)
    : P(start)
    , T(tangent.normalized())
  {
    Eigen::Vector3d helper =
      std::abs(this->T.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    this->N = (helper - helper.dot(this->T) * this->T).normalized();
    this->B = this->T.cross(this->N);
  }

  double S() const { return this->Arc; }

  void Line(double length)
  {
    const int n = std::max(1, static_cast<int>(std::ceil(length / MaxPiece)));
    for (int i = 0; i < n; ++i)
    {
      CurvePiece piece = this->Start(length / n);
      piece.IsArc = false;
      piece.Middle = this->P + this->T * (piece.Length / 2.0);
      this->P += this->T * piece.Length;
      this->Pieces.push_back(piece);
    }
  }

  /// Turns by `degrees` on a circle of radius `radius`, towards `toward` (made perpendicular to
  /// the current tangent).
  void Turn(double radius, double degrees, const Eigen::Vector3d& toward)
  {
    Eigen::Vector3d bend = (toward - toward.dot(this->T) * this->T).normalized();
    const double total = degrees * Pi / 180.0;
    const int n = std::max(1, static_cast<int>(std::ceil(radius * total / MaxPiece)));
    const double angle = total / n;
    for (int i = 0; i < n; ++i)
    {
      CurvePiece piece = this->Start(radius * angle);
      piece.IsArc = true;
      piece.CurvatureRadius = radius;
      piece.Center = this->P + bend * radius;
      piece.E1 = -bend;
      piece.Axis = piece.E1.cross(this->T);
      const auto at = [&](double a)
      { return piece.Center + radius * (std::cos(a) * piece.E1 + std::sin(a) * this->T); };
      piece.Middle = at(angle / 2.0);
      const Eigen::Vector3d axis = piece.Axis;
      this->P = at(angle);
      this->T = Rotate(this->T, axis, angle).normalized();
      this->N = Rotate(this->N, axis, angle).normalized();
      this->B = Rotate(this->B, axis, angle).normalized();
      bend = Rotate(bend, axis, angle).normalized();
      this->Pieces.push_back(piece);
    }
  }

  /// Turns on a circle of radius `radius` until the tangent points along `direction`.
  void TurnTo(double radius, const Eigen::Vector3d& direction)
  {
    const Eigen::Vector3d d = direction.normalized();
    const double degrees = std::acos(std::clamp(d.dot(this->T), -1.0, 1.0)) * 180.0 / Pi;
    this->Turn(radius, degrees, d);
  }

  std::vector<CurvePiece> Pieces;

private:
  static constexpr double MaxPiece = 8.0;

  CurvePiece Start(double length)
  {
    CurvePiece piece;
    piece.S0 = this->Arc;
    piece.Length = length;
    piece.P0 = this->P;
    piece.T0 = this->T;
    piece.N0 = this->N;
    piece.B0 = this->B;
    this->Arc += length;
    return piece;
  }

  Eigen::Vector3d P;
  Eigen::Vector3d T;
  Eigen::Vector3d N;
  Eigen::Vector3d B;
  double Arc = 0.0;
};

} // namespace

const Anatomy& Anatomy::Get()
{
  static const Anatomy anatomy;
  return anatomy;
}

Anatomy::Anatomy()
{
  // The turtle walk below places the organs (x: patient left, y: posterior, z: superior, mm from
  // the field of view's centre): the esophagus runs down in front of the spine and a little to
  // the left, bends left through the gastroesophageal junction into the fundus (whose dome rises
  // above the junction), the body descends on the left, the J turns to the right into the antrum,
  // the narrow pylorus opens into the duodenal bulb and the C-loop (superior part, descending part
  // on the right, horizontal part in front of the spine, a short ascending part).
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  CurveBuilder walk({ -11.0, 18.0, 176.0 }, -up);
  const double esophagusTop = walk.S();
  walk.Line(22.0);
  walk.TurnTo(500.0, { 0.12, -0.06, -1.0 });
  walk.Line(12.0);
  const double bendStart = walk.S();
  walk.TurnTo(34.0, { 0.7, -0.5, -0.52 });
  const double junction = walk.S();
  walk.Line(30.0); // the fundus dome opens along a straight run
  const double fundusCentre = walk.S();
  walk.TurnTo(58.0, { -0.08, -0.08, -0.99 });
  const double bodyBegin = walk.S() - 10.0;
  walk.Line(50.0);
  walk.TurnTo(46.0, { -0.75, 0.1, 0.66 });
  const double antrumBegin = walk.S() - 35.0;
  walk.Line(8.0);
  const double antrumEnd = walk.S();
  walk.Line(8.0);
  const double pylorusBegin = walk.S();
  walk.Line(12.0);
  const double pylorusEnd = walk.S();
  walk.Line(3.0);
  walk.TurnTo(24.0, { 0.0, 1.0, 0.05 });
  walk.TurnTo(24.0, { 0.0, 0.1, -1.0 });
  walk.Line(55.0);
  walk.TurnTo(25.0, { 1.0, -0.05, -0.1 });
  walk.Line(35.0);
  walk.TurnTo(40.0, { 0.8, 0.0, 0.6 });
  walk.Line(10.0);
  this->Pieces = std::move(walk.Pieces);
  this->Length = walk.S();

  // r(s): esophagus 10 mm, the dome from 10 to the fundus' 45 mm, the body narrowing to 38, the
  // antrum funnelling down to the pylorus (5 mm), the bulb and the C-loop 12.5 mm.
  this->RadiusKeys = {
    { esophagusTop, 9.5, false },
    { bendStart - 40.0, 10.0, false },
    { junction, 10.0, true },
    { fundusCentre, 42.0, false },
    { fundusCentre + 30.0, 41.0, false },
    { antrumBegin, 31.0, false },
    { antrumEnd, 22.0, false },
    { pylorusBegin, 5.0, false },
    { pylorusEnd, 5.0, false },
    { pylorusEnd + 14.0, 13.0, false },
    { pylorusEnd + 40.0, 12.5, false },
    { this->Length, 12.0, false },
  };

  this->StomachBegin = junction;
  this->StomachEnd = pylorusBegin;
  this->Segments = {
    { "esophagus", 0.0, junction },
    { "fundus", junction, bodyBegin },
    { "body", bodyBegin, antrumBegin },
    { "antrum", antrumBegin, pylorusBegin },
    { "pylorus", pylorusBegin, pylorusEnd },
    { "duodenum", pylorusEnd, this->Length },
  };

  // Gastric folds: longitudinal ridges on the inner wall of the fundus, body and antrum.
  this->FoldBegin = junction + 15.0;
  this->FoldFull = fundusCentre + 10.0;
  this->FoldFade = antrumBegin;
  this->FoldEnd = antrumEnd;
  constexpr int quadrature = 4096;
  for (int i = 0; i < quadrature; ++i)
  {
    const double h = std::pow(0.5 + 0.5 * std::cos(2.0 * Pi * i / quadrature), 4.0);
    this->FoldMean += h / quadrature;
    this->FoldMeanSquare += h * h / quadrature;
  }

  // Fluid pools posteriorly in a supine patient: fill the back of the stomach.
  const Eigen::Vector3d fundus = this->Point(fundusCentre);
  this->FluidLevelY = fundus.y() + 5.0;

  for (CurvePiece& piece : this->Pieces)
  {
    piece.MaxRadius = 0.0;
    for (double t = 0.0; t <= piece.Length + 1e-9; t += piece.Length / 32.0)
    {
      piece.MaxRadius = std::max(piece.MaxRadius, this->NominalRadius(piece.S0 + t));
    }
  }

  // Volume: Simpson's rule on the cross-section area, then the two half balls.
  const int steps = 2 * static_cast<int>(std::ceil(this->Length / 0.05));
  const double h = this->Length / steps;
  double sum = 0.0;
  for (int i = 0; i <= steps; ++i)
  {
    const double w = (i == 0 || i == steps) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * this->CrossSectionArea(i * h);
  }
  const double r0 = this->NominalRadius(0.0);
  const double r1 = this->NominalRadius(this->Length);
  this->Volume = sum * h / 3.0 + 2.0 / 3.0 * Pi * (r0 * r0 * r0 + r1 * r1 * r1);
}

const std::string& Anatomy::SegmentAt(double s) const
{
  for (const LumenSegment& segment : this->Segments)
  {
    if (s < segment.End)
    {
      return segment.Name;
    }
  }
  return this->Segments.back().Name;
}

const LumenSegment& Anatomy::GetSegment(const std::string& name) const
{
  for (const LumenSegment& segment : this->Segments)
  {
    if (segment.Name == name)
    {
      return segment;
    }
  }
  throw std::out_of_range("no lumen segment named '" + name + "'");
}

bool Anatomy::IsStomach(double s) const
{
  return s >= this->StomachBegin && s < this->StomachEnd;
}

const CurvePiece& Anatomy::PieceAt(double s) const
{
  const auto it = std::upper_bound(this->Pieces.begin(), this->Pieces.end(), s,
    [](double value, const CurvePiece& piece) { return value < piece.S0; });
  return it == this->Pieces.begin() ? this->Pieces.front() : *(it - 1);
}

void Anatomy::Frame(const CurvePiece& piece, double local, Eigen::Vector3d& point,
  Eigen::Vector3d& tangent, Eigen::Vector3d& normal, Eigen::Vector3d& binormal) const
{
  if (!piece.IsArc)
  {
    point = piece.P0 + piece.T0 * local;
    tangent = piece.T0;
    normal = piece.N0;
    binormal = piece.B0;
    return;
  }
  const double angle = local / piece.CurvatureRadius;
  point = piece.Center +
    piece.CurvatureRadius * (std::cos(angle) * piece.E1 + std::sin(angle) * piece.T0);
  tangent = -std::sin(angle) * piece.E1 + std::cos(angle) * piece.T0;
  normal = Rotate(piece.N0, piece.Axis, angle);
  binormal = Rotate(piece.B0, piece.Axis, angle);
}

Eigen::Vector3d Anatomy::Point(double s) const
{
  s = std::clamp(s, 0.0, this->Length);
  const CurvePiece& piece = this->PieceAt(s);
  Eigen::Vector3d p, t, n, b;
  this->Frame(piece, s - piece.S0, p, t, n, b);
  return p;
}

Eigen::Vector3d Anatomy::Tangent(double s) const
{
  s = std::clamp(s, 0.0, this->Length);
  const CurvePiece& piece = this->PieceAt(s);
  Eigen::Vector3d p, t, n, b;
  this->Frame(piece, s - piece.S0, p, t, n, b);
  return t;
}

double Anatomy::Curvature(double s) const
{
  const CurvePiece& piece = this->PieceAt(std::clamp(s, 0.0, this->Length));
  return piece.IsArc ? 1.0 / piece.CurvatureRadius : 0.0;
}

double Anatomy::NominalRadius(double s) const
{
  const auto& keys = this->RadiusKeys;
  if (s <= keys.front().S)
  {
    return keys.front().R;
  }
  for (size_t i = 0; i + 1 < keys.size(); ++i)
  {
    if (s <= keys[i + 1].S)
    {
      const double t = (s - keys[i].S) / (keys[i + 1].S - keys[i].S);
      const double shape = keys[i].Dome ? std::sqrt(1.0 - (1.0 - t) * (1.0 - t)) : SmoothStep(t);
      return keys[i].R + (keys[i + 1].R - keys[i].R) * shape;
    }
  }
  return keys.back().R;
}

double Anatomy::FoldDepth(double s) const
{
  if (s <= this->FoldBegin || s >= this->FoldEnd)
  {
    return 0.0;
  }
  const double in = SmoothStep((s - this->FoldBegin) / (this->FoldFull - this->FoldBegin));
  const double out = 1.0 - SmoothStep((s - this->FoldFade) / (this->FoldEnd - this->FoldFade));
  return this->FoldMaxDepth * std::min(in, out);
}

double Anatomy::FoldProfile(double s, double phi) const
{
  // Narrow ridges, gently wavy along the stomach like rugae.
  const double wave = 0.12 * std::sin(2.0 * Pi * s / 70.0);
  return std::pow(0.5 + 0.5 * std::cos(this->FoldCount * (phi + wave)), 4.0);
}

double Anatomy::WallRadius(double s, double phi) const
{
  const double depth = this->FoldDepth(s);
  const double r = this->NominalRadius(s);
  return depth > 0.0 ? r * (1.0 - depth * this->FoldProfile(s, phi)) : r;
}

double Anatomy::InscribedRadius(double s) const
{
  return this->NominalRadius(s) * (1.0 - this->FoldDepth(s));
}

double Anatomy::CrossSectionArea(double s) const
{
  const double r = this->NominalRadius(s);
  const double e = this->FoldDepth(s);
  return Pi * r * r * (1.0 - 2.0 * e * this->FoldMean + e * e * this->FoldMeanSquare);
}

bool Anatomy::Evaluate(
  const CurvePiece& piece, const Eigen::Vector3d& x, WallDistance& result) const
{
  constexpr double tolerance = 1e-9;
  const bool first = piece.S0 <= 0.0;
  const bool last = piece.S0 + piece.Length >= this->Length - 1e-9;
  double local;
  if (piece.IsArc)
  {
    const Eigen::Vector3d q = x - piece.Center;
    local = piece.CurvatureRadius * std::atan2(q.dot(piece.T0), q.dot(piece.E1));
  }
  else
  {
    local = (x - piece.P0).dot(piece.T0);
  }
  if (local < -tolerance && first)
  {
    // Beyond the top of the esophagus: the half ball that closes the lumen.
    const Eigen::Vector3d q = x - piece.P0;
    const double rho = q.norm();
    result.Distance = rho - this->NominalRadius(0.0);
    result.S = 0.0;
    result.Normal = rho > 0.0 ? Eigen::Vector3d(q / rho) : Eigen::Vector3d(-piece.T0);
    return true;
  }
  if (local > piece.Length + tolerance && last)
  {
    Eigen::Vector3d p, t, n, b;
    this->Frame(piece, piece.Length, p, t, n, b);
    const Eigen::Vector3d q = x - p;
    const double rho = q.norm();
    result.Distance = rho - this->NominalRadius(this->Length);
    result.S = this->Length;
    result.Normal = rho > 0.0 ? Eigen::Vector3d(q / rho) : t;
    return true;
  }
  if (local < -tolerance || local > piece.Length + tolerance)
  {
    return false;
  }
  local = std::clamp(local, 0.0, piece.Length);
  Eigen::Vector3d p, t, n, b;
  this->Frame(piece, local, p, t, n, b);
  Eigen::Vector3d q = x - p;
  q -= q.dot(t) * t; // exactly perpendicular (removes rounding)
  const double rho = q.norm();
  const double s = piece.S0 + local;
  double radius = this->NominalRadius(s);
  if (this->FoldDepth(s) > 0.0 && rho > 0.0)
  {
    radius = this->WallRadius(s, std::atan2(q.dot(b), q.dot(n)));
  }
  result.Distance = rho - radius;
  result.S = s;
  result.Normal = rho > 0.0 ? Eigen::Vector3d(q / rho) : n;
  return true;
}

WallDistance Anatomy::Evaluate(const Eigen::Vector3d& x) const
{
  WallDistance best;
  best.Distance = std::numeric_limits<double>::infinity();
  for (const CurvePiece& piece : this->Pieces)
  {
    WallDistance candidate;
    if (this->Evaluate(piece, x, candidate) && candidate.Distance < best.Distance)
    {
      best = candidate;
    }
  }
  return best;
}

} // namespace phantom
} // namespace lumen
