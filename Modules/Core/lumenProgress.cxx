#include "lumenProgress.h"

#include "lumenError.h"

#include <algorithm>
#include <utility>

namespace lumen
{

Progress::Progress(Callback callback, std::shared_ptr<std::atomic<bool>> cancel)
  : Receiver(std::move(callback))
  , Cancel(std::move(cancel))
{
}

void Progress::Report(double fraction) const
{
  this->CheckCancelled();
  if (this->Receiver)
  {
    const double f = std::clamp(fraction, 0.0, 1.0);
    this->Receiver(this->Begin + f * (this->End - this->Begin), this->Stage);
  }
}

bool Progress::IsCancelled() const
{
  return this->Cancel && this->Cancel->load();
}

void Progress::CheckCancelled() const
{
  if (this->IsCancelled())
  {
    throw CancelledError();
  }
}

Progress Progress::Sub(double begin, double end, const std::string& stage) const
{
  Progress sub = *this;
  const double span = this->End - this->Begin;
  sub.Begin = this->Begin + std::clamp(begin, 0.0, 1.0) * span;
  sub.End = this->Begin + std::clamp(end, 0.0, 1.0) * span;
  if (!stage.empty())
  {
    sub.Stage = stage;
  }
  return sub;
}

} // namespace lumen
