// First-hit ray casts against a triangle surface from many threads at once, shared by the
// coverage (is the wall between the camera and a triangle?) and the unfolded view (where does a
// ray across the lumen meet the wall?). vtkStaticCellLocator keeps per-query state of its own, so
// each thread gets its own locator over the same surface, built the first time that thread casts.
// Also finds the cells near a point (the unfolded view cuts the wall with each sample's plane).
#ifndef lumenRayCaster_h
#define lumenRayCaster_h

#include <vtkSmartPointer.h>
#include <vtkType.h>

#include <array>
#include <memory>

class vtkIdList;
class vtkPolyData;

namespace lumen
{
namespace rendering
{

class RayCaster
{
public:
  /// The surface must stay unchanged while the caster lives (it keeps a reference).
  explicit RayCaster(vtkPolyData* surface);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// The cell the segment from `from` to `to` meets nearest to `from`, or -1. `hit` receives the
  /// point and `t` its parameter along the segment (0 at from, 1 at to). Thread-safe.
  vtkIdType Cast(const std::array<double, 3>& from, const std::array<double, 3>& to,
    std::array<double, 3>* hit = nullptr, double* t = nullptr) const;

  /// The cells that may come within `radius` of `centre` (every cell that does, and some that
  /// do not): those whose centroid is within `radius` plus the largest cell's reach from its
  /// centroid. A static point locator over the centroids, built once. Thread-safe.
  void CellsNear(const std::array<double, 3>& centre, double radius, vtkIdList* cells) const;

  /// CellsNear, less those too far from the plane through `centre` with unit normal `normal`
  /// to cross it (centroid farther than the largest cell's reach). Thread-safe.
  void CellsNearPlane(const std::array<double, 3>& centre, const std::array<double, 3>& normal,
    double radius, vtkIdList* cells) const;

private:
  struct Internals;
  std::unique_ptr<Internals> I;
};

} // namespace rendering
} // namespace lumen

#endif
