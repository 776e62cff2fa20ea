// When a level-set front has stopped moving (not installed; ITK): the stopping rule of Lumen's
// evolution, kept in one place so the benchmark's whole-volume peer stops by the same rule.
//
// The RMS change of the level set rarely falls on noisy data, where the balloon keeps the front
// jittering at the wall, so the rule watches the inside volume instead. The net volume change
// alone is not enough: a front that runs along a narrow tube (up the esophagus from a seed in it)
// adds a few hundred voxels per window, far less than a small fraction of a stomach's volume, and
// a rule on the volume alone ends it half-way. What tells such a front from one settling at the
// wall is distance, not volume: over a long look-back, a settling front moves by less than a
// voxel, while the tip of a tube moves on. So the rule also counts the voxels that came inside
// during the look-back with none of their six neighbours inside at its start.
#ifndef lumenLevelSetConvergence_h
#define lumenLevelSetConvergence_h

#include <itkCommand.h>
#include <itkImage.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace lumen
{
namespace segmentation
{
namespace detail
{

template <class TFilter>
class FrontConvergence
{
public:
  /// Checks every `Step` iterations. Converged when over the last `Window` iterations the inside
  /// volume N changed by at most `tolerance` N, and at most `tolerance` N / 50 + 2 voxels came
  /// inside over the last `LookBack` iterations (or since the first check) at more than a voxel
  /// from the inside at that time. A tolerance of 0 disables the rule (the filter's iteration
  /// limit and RMS threshold still apply).
  static constexpr unsigned int Step = 10;
  static constexpr unsigned int Window = 20;
  static constexpr unsigned int LookBack = 100;

  FrontConvergence(TFilter* filter, double tolerance)
    : Filter(filter)
    , Tolerance(tolerance)
  {
    auto command = itk::SimpleMemberCommand<FrontConvergence>::New();
    command->SetCallbackFunction(this, &FrontConvergence::OnIteration);
    this->Tag = filter->AddObserver(itk::IterationEvent(), command);
  }
  ~FrontConvergence() { this->Filter->RemoveObserver(this->Tag); }
  FrontConvergence(const FrontConvergence&) = delete;
  FrontConvergence& operator=(const FrontConvergence&) = delete;

  /// Voxels between two calls of the tick in a check's pass over the front.
  static constexpr size_t TickVoxels = size_t(1) << 20;
  /// Called every TickVoxels voxels while a check counts the front, so progress is reported and
  /// a cancel seen during the count too, not only once per iteration.
  void SetTick(std::function<void()> tick) { this->Tick = std::move(tick); }

  /// True when this rule (not the iteration limit or the RMS threshold) ended the run.
  bool Converged() const { return this->Stopped; }

private:
  using Stamp = std::uint16_t;
  static constexpr Stamp Never = std::numeric_limits<Stamp>::max();

  void OnIteration()
  {
    const auto iterations = this->Filter->GetElapsedIterations();
    if (this->Tolerance <= 0.0 || iterations == 0 || iterations % Step != 0 || this->Stopped)
    {
      return;
    }
    const auto* phi = this->Filter->GetOutput();
    const float* v = phi->GetBufferPointer();
    const size_t n = phi->GetBufferedRegion().GetNumberOfPixels();
    if (this->First.size() != n)
    {
      this->First.assign(n, Never);
      this->Inside.clear();
    }
    // Checkpoint number at which each voxel was first seen inside.
    const auto check = static_cast<Stamp>(std::min<size_t>(this->Inside.size(), Never - 1));
    long long inside = 0;
    for (size_t i = 0; i < n; ++i)
    {
      this->MaybeTick(i);
      if (v[i] <= 0.0f)
      {
        ++inside;
        this->First[i] = std::min(this->First[i], check);
      }
    }
    this->Inside.push_back(inside);
    const size_t c = this->Inside.size();
    constexpr size_t back = Window / Step;
    if (c <= back)
    {
      return;
    }
    const double volume = static_cast<double>(inside);
    if (std::abs(this->Inside[c - 1] - this->Inside[c - 1 - back]) > this->Tolerance * volume)
    {
      return;
    }
    const Stamp start = static_cast<Stamp>(check >= LookBack / Step ? check - LookBack / Step : 0);
    if (this->Advanced(phi, start) <= this->Tolerance * volume / 50.0 + 2.0)
    {
      this->Stopped = true;
      this->Filter->SetNumberOfIterations(iterations);
    }
  }

  /// Voxels that came inside after checkpoint `start` with no face neighbour inside by then.
  template <class TImage>
  long long Advanced(const TImage* phi, Stamp start) const
  {
    const auto size = phi->GetBufferedRegion().GetSize();
    const size_t nx = size[0], ny = size[1], nz = size[2];
    const size_t sy = nx, sz = nx * ny;
    long long count = 0;
    for (size_t k = 0, i = 0; k < nz; ++k)
    {
      for (size_t j = 0; j < ny; ++j)
      {
        for (size_t x = 0; x < nx; ++x, ++i)
        {
          this->MaybeTick(i);
          if (this->First[i] == Never || this->First[i] <= start)
          {
            continue;
          }
          const bool near = (x > 0 && this->First[i - 1] <= start) ||
            (x + 1 < nx && this->First[i + 1] <= start) ||
            (j > 0 && this->First[i - sy] <= start) ||
            (j + 1 < ny && this->First[i + sy] <= start) ||
            (k > 0 && this->First[i - sz] <= start) || (k + 1 < nz && this->First[i + sz] <= start);
          count += near ? 0 : 1;
        }
      }
    }
    return count;
  }

  void MaybeTick(size_t voxel) const
  {
    if ((voxel & (TickVoxels - 1)) == 0 && voxel > 0 && this->Tick)
    {
      this->Tick();
    }
  }

  TFilter* Filter;
  std::function<void()> Tick;
  double Tolerance;
  unsigned long Tag = 0;
  bool Stopped = false;
  std::vector<Stamp> First;
  std::vector<long long> Inside;
};

} // namespace detail
} // namespace segmentation
} // namespace lumen

#endif
