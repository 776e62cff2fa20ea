// A share of the time for the window's secondary work (the slice views' redraws, the coverage
// updates), so that while the endoscope flies it cannot eat the 3D view's frames: after a run
// that took d ms the next may start max(minimum, d / share) ms after this one ended. On a fast
// machine the minimum sets the rate; on a slow one (llvmpipe) the share does.
#ifndef lumenViewerBudget_h
#define lumenViewerBudget_h

#include <QElapsedTimer>
#include <QEvent>
#include <QObject>
#include <QOpenGLWindow>
#include <QTimer>

#include <algorithm>
#include <functional>
#include <utility>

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
  /// Adds `ms` to the last run's time: work it caused that ran later (see PresentationBooking).
  void Book(double ms) { this->LastMs += ms; }
  /// How long the last run took (ms; 0 before any).
  double GetLastMs() const { return this->LastMs; }

private:
  int MinimumMs;
  double Share;
  double LastMs = 0.0;
  bool HaveRun = false;
  QElapsedTimer Clock;
};

/// Secondary work on the event loop, spaced by a TimeBudget: Request() asks for a tick, which
/// comes as soon as the budget allows. The tick's work runs what it does inside the budget
/// (TimeBudget::Run) and returns true when more remains; the next tick is then spaced the same
/// way. The linked views' redraws use it.
class BudgetedTicks
{
public:
  BudgetedTicks(
    const QString& name, int minimumMs, double share, std::function<bool(TimeBudget&)> work)
    : Budget(minimumMs, share)
    , Work(std::move(work))
  {
    this->Timer.setObjectName(name);
    this->Timer.setSingleShot(true);
    QObject::connect(&this->Timer, &QTimer::timeout, [this] { this->Tick(); });
  }

  void Request()
  {
    if (!this->Timer.isActive())
    {
      this->Timer.start(this->Budget.Wait());
    }
  }
  TimeBudget* GetBudget() { return &this->Budget; }

private:
  void Tick()
  {
    // Not due yet: the last run's presentation was booked after the timer started.
    if (!this->Budget.Due() || this->Work(this->Budget))
    {
      this->Timer.start(this->Budget.Wait());
    }
  }

  TimeBudget Budget;
  std::function<bool(TimeBudget&)> Work;
  QTimer Timer;
};

/// Books the time `window` takes to present a frame into `budget`. A render into a Qt window
/// only asks for the frame to be shown; Qt paints and swaps it later, on the window's update
/// request, and that costs as much as the render on a software renderer. Without this the
/// budget would count half the work it allows. Owned by the window.
class PresentationBooking : public QObject
{
public:
  PresentationBooking(QOpenGLWindow* window, TimeBudget* budget)
    : QObject(window)
    , Budget(budget)
  {
    window->installEventFilter(this);
    QObject::connect(window, &QOpenGLWindow::frameSwapped, this,
      [this]
      {
        if (this->Timer.isValid())
        {
          this->Budget->Book(static_cast<double>(this->Timer.nsecsElapsed()) / 1e6);
          this->Timer.invalidate();
        }
      });
  }

  bool eventFilter(QObject*, QEvent* event) override
  {
    if (event->type() == QEvent::UpdateRequest)
    {
      this->Timer.start(); // the paint and the swap follow in this event's handling
    }
    return false;
  }

private:
  TimeBudget* Budget;
  QElapsedTimer Timer;
};

} // namespace viewer
} // namespace lumen

#endif
