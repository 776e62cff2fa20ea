// Internal to Lumen::Texture: the working state of LappedTextureMapper and the growth of one
// spatial half's patches (the 2013 report's Algorithm 2), shared by the mapping's sources.
#ifndef lumenLappedTextureGrowth_h
#define lumenLappedTextureGrowth_h

#include "lumenLappedTexture.h"
#include "lumenLappedTextureOverlap.h"

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

namespace lumen
{
namespace texture
{
namespace detail
{

/// Loops shorter than this run both halves on the calling thread.
constexpr vtkIdType TwoHalvesMinimum = 8192;

/// Meshes from this size on are grown in two spatial halves at once (smaller ones are not worth
/// a second thread and keep their patches whole).
constexpr vtkIdType MinimumTrianglesToSplit = 65536;
/// The split plane is placed to a 1/SplitBins of the points' box along its longest axis.
constexpr int SplitBins = 4096;

// The growth state of one spatial half of the mesh: per vertex the patch it was last placed in
// and its output point there (32-bit, as the dual graph), the seeds, the front, and, for the
// second half, its own output points and patches until they are merged after the first's.
// Each side's part on cache lines of its own: the two threads write their parts' members (the
// vectors' ends, the counters, the grid) all the time.
struct alignas(64) GrowthPart
{
  std::vector<std::array<std::int32_t, 2>> Placed; // (Stamp + patch, output point): one load
  // Patch p of this call is Stamp + p in Placed, and every call moves Stamp on past the last
  // call's ids, so Placed needs no clearing pass (only when the stamps would run out).
  std::int32_t Stamp = 0;
  std::int32_t NextStamp = 0;
  std::vector<std::int32_t> Seeds; // breadth-first seeds: triangles a patch stopped at
  std::vector<std::array<std::int32_t, 2>> Front; // (triangle, parent half-edge 3 parent + k)
  std::vector<float> PatchArea, PatchAngle;
  std::vector<std::int32_t> PointSource;
  std::vector<std::array<double, 2>> PointPlane;
  std::vector<std::array<float, 2>> PointTCoords;
  std::vector<PatchInfo> Patches;
  bool Finite = true; // every texture coordinate made is finite
  // Its edges that may be on its boundary, for the deferred overlap test: from and to (output
  // points, the patch on the left) and the triangle across that may still join it, else -1.
  std::vector<std::array<std::int32_t, 3>> Rim;
  bool Twisted = false; // two of its triangles run a shared edge the same way in the plane
  // For the mapping's percentiles of a split mesh: the grown triangles' area and angle
  // distortions that are not NaN, their sums and histograms by the top 16 bits of their keys,
  // taken as each patch closes (its values at hand) instead of in a pass over the mesh.
  std::vector<std::uint32_t> KeyHistogram[2];
  double KeySum[2] = { 0.0, 0.0 };
  size_t KeyCount[2] = { 0, 0 };
  vtkIdType Flipped = 0; // grown triangles mirrored against their patch
  vtkIdType Grown = 0;   // triangles of all grown patches
  bool Cancelled = false;
  BoundaryGrid Grid;
  PatchBoundary Boundary;

  size_t GetMemorySize() const
  {
    return Placed.capacity() * sizeof(Placed[0]) + Seeds.capacity() * sizeof(std::int32_t) +
      Front.capacity() * sizeof(Front[0]) +
      (PatchArea.capacity() + PatchAngle.capacity()) * sizeof(float) +
      PointSource.capacity() * sizeof(std::int32_t) +
      PointPlane.capacity() * sizeof(PointPlane[0]) +
      PointTCoords.capacity() * sizeof(PointTCoords[0]) + Patches.capacity() * sizeof(PatchInfo) +
      Rim.capacity() * sizeof(Rim[0]) + Grid.GetMemorySize() + Boundary.GetMemorySize() +
      (KeyHistogram[0].capacity() + KeyHistogram[1].capacity()) * sizeof(std::uint32_t);
  }
};

/// LappedTextureMapper's working buffers, kept between calls.
struct MapperWorkspace
{
  std::vector<signed char> Orientation;
  std::vector<signed char> Grower; // per triangle: the side that grows it, -1 when degenerate
  std::vector<signed char> Covered;
  std::vector<vtkIdType> Order;      // triangles patch by patch, in the order they were accepted
  std::vector<vtkIdType> PatchStart; // per patch: its first entry in Order
  std::vector<std::int32_t> PatchPoints;
  std::vector<float> AllArea, AllAngle;
  std::vector<float> PatchArea[2], PatchAngle[2];
  std::vector<std::uint32_t> Histogram[2];
  std::vector<float> Bucket[2];
  vtkIdType Flipped = 0; // grown triangles mirrored against their patch
  vtkIdType DegenerateCovered = 0;
  bool AllFinite = true; // every output point has finite texture coordinates
  vtkIdType Grown = 0;   // triangles of all grown patches
  GrowthPart Parts[2];
  // While the two halves grow: the triangles of their finished patches (for the progress) and
  // each half's state (NotStarted, Growing, Grown: whichever thread claims a half grows it).
  std::atomic<vtkIdType> Finished{ 0 };
  std::atomic<int> SideState[2] = { { 0 }, { 0 } };
};

/// What the growth of either half reads: the mesh, its dual graph, the parameters and the
/// scales the mapping derives from them.
struct GrowthSetup
{
  const double* Points = nullptr;
  const vtkIdType* Connectivity = nullptr;
  vtkIdType NumberOfTriangles = 0;
  vtkIdType NumberOfPoints = 0;
  const std::int32_t* EdgeNeighbor = nullptr;
  const LappedTextureParameters* Parameters = nullptr;
  const Progress* Reporter = nullptr;
  bool Split = false;     // two halves grown at once (else side 0 grows every triangle)
  double Radius = 0.0;    // half the patch size
  double CellSize = 0.0;  // of the overlap grids
  double Tolerance = 0.0; // touching within this is no overlap
  double TexScaleU = 0.0; // texture units per mm
  double TexScaleV = 0.0;
  // Progress is reported from this thread only (the caller's: a report reaches the filter's
  // observers), as the fraction of the triangles in finished patches mapped onto
  // [ProgressBegin, ProgressEnd] of Reporter.
  std::thread::id ReportingThread;
  double ProgressBegin = 0.0;
  double ProgressEnd = 1.0;
};

/// Makes the per-vertex placements of the first `sides` parts ready for a growth (kept from
/// the last call when they fit), reporting progress at setup.ProgressBegin as it goes. On the
/// reporting thread, before GrowSide or GrowBothSides.
void PreparePlacements(const GrowthSetup& setup, MapperWorkspace& w, int sides);

/// Grows the patches of one side (w.Grower[t] == side), from that side's own seeds, never
/// across the split: side 0 writes straight into `result`, side 1 into its GrowthPart, with
/// patch and point ids of its own, renumbered when the sides are merged. Adds the triangles of
/// each finished patch to w.Finished and, on the reporting thread, reports progress at least
/// every ReportInterval. Does not throw; stops and sets the part's Cancelled soon after the
/// progress is cancelled.
void GrowSide(const GrowthSetup& setup, MapperWorkspace& w, LappedTextureResult& result, int side);

/// Grows both halves of a split mesh, each by the thread that claims it first: two tasks of
/// VTK's SMP pool, and the reporting thread, once its own half is grown, grows the other when
/// no worker has taken it yet, or else waits for it reporting progress. So progress keeps
/// coming while either half grows, and the result does not depend on which thread grew what.
void GrowBothSides(const GrowthSetup& setup, MapperWorkspace& w, LappedTextureResult& result);

/// The longest a growth on the reporting thread goes without reporting progress.
constexpr double ReportInterval = 0.02; // s

} // namespace detail
} // namespace texture
} // namespace lumen

#endif
