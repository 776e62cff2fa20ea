// The valid ranges of the path's parameters, in one place: PathParameters::Validate checks them
// (naming the parameter) and vtkLumenSliceCentroids / vtkLumenBSplinePath clamp to them.
#ifndef lumenPathRanges_h
#define lumenPathRanges_h

namespace lumen
{
namespace path
{

constexpr double MinimumPlaneSpacing = 0.01;   ///< mm
constexpr double MaximumPlaneSpacing = 1000.0; ///< mm
constexpr int MinimumDegree = 1;
constexpr int MaximumDegree = 7;
constexpr int MaximumControlPoints = 100000; ///< 0 means automatic
constexpr double MinimumStep = 0.001;        ///< mm
constexpr double MaximumStep = 1000.0;       ///< mm
constexpr double MinimumClearanceRatio = 0.0;
constexpr double MaximumClearanceRatio = 1.0;
constexpr int MaximumRefinements = 1000;

} // namespace path
} // namespace lumen

#endif
