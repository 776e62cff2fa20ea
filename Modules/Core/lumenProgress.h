// Progress reporting and cancellation shared by every stage. A long step takes a Progress by
// value, calls Report(fraction) now and then, and hands Sub(begin, end) to the steps it calls so
// each reports 0..1 of its own share. The CLI draws a bar from the callback; the viewer moves a
// progress dialog and sets the cancel flag from its Cancel button.
#ifndef lumenProgress_h
#define lumenProgress_h

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace lumen
{

class Progress
{
public:
  /// Receives the overall fraction in [0, 1] and the name of the running stage.
  using Callback = std::function<void(double fraction, const std::string& stage)>;

  /// A progress that reports nowhere and cannot be cancelled.
  Progress() = default;
  explicit Progress(Callback callback, std::shared_ptr<std::atomic<bool>> cancel = nullptr);

  /// Reports the fraction (clamped to [0, 1]) of this step's share done. Throws CancelledError
  /// when cancellation was requested, so the caller unwinds without writing anything.
  void Report(double fraction) const;

  /// True once cancellation was requested.
  bool IsCancelled() const;

  /// Throws CancelledError when cancellation was requested.
  void CheckCancelled() const;

  /// A progress for a sub-step that covers [begin, end] of this one, named `stage` (empty: keep).
  Progress Sub(double begin, double end, const std::string& stage = {}) const;

  const std::string& GetStage() const { return this->Stage; }

private:
  Callback Receiver;
  std::shared_ptr<std::atomic<bool>> Cancel;
  double Begin = 0.0;
  double End = 1.0;
  std::string Stage;
};

} // namespace lumen

#endif
