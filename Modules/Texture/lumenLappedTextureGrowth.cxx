#include "lumenLappedTextureGrowth.h"

#include "lumenError.h"
#include "lumenLappedTextureStatistics.h"
#include "lumenLappedTextureStretch.h"

#include <vtkSMPTools.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

namespace lumen
{
namespace texture
{
namespace detail
{
namespace
{

using Clock = std::chrono::steady_clock;

enum SideStates
{
  NotStarted = 0,
  Growing = 1,
  Grown = 2
};

// Reports the fraction of triangles in finished patches, at most every ReportInterval (when
// `force` is false). Returns false when the progress was cancelled (the report throws then).
bool ReportFinished(
  const GrowthSetup& setup, const MapperWorkspace& w, Clock::time_point& last, bool force)
{
  const Clock::time_point now = Clock::now();
  if (!force && std::chrono::duration<double>(now - last).count() < ReportInterval)
  {
    return true;
  }
  last = now;
  const double done = static_cast<double>(w.Finished.load(std::memory_order_relaxed)) /
    static_cast<double>(setup.NumberOfTriangles);
  try
  {
    setup.Reporter->Report(
      setup.ProgressBegin + (setup.ProgressEnd - setup.ProgressBegin) * std::min(done, 1.0));
  }
  catch (const lumen::CancelledError&)
  {
    return false;
  }
  return true;
}

// The arrays the growth reads and writes at every step, copied into a local of the growth
// loop: as members they would be loaded again after every store through a `signed char*` (which
// may alias anything), as a local they stay in registers.
struct HotArrays
{
  const double* Points;
  const vtkIdType* Conn;
  const std::int32_t* Neighbor;
  const signed char* Grower;
  std::int32_t* PatchOf;
  std::int32_t* CornerPoint;
  float* AreaDistortion;
  float* AngleDistortion;
  signed char* Orientation;
  std::array<std::int32_t, 2>* Placed;
  std::int32_t Stamp;
  int Side;
};

// The growth of one side's patches (see GrowSide).
class SideGrowth
{
public:
  SideGrowth(const GrowthSetup& setup, MapperWorkspace& w, LappedTextureResult& result, int side);

  void Run();

private:
  vtkIdType NextSeed();
  void GrowPatch(vtkIdType seed, vtkIdType patch);
  void AcceptSeed(const HotArrays& h, vtkIdType seed, vtkIdType patch);
  bool Step(const HotArrays& h, vtkIdType t, vtkIdType parentEdge, vtkIdType patch);
  void Accept(const HotArrays& h, vtkIdType t, vtkIdType parent, vtkIdType patch,
    signed char orient, const Vec2* corner, const Vec3* xyz, const std::int32_t* point,
    bool measured, double s1, double s2, double det, double twiceArea);
  bool BoundaryIsSimple(vtkIdType patch, std::int32_t firstPoint);
  void Retract(vtkIdType seed, vtkIdType patch, std::int32_t firstPoint, size_t seedsBefore,
    vtkIdType flippedBefore);
  void ClosePatch(vtkIdType seed, std::int32_t firstPoint);

  Vec3 P(vtkIdType v) const
  {
    const double* p = this->Setup.Points + 3 * v;
    return Vec3(p[0], p[1], p[2]);
  }
  Vec2 PlaneOf(std::int32_t point) const
  {
    const auto& q = this->PointPlane[point];
    return Vec2(q[0], q[1]);
  }
  std::int32_t Place(const HotArrays& h, vtkIdType v, vtkIdType patch, const Vec2& uv)
  {
    const std::int32_t point = static_cast<std::int32_t>(this->PointSource.size());
    h.Placed[v] = { h.Stamp + static_cast<std::int32_t>(patch), point };
    this->PointSource.push_back(static_cast<std::int32_t>(v));
    this->PointPlane.push_back({ uv.x(), uv.y() });
    return point;
  }

  const GrowthSetup& Setup;
  const LappedTextureParameters& Parameters;
  MapperWorkspace& W;
  LappedTextureResult& Result;
  GrowthPart& S;
  HotArrays Hot;
  // Side 0 writes the result's own arrays, side 1 its part's.
  std::vector<std::int32_t>& PointSource;
  std::vector<std::array<double, 2>>& PointPlane;
  std::vector<std::array<float, 2>>& PointTCoords;
  std::vector<PatchInfo>& Patches;
  // Each patch's random rotation is drawn as it closes, from its side's own generator (side
  // 1's seeded apart), so the texture coordinates are made while its points are at hand.
  std::mt19937 Random;
  std::uniform_real_distribution<double> AngleDistribution{ 0.0, 2.0 * M_PI };
  bool Checking = false; // the per-step overlap test is on
  size_t SeedHead = 0;
  vtkIdType NextUnvisited = 0;
  vtkIdType PatchCount = 0;
  bool Reports = false; // this side grows on the reporting thread
  Clock::time_point LastReport = Clock::now();
  double Surface = 0.0;
};

SideGrowth::SideGrowth(
  const GrowthSetup& setup, MapperWorkspace& w, LappedTextureResult& result, int side)
  : Setup(setup)
  , Parameters(*setup.Parameters)
  , W(w)
  , Result(result)
  , S(w.Parts[side])
  , PointSource(side == 0 ? result.PointSource : w.Parts[side].PointSource)
  , PointPlane(side == 0 ? result.PointPlane : w.Parts[side].PointPlane)
  , PointTCoords(side == 0 ? result.PointTCoords : w.Parts[side].PointTCoords)
  , Patches(side == 0 ? result.Patches : w.Parts[side].Patches)
  , Random(side == 0 ? setup.Parameters->Seed : setup.Parameters->Seed ^ 0x9E3779B9u)
{
  const vtkIdType nt = setup.NumberOfTriangles;
  const vtkIdType np = setup.NumberOfPoints;
  GrowthPart& s = this->S;
  s.Finite = true;
  if (side == 1)
  {
    this->PointSource.clear();
    this->PointPlane.clear();
    this->PointTCoords.clear();
    this->Patches.clear();
    this->PointSource.reserve(np - np / 4);
    this->PointPlane.reserve(np - np / 4);
    this->PointTCoords.reserve(np - np / 4);
  }
  s.Stamp = s.NextStamp;
  s.NextStamp += static_cast<std::int32_t>(nt); // a call's patch ids are below nt
  s.Seeds.clear();
  s.Seeds.reserve(nt / 8);
  s.Front.clear();
  s.Flipped = 0;
  s.Grown = 0;
  s.Cancelled = false;
  for (int metric = 0; metric < 2; ++metric)
  {
    s.KeyHistogram[metric].assign(setup.Split ? KeyBuckets : 0, 0);
    s.KeySum[metric] = 0.0;
    s.KeyCount[metric] = 0;
  }
  this->Hot = { setup.Points, setup.Connectivity, setup.EdgeNeighbor, w.Grower.data(),
    result.PatchOfTriangle.data(), result.CornerPoint.data(), result.AreaDistortion.data(),
    result.AngleDistortion.data(), w.Orientation.data(), s.Placed.data(), s.Stamp, side };
  this->Checking = this->Parameters.CheckOverlap;
  this->Reports = std::this_thread::get_id() == setup.ReportingThread;
}

// The next seed: the first still uncovered triangle a previous patch stopped at (so
// neighbouring patches line up), or the next uncovered triangle (another component); -1 when
// every triangle of this side is covered.
vtkIdType SideGrowth::NextSeed()
{
  GrowthPart& s = this->S;
  const std::int32_t* const patchOf = this->Hot.PatchOf;
  while (this->SeedHead < s.Seeds.size())
  {
    const vtkIdType candidate = s.Seeds[this->SeedHead++];
    if (patchOf[candidate] < 0)
    {
      return candidate;
    }
  }
  const vtkIdType nt = this->Setup.NumberOfTriangles;
  while (this->NextUnvisited < nt)
  {
    const vtkIdType t = this->NextUnvisited++;
    if (this->Hot.Grower[t] == this->Hot.Side && patchOf[t] < 0)
    {
      return t;
    }
  }
  return -1;
}

void SideGrowth::Run()
{
  GrowthPart& s = this->S;
  const Progress& progress = *this->Setup.Reporter;
  const bool checkOverlap = this->Parameters.CheckOverlap;
  // A report as the growth starts: setting the side up took its time too.
  if (this->Reports && !ReportFinished(this->Setup, this->W, this->LastReport, true))
  {
    s.Cancelled = true;
    return;
  }
  while (true)
  {
    const vtkIdType seed = this->NextSeed();
    if (seed < 0)
    {
      break;
    }
    if (progress.IsCancelled())
    {
      s.Cancelled = true;
      return;
    }
    const vtkIdType patch = static_cast<vtkIdType>(this->Patches.size());
    const std::int32_t firstPoint = static_cast<std::int32_t>(this->PointSource.size());
    const size_t seedsBefore = s.Seeds.size();
    const vtkIdType flippedBefore = s.Flipped;
    // The overlap test deferred (PatchBoundary): the patch is grown without it, then its
    // boundary is checked, and only a patch whose boundary is not one simple closed curve is
    // grown again with the per-step test. The same patches either way.
    this->Checking = checkOverlap && !this->Parameters.DeferOverlapTest;
    this->GrowPatch(seed, patch);
    if (checkOverlap && !this->Checking &&
      !(s.Flipped == flippedBefore && this->BoundaryIsSimple(patch, firstPoint)))
    {
      this->Retract(seed, patch, firstPoint, seedsBefore, flippedBefore);
      this->Checking = true;
      this->GrowPatch(seed, patch);
    }
    this->ClosePatch(seed, firstPoint);
    this->W.Finished.fetch_add(this->PatchCount, std::memory_order_relaxed);
    if (this->Reports && !ReportFinished(this->Setup, this->W, this->LastReport, false))
    {
      s.Cancelled = true;
      return;
    }
  }
}

// Grows one patch breadth-first from `seed` over the dual graph, each triangle unfolded across
// the edge it was reached by, until the patch size, the stretch bound, a fold or (when
// checking) an overlap stops it.
void SideGrowth::GrowPatch(vtkIdType seed, vtkIdType patch)
{
  const HotArrays h = this->Hot;
  GrowthPart& s = this->S;
  this->PatchCount = 0;
  s.Front.clear();
  s.PatchArea.clear();
  s.PatchAngle.clear();
  s.Rim.clear();
  s.Twisted = false;
  this->Surface = 0.0;
  this->AcceptSeed(h, seed, patch);
  size_t frontHead = 0;
  while (frontHead < s.Front.size())
  {
    // The front is a queue, so what comes next is known: fetch the vertex ids eight entries
    // ahead and, from those fetched before, the positions and placements four ahead (the mesh
    // is far larger than the cache, and each step would otherwise wait for them).
    if (frontHead + 8 < s.Front.size())
    {
      __builtin_prefetch(h.Conn + 3 * static_cast<vtkIdType>(s.Front[frontHead + 8][0]));
      __builtin_prefetch(h.Neighbor + 3 * static_cast<vtkIdType>(s.Front[frontHead + 8][0]));
    }
    if (frontHead + 4 < s.Front.size())
    {
      const vtkIdType* ahead = h.Conn + 3 * static_cast<vtkIdType>(s.Front[frontHead + 4][0]);
      for (int k = 0; k < 3; ++k)
      {
        __builtin_prefetch(h.Points + 3 * ahead[k]);
        __builtin_prefetch(h.Placed + ahead[k]);
      }
    }
    const auto [t, parentEdge] = s.Front[frontHead++];
    if (h.PatchOf[t] >= 0)
    {
      continue;
    }
    if (!this->Step(h, t, parentEdge, patch))
    {
      s.Seeds.push_back(t); // the patch size, overlap, stretch or fold stopped it here
    }
  }
}

// The seed triangle in its own plane: a at the origin, b on the x axis, c above it, the
// triangle centred.
void SideGrowth::AcceptSeed(const HotArrays& h, vtkIdType seed, vtkIdType patch)
{
  const vtkIdType* sc = h.Conn + 3 * seed;
  const Vec3 xyz[3] = { this->P(sc[0]), this->P(sc[1]), this->P(sc[2]) };
  const Vec3 &a = xyz[0], &b = xyz[1], &c = xyz[2];
  const Vec3 e1 = (b - a).normalized();
  const Vec3 e2 = (b - a).cross(c - a).normalized().cross(e1);
  const Vec2 ua(0.0, 0.0), ub((b - a).norm(), 0.0), uc((c - a).dot(e1), (c - a).dot(e2));
  const Vec2 centre = (ua + ub + uc) / 3.0;
  const Vec2 tri[3] = { ua - centre, ub - centre, uc - centre };
  std::int32_t point[3];
  for (int k = 0; k < 3; ++k)
  {
    point[k] = this->Place(h, sc[k], patch, tri[k]);
  }
  if (this->Checking)
  {
    this->S.Grid.Reset(this->Setup.Radius, this->Setup.CellSize);
  }
  this->Accept(h, seed, -1, patch, 1, tri, xyz, point, false, 0.0, 0.0, 0.0, 0.0);
}

// One breadth-first step into triangle t across its parent's half-edge `parentEdge`: unfolds
// its free vertex (or closes onto the one placed already) and accepts it when it stays within
// the patch size and the stretch bound and neither folds nor (when checking) overlaps. Returns
// whether it was accepted.
LUMEN_HOT_INLINE bool SideGrowth::Step(
  const HotArrays& h, vtkIdType t, vtkIdType parentEdge, vtkIdType patch)
{
  const double radius = this->Setup.Radius;
  const double maxStretch = this->Parameters.MaxStretch;
  const vtkIdType parent = parentEdge / 3;
  const EdgeStep step = StepAcross(h.Conn, t, parentEdge);
  const vtkIdType va = step.A, vb = step.B, vc = step.C, vf = step.F;
  const int fi = step.FreeCorner;
  const int fi1 = fi == 2 ? 0 : fi + 1, fi2 = fi == 0 ? 2 : fi - 1;
  const bool sameWinding = step.SameWinding;
  const signed char orient =
    static_cast<signed char>(sameWinding ? h.Orientation[parent] : -h.Orientation[parent]);
  const std::int32_t pa = h.Placed[va][1], pb = h.Placed[vb][1], pcc = h.Placed[vc][1];
  const Vec2 ua = this->PlaneOf(pa), ub = this->PlaneOf(pb), uc = this->PlaneOf(pcc);
  const Vec3 xa = this->P(va), xb = this->P(vb), xf = this->P(vf);

  Vec2 uf;
  std::int32_t pf = -1;
  ChildFrame frame{};
  const bool isNew = h.Placed[vf][0] != h.Stamp + patch;
  if (isNew)
  {
    uf = UnfoldedUV(xa, xb, this->P(vc), xf, ua, ub, uc, frame);
    if (uf.squaredNorm() > radius * radius)
    {
      return false; // the patch size
    }
  }
  else
  {
    pf = h.Placed[vf][1];
    uf = this->PlaneOf(pf);
  }
  // Fold: the free vertex must land across the shared edge from the parent's third vertex.
  const double sideC = Cross2(ub - ua, uc - ua);
  const double sideF = Cross2(ub - ua, uf - ua);
  bool ok = sideC * sideF < 0.0;
  // The child's corners in its own order: f, then b, a or a, b.
  Vec2 corner[3];
  Vec3 xyz[3];
  corner[fi] = uf;
  xyz[fi] = xf;
  corner[fi1] = sameWinding ? ub : ua;
  xyz[fi1] = sameWinding ? xb : xa;
  corner[fi2] = sameWinding ? ua : ub;
  xyz[fi2] = sameWinding ? xa : xb;
  double s1 = 0.0, s2 = 0.0, det = 0.0, twiceArea = 0.0;
  if (ok && !isNew)
  {
    // Closing onto an already placed vertex: the map can stretch or flip. (A newly placed
    // vertex extends the parent's map by a rotation, so the child has the parent's stretch
    // and, across the edge, its orientation.)
    Stretch(xyz[0], xyz[1], xyz[2], corner[0], corner[1], corner[2], s1, s2, det, twiceArea);
    ok = det * orient > 0.0 && s1 <= maxStretch && s2 * maxStretch >= 1.0;
  }
  if (ok && this->Checking)
  {
    ok = !this->S.Grid.Overlaps(corner, ua, ub, static_cast<std::int32_t>(parentEdge), h.PatchOf,
      static_cast<std::int32_t>(patch), this->Setup.Tolerance);
  }
  if (!ok)
  {
    return false; // overlap, stretch or fold
  }
  if (isNew)
  {
    pf = this->Place(h, vf, patch, uf);
    // Measured in the frame the unfolding built: corners (a, b, f), which is the child's own
    // order turned round when it runs the shared edge b -> a.
    StretchInFrame(frame.X1, frame.X2, frame.Y2, frame.D2Squared, frame.InvX1, frame.InvY2, ua, ub,
      uf, s1, s2, det, twiceArea);
    det = sameWinding ? -det : det;
  }
  std::int32_t point[3];
  point[fi] = pf;
  point[fi1] = sameWinding ? pb : pa;
  point[fi2] = sameWinding ? pa : pb;
  this->Accept(h, t, parent, patch, orient, corner, xyz, point, true, s1, s2, det, twiceArea);
  return true;
}

// Accepting a triangle also measures it (its corners are at hand): distortion, flip, area.
// corner, xyz and point: its corners in its own order (plane, surface, output point).
// `measured` says s1, s2, det and twiceArea already hold this triangle's measure (taken by the
// closing check on the same corners). `parent` is the triangle it was reached from (-1 for the
// seed). Its edges go to the front (towards triangles of this side not yet in a patch), to the
// overlap grid (when checking) or to the rim (the deferred test's boundary candidates).
LUMEN_HOT_INLINE void SideGrowth::Accept(const HotArrays& h, vtkIdType t, vtkIdType parent,
  vtkIdType patch, signed char orient, const Vec2* corner, const Vec3* xyz,
  const std::int32_t* point, bool measured, double s1, double s2, double det, double twiceArea)
{
  GrowthPart& s = this->S;
  h.PatchOf[t] = static_cast<std::int32_t>(patch);
  h.Orientation[t] = orient;
  if (!measured)
  {
    Stretch(xyz[0], xyz[1], xyz[2], corner[0], corner[1], corner[2], s1, s2, det, twiceArea);
  }
  s.Flipped += det * orient <= 0.0 ? 1 : 0;
  const float area = static_cast<float>(std::abs(s1 * s2 - 1.0));
  const float angle = static_cast<float>(s2 > 0.0 ? s1 / s2 - 1.0 : HUGE_VAL);
  h.AreaDistortion[t] = area;
  h.AngleDistortion[t] = angle;
  s.PatchArea.push_back(area);
  s.PatchAngle.push_back(angle);
  this->Surface += 0.5 * twiceArea;
  const vtkIdType* c = h.Conn + 3 * t;
  for (int k = 0; k < 3; ++k)
  {
    const int k1 = k == 2 ? 0 : k + 1;
    h.CornerPoint[3 * t + k] = point[k];
    const std::int32_t n = h.Neighbor[3 * t + k];
    // The other side's triangles are not read: another thread writes them.
    const bool mine = n >= 0 && h.Grower[n] == h.Side;
    const std::int32_t across = mine ? h.PatchOf[n] : -1;
    if (mine && across < 0)
    {
      // Stored member by member: an array built on the stack and copied whole is two 4-byte
      // stores read back as one 8-byte load, which cannot be forwarded (a stall).
      auto& entry = s.Front.emplace_back();
      entry[0] = n;
      entry[1] = static_cast<std::int32_t>(3 * t + k);
    }
    if (mine && across == patch)
    {
      // Inside the patch, unless the two run the edge the same way in the plane (a patch round
      // a twisted strip); the parent runs it the other way (the fold check).
      if (!this->Checking && n != parent)
      {
        const vtkIdType* cn = h.Conn + 3 * n;
        const vtkIdType u = c[k], v = c[k1];
        const bool agree =
          (cn[0] == v && cn[1] == u) || (cn[1] == v && cn[2] == u) || (cn[2] == v && cn[0] == u);
        s.Twisted = s.Twisted || agree != (orient == h.Orientation[n]);
      }
      continue;
    }
    if (this->Checking)
    {
      s.Grid.Add(
        corner[k], corner[k1], mine && across < 0 ? n : -1, static_cast<std::int32_t>(3 * t + k));
    }
    else
    {
      // On the boundary, with the patch on its left, unless n joins later.
      const bool forward = orient > 0;
      auto& rim = s.Rim.emplace_back(); // member by member, as the front's entries
      rim[0] = forward ? point[k] : point[k1];
      rim[1] = forward ? point[k1] : point[k];
      rim[2] = mine && across < 0 ? n : -1;
    }
  }
  ++this->PatchCount;
}

// Whether the finished patch's boundary is one simple closed curve (PatchBoundary): its rim
// edges but those whose triangle across joined the patch later.
bool SideGrowth::BoundaryIsSimple(vtkIdType patch, std::int32_t firstPoint)
{
  GrowthPart& s = this->S;
  if (s.Twisted)
  {
    return false;
  }
  PatchBoundary& boundary = s.Boundary;
  boundary.Reset(static_cast<int>(this->PointSource.size()) - firstPoint, this->Setup.Radius,
    this->Setup.CellSize);
  for (const auto& [from, to, across] : s.Rim)
  {
    if (across < 0 || this->Hot.PatchOf[across] != patch)
    {
      boundary.Add(from - firstPoint, to - firstPoint, this->PlaneOf(from), this->PlaneOf(to));
    }
  }
  return boundary.IsOneSimpleLoop(this->Setup.Tolerance);
}

// Undoes a patch grown without the overlap test, to grow it again with the test: its triangles
// (the seed and those of the front it took), its points and the seeds it left.
void SideGrowth::Retract(vtkIdType seed, vtkIdType patch, std::int32_t firstPoint,
  size_t seedsBefore, vtkIdType flippedBefore)
{
  GrowthPart& s = this->S;
  std::int32_t* const patchOf = this->Hot.PatchOf;
  patchOf[seed] = -1;
  for (const auto& entry : s.Front)
  {
    if (patchOf[entry[0]] == patch)
    {
      patchOf[entry[0]] = -1;
    }
  }
  for (size_t point = firstPoint; point < this->PointSource.size(); ++point)
  {
    this->Hot.Placed[this->PointSource[point]][0] = -1;
  }
  this->PointSource.resize(firstPoint);
  this->PointPlane.resize(firstPoint);
  s.Seeds.resize(seedsBefore);
  s.Flipped = flippedBefore;
}

// A patch is finished: into the texture square (centred, at texels per mm, randomly rotated),
// its distortion summarised and, for a split mesh, its distortions added to the side's
// histograms for the mesh's percentiles.
void SideGrowth::ClosePatch(vtkIdType seed, std::int32_t firstPoint)
{
  GrowthPart& s = this->S;
  PatchInfo info;
  info.Seed = seed;
  info.NumberOfTriangles = this->PatchCount;
  s.Grown += this->PatchCount;
  info.Area = this->Surface;
  info.Rotation = this->Parameters.RandomRotation ? this->AngleDistribution(this->Random) : 0.0;
  const double texScaleU = this->Setup.TexScaleU, texScaleV = this->Setup.TexScaleV;
  const double ca = std::cos(info.Rotation), sa = std::sin(info.Rotation);
  bool finite = true;
  for (size_t point = firstPoint; point < this->PointSource.size(); ++point)
  {
    const auto& uv = this->PointPlane[point];
    const std::array<float, 2> tcoords = { static_cast<float>(
                                             0.5 + texScaleU * (ca * uv[0] - sa * uv[1])),
      static_cast<float>(0.5 + texScaleV * (sa * uv[0] + ca * uv[1])) };
    this->PointTCoords.push_back(tcoords);
    finite = finite && std::isfinite(tcoords[0]) && std::isfinite(tcoords[1]);
  }
  s.Finite = s.Finite && finite;
  if (this->Setup.Split)
  {
    for (int metric = 0; metric < 2; ++metric)
    {
      std::uint32_t* const histogram = s.KeyHistogram[metric].data();
      double sum = 0.0;
      size_t count = 0;
      for (const float x : metric == 0 ? s.PatchArea : s.PatchAngle)
      {
        if (!std::isnan(x))
        {
          ++histogram[OrderedKey(x) >> 16];
          sum += x;
          ++count;
        }
      }
      s.KeySum[metric] += sum;
      s.KeyCount[metric] += count;
    }
  }
  info.Distortion = Summarise(s.PatchArea, s.PatchAngle);
  this->Patches.push_back(info);
}

} // namespace

void PreparePlacements(const GrowthSetup& setup, MapperWorkspace& w, int sides)
{
  const vtkIdType nt = setup.NumberOfTriangles;
  const auto np = static_cast<size_t>(setup.NumberOfPoints);
  for (int side = 0; side < sides; ++side)
  {
    GrowthPart& s = w.Parts[side];
    if (s.Placed.size() == np && s.NextStamp <= std::numeric_limits<std::int32_t>::max() - nt)
    {
      continue;
    }
    // Filled a piece at a time with a report between pieces.
    constexpr size_t Piece = size_t(1) << 20;
    s.Placed.clear();
    s.Placed.reserve(np);
    for (size_t v = 0; v < np; v += Piece)
    {
      s.Placed.insert(s.Placed.end(), std::min(Piece, np - v), { -1, 0 });
      setup.Reporter->Report(setup.ProgressBegin);
    }
    s.NextStamp = 0;
  }
}

void GrowSide(const GrowthSetup& setup, MapperWorkspace& w, LappedTextureResult& result, int side)
{
  SideGrowth growth(setup, w, result, side);
  growth.Run();
}

namespace
{

bool Claim(std::atomic<int>& state)
{
  int expected = NotStarted;
  return state.compare_exchange_strong(expected, Growing);
}

// Grows `side` unless another thread claimed it first; on the reporting thread then sees to the
// other side: grows it when nobody has, else reports progress until it is grown.
void GrowClaimedSide(
  const GrowthSetup& setup, MapperWorkspace& w, LappedTextureResult& result, int side)
{
  if (!Claim(w.SideState[side]))
  {
    return;
  }
  GrowSide(setup, w, result, side);
  w.SideState[side].store(Grown, std::memory_order_release);
  if (std::this_thread::get_id() != setup.ReportingThread)
  {
    return;
  }
  const int other = 1 - side;
  if (Claim(w.SideState[other]))
  {
    GrowSide(setup, w, result, other);
    w.SideState[other].store(Grown, std::memory_order_release);
    return;
  }
  // A worker grows it: wait, reporting. A cancel needs no action here, the worker sees it too.
  Clock::time_point last = Clock::now();
  while (w.SideState[other].load(std::memory_order_acquire) != Grown)
  {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ReportFinished(setup, w, last, false);
  }
}

} // namespace

void GrowBothSides(const GrowthSetup& setup, MapperWorkspace& w, LappedTextureResult& result)
{
  w.SideState[0].store(NotStarted);
  w.SideState[1].store(NotStarted);
  vtkSMPTools::For(0, 2, 1,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType side = begin; side < end; ++side)
      {
        GrowClaimedSide(setup, w, result, static_cast<int>(side));
      }
    });
}

} // namespace detail
} // namespace texture
} // namespace lumen
