// A share of the time for the window's secondary work (the slice views' redraws, the coverage
// updates), so that while the endoscope flies it cannot eat the 3D view's frames: after a run
// that took d ms the next may start max(minimum, d / share) ms after this one ended. On a fast
// machine the minimum sets the rate; on a slow one (llvmpipe) the share does.
#ifndef lumenViewerBudget_h
#define lumenViewerBudget_h

#include <QElapsedTimer>

#include <algorithm>

namespace lumen
{
namespace viewer
{

class TimeBudget
{
public:
  /// `minimumMs` >= 0; `share` in (0, 1].
  TimeBudget(int minimumMs, double share)
    : MinimumMs(minimumMs)
    , Share(share)
  {
    this->Clock.start();
  }

  /// Milliseconds from now until the next run may start (0: it may start now).
  int Wait() const
  {
    if (!this->HaveRun)
    {
      return 0;
    }
    const double interval = std::max<double>(this->MinimumMs, this->LastMs / this->Share);
    return std::max(0, static_cast<int>(interval - static_cast<double>(this->Clock.elapsed())));
  }
  bool Due() const { return this->Wait() == 0; }

  /// Runs `work` now and books the time it took.
  template <class Work>
  void Run(Work&& work)
  {
    QElapsedTimer timer;
    timer.start();
    work();
    this->LastMs = static_cast<double>(timer.nsecsElapsed()) / 1e6;
    this->HaveRun = true;
    this->Clock.restart();
  }
  /// How long the last run took (ms; 0 before any).
  double GetLastMs() const { return this->LastMs; }

private:
  int MinimumMs;
  double Share;
  double LastMs = 0.0;
  bool HaveRun = false;
  QElapsedTimer Clock;
};

} // namespace viewer
} // namespace lumen

#endif
