// For the Mesh and Texture stages' own loops: a fixed two-way split of a loop for the dual graph
// and the lapped texture mapping, whose results must not depend on the machine or the thread
// count.
#ifndef lumenTwoHalves_h
#define lumenTwoHalves_h

#include "lumenError.h"
#include "lumenProgress.h"

#include <vtkSMPTools.h>
#include <vtkType.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace lumen
{
namespace mesh
{
namespace detail
{

/// Runs body(begin, end, half) over [0, n) in two fixed halves, as two tasks of VTK's SMP pool
/// (TBB here): an idle worker takes one, and when none is free (a loaded machine) the calling
/// thread runs both instead of waiting for a thread to be scheduled. Below `minimum` both halves
/// run on the calling thread. The split does not depend on the machine, so neither does the
/// result. body must not throw.
template <class Body>
void TwoHalves(vtkIdType n, vtkIdType minimum, Body&& body)
{
  const vtkIdType middle = n / 2;
  auto half = [&](vtkIdType h)
  {
    if (h == 0)
    {
      body(vtkIdType(0), middle, 0);
    }
    else
    {
      body(middle, n, 1);
    }
  };
  if (n < minimum)
  {
    half(0);
    half(1);
    return;
  }
  vtkSMPTools::For(0, 2, 1,
    [&half](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType h = begin; h < end; ++h)
      {
        half(h);
      }
    });
}

/// Progress and cancellation from inside a TwoHalves body, which runs on either thread and must
/// not throw: each half calls Step(i) as it goes, which every Interval items adds them to a
/// count shared by the halves, reports the count's share of [begin, end] when on the thread
/// that made the HalvesProgress (a report reaches the caller's observers) and returns false
/// once the progress is cancelled. After the loop, CheckCancelled throws lumen::CancelledError
/// when a half stopped.
class HalvesProgress
{
public:
  static constexpr vtkIdType Interval = 65536;

  HalvesProgress(const Progress& progress, vtkIdType n, double begin = 0.0, double end = 1.0)
    : Reporter(progress)
    , Total(n > 0 ? static_cast<double>(n) : 1.0)
    , Begin(begin)
    , End(end)
    , Caller(std::this_thread::get_id())
  {
  }

  /// Call with the loop's index; cheap except every Interval items.
  bool Step(vtkIdType i)
  {
    if (i % Interval != 0 || i == 0)
    {
      return true;
    }
    const double done = static_cast<double>(this->Done.fetch_add(Interval) + Interval);
    if (this->Reporter.IsCancelled())
    {
      return false;
    }
    if (std::this_thread::get_id() == this->Caller)
    {
      try
      {
        this->Reporter.Report(
          this->Begin + (this->End - this->Begin) * std::min(done / this->Total, 1.0));
      }
      catch (const CancelledError&)
      {
        return false;
      }
    }
    return true;
  }

  void CheckCancelled() const { this->Reporter.CheckCancelled(); }

private:
  const Progress& Reporter;
  const double Total;
  const double Begin, End;
  const std::thread::id Caller;
  std::atomic<vtkIdType> Done{ 0 };
};

/// Resizes v to n in steps of a few MB, reporting `progress` (at `fraction`) after each: the
/// first touch of fresh memory takes long enough on a large mesh to be worth a report (and a
/// look at the cancel flag, as Report throws lumen::CancelledError once cancelled).
template <class T>
void ResizeInSteps(std::vector<T>& v, size_t n, const Progress& progress, double fraction)
{
  constexpr size_t Step = (size_t(8) << 20) / sizeof(T);
  if (n > v.size() + Step)
  {
    v.reserve(n);
    while (v.size() + Step < n)
    {
      v.resize(v.size() + Step);
      progress.Report(fraction);
    }
  }
  v.resize(n);
}

} // namespace detail
} // namespace mesh
} // namespace lumen

#endif
