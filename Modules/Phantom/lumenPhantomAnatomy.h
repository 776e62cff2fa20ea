// The phantom's analytic anatomy: one continuous lumen from the top of the esophagus to the end
// of the duodenum, swept along a C1 centreline of straight pieces and circular arcs (so arc
// length, curvature and the foot point of any point are closed-form) with a radius r(s) that
// varies along the arc length s and, in the stomach, longitudinal gastric folds.
//
// The lumen is the sweep of the discs perpendicular to the centreline: a point x is inside when
// its foot point c(s) on the centreline (x - c(s) perpendicular to the tangent) has
// |x - c(s)| < R(s, phi), phi being the angle of x around the centreline in a parallel-transported
// frame; both ends are closed by half balls. Because every arc's curvature radius is larger than
// the lumen radius on it, the disc sweep is one-to-one and the lumen's volume is exactly
// integral A(s) ds plus the two half balls (the curvature term of the tube formula integrates to
// zero for cross-sections with n-fold symmetry, n >= 2).
//
// Coordinates are millimetres relative to the centre of the phantom's field of view, along the
// LPS axes (x: patient left, y: posterior, z: superior).
#ifndef lumenPhantomAnatomy_h
#define lumenPhantomAnatomy_h

#include <Eigen/Core>

#include <string>
#include <vector>

namespace lumen
{
namespace phantom
{

/// A named stretch of the lumen along the arc length, [Begin, End] mm.
struct LumenSegment
{
  std::string Name;
  double Begin = 0.0;
  double End = 0.0;
};

/// One piece of the centreline: a straight segment or a circular arc, with the parallel-transported
/// frame (N0, B0) at its start.
struct CurvePiece
{
  bool IsArc = false;
  double S0 = 0.0;     ///< arc length at the start (mm)
  double Length = 0.0; ///< mm
  Eigen::Vector3d P0{ 0, 0, 0 };
  Eigen::Vector3d T0{ 0, 0, 1 };
  Eigen::Vector3d N0{ 1, 0, 0 };
  Eigen::Vector3d B0{ 0, 1, 0 };
  // Arcs only: point(theta) = Center + CurvatureRadius (cos theta E1 + sin theta T0).
  Eigen::Vector3d Center{ 0, 0, 0 };
  Eigen::Vector3d E1{ 1, 0, 0 };
  Eigen::Vector3d Axis{ 0, 0, 1 };
  double CurvatureRadius = 0.0;
  // Bounds for the rasteriser.
  Eigen::Vector3d Middle{ 0, 0, 0 };
  double MaxRadius = 0.0; ///< largest nominal lumen radius on the piece
};

/// Where a point lies relative to the lumen wall, as seen from one foot point on the centreline.
struct WallDistance
{
  double Distance = 0.0;             ///< rho - R(s, phi): negative inside the lumen (mm)
  double S = 0.0;                    ///< arc length of the foot point (mm)
  Eigen::Vector3d Normal{ 0, 0, 1 }; ///< unit direction from the centreline to the point
};

class Anatomy
{
public:
  /// The phantom's anatomy (built once).
  static const Anatomy& Get();

  double GetLength() const { return this->Length; }
  const std::vector<CurvePiece>& GetPieces() const { return this->Pieces; }
  const std::vector<LumenSegment>& GetSegments() const { return this->Segments; }
  /// Name of the segment containing arc length s.
  const std::string& SegmentAt(double s) const;
  /// The segment named `name`; throws std::out_of_range when there is none.
  const LumenSegment& GetSegment(const std::string& name) const;

  Eigen::Vector3d Point(double s) const;
  Eigen::Vector3d Tangent(double s) const;
  /// 1 / curvature radius (0 on straight pieces).
  double Curvature(double s) const;

  /// r(s): the lumen radius without folds (mm).
  double NominalRadius(double s) const;
  /// Depth of the gastric folds relative to r(s) (0 outside the stomach).
  double FoldDepth(double s) const;
  /// R(s, phi): the lumen radius at angle phi around the centreline (mm).
  double WallRadius(double s, double phi) const;
  /// Radius of the largest ball centred on c(s) inside the cross-section: r(s) (1 - FoldDepth).
  double InscribedRadius(double s) const;
  /// Area of the cross-section perpendicular to the centreline at s (mm^2).
  double CrossSectionArea(double s) const;
  /// The lumen's analytic volume: integral of the cross-section area plus the end half balls.
  double VolumeMm3() const { return this->Volume; }

  /// Fills `result` when the foot point of `x` lies on `piece` (or, for the first and last
  /// piece, beyond the end, where the half ball closes the lumen); returns false otherwise.
  bool Evaluate(const CurvePiece& piece, const Eigen::Vector3d& x, WallDistance& result) const;
  /// The smallest Distance over all pieces (a slow reference used by tests).
  WallDistance Evaluate(const Eigen::Vector3d& x) const;

  /// Gastric fluid (with --fluid-level) fills the stomach posterior of this y (mm, relative):
  /// the patient lies supine, so gravity points to +y.
  double GetFluidLevelY() const { return this->FluidLevelY; }
  bool IsStomach(double s) const;

  /// Body outline, vertebrae and layer thicknesses (relative mm), for the tissue around the lumen.
  struct Body
  {
    double SemiAxisX = 112.0;
    double SemiAxisY = 98.0;
    double Skin = 2.0;
    double SubcutaneousFat = 11.0;
    Eigen::Vector2d SpineCenter{ 0.0, 56.0 };
    Eigen::Vector2d SpineSemiAxes{ 20.0, 16.0 };
    Eigen::Vector2d ProcessCenter{ 0.0, 86.0 };
    Eigen::Vector2d ProcessSemiAxes{ 6.0, 10.0 };
    double VertebraHeight = 24.0;
    double DiscHeight = 7.0;
    double WallThickness = 4.0;
    double MucosaThickness = 1.5;
    double FatThickness = 6.0;
  };
  const Body& GetBody() const { return this->BodyShape; }

private:
  Anatomy();
  struct RadiusKey
  {
    double S;
    double R;
    bool Dome; ///< the interval from this key to the next rises like a quarter ellipse
  };
  const CurvePiece& PieceAt(double s) const;
  void Frame(const CurvePiece& piece, double local, Eigen::Vector3d& point,
    Eigen::Vector3d& tangent, Eigen::Vector3d& normal, Eigen::Vector3d& binormal) const;
  double FoldProfile(double s, double phi) const;

  std::vector<CurvePiece> Pieces;
  std::vector<LumenSegment> Segments;
  std::vector<RadiusKey> RadiusKeys;
  double Length = 0.0;
  double FoldBegin = 0.0, FoldFull = 0.0, FoldFade = 0.0, FoldEnd = 0.0;
  double FoldMaxDepth = 0.08;
  int FoldCount = 14;
  double FoldMean = 0.0, FoldMeanSquare = 0.0;
  double FluidLevelY = 0.0;
  double StomachBegin = 0.0, StomachEnd = 0.0;
  double Volume = 0.0;
  Body BodyShape;
};

} // namespace phantom
} // namespace lumen

#endif
