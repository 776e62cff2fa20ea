// Leak detection for a level-set front (not installed; ITK): a front that breaks through a thin
// wall or a partial-volume gap into a large region of the same intensity (an airway front into the
// lung parenchyma, a bowel front into fat under a band set too wide) does not settle at a wall.
// The watcher checks the inside volume every `Step` iterations (as FrontConvergence does) and
// calls it a leak when
// - the volume passes the organ's bound, or
// - the volume added per check has grown explosively: to more than `growth` times the least added
//   in one of the `Window` checks before (and to at least 2 % of the volume). A front running along
//   a tube adds about the same volume per check, one settling at the wall less and less; a front
//   through a breach adds a shell around it that grows with every check. On the shared chest CT
//   (default air band from a trachea seed) the added volume falls to 0.3 mL per check at the
//   bronchi, then grows by about a fifth per check once the front is in the lung.
// - with a texture map (lumenLeakTexture.h), at least half of the voxels the front added since
//   the check before have the texture of parenchyma, and at least the voxels of a ball of the
//   neighbourhood's radius (fewer are the partial volume where a bronchus ends in the lung, not
//   yet a region of tissue). On the shared
//   chest CT (default air band) the first such voxels are added at iteration 490, where the front
//   creeps through a bronchus's partial volume below the carina; at iteration 640 they are most
//   of what it adds.
// The growth rule waits until the front is well past the seeds' bubbles (a bubble in a wide lumen
// doubles in the first iterations without any leak) and for a full window after that.
//
// At a leak the filter is stopped and the evolution returns the last front before the leak: for
// the growth rule the front of the check where the growth was least, for the bound the last check
// under it, for the texture rule the last check that added no voxel of parenchyma texture (the
// first check when every one did), so none of the front's way into the tissue is kept.
// For that the watcher keeps the fronts of the window's checks (and the texture rule's last check
// without parenchyma), each as the voxels whose value is not the outside background's (the inside
// and the sparse field's layers: a few per cent of the box), so the kept front is the level set
// exactly as it was.
#ifndef lumenLevelSetLeak_h
#define lumenLevelSetLeak_h

#include "lumenLeakTexture.h"
#include "lumenLog.h"
#include "lumenSegmentationInternal.h"

#include <itkCommand.h>
#include <itkImage.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lumen
{
namespace segmentation
{
namespace detail
{

template <class TFilter>
class FrontLeakWatch
{
public:
  static constexpr unsigned int Step = 10;
  /// Checks the growth is compared over (100 iterations).
  static constexpr size_t Window = 10;
  /// The growth that counts must also be at least this fraction of the volume (a settled front's
  /// jitter of a few voxels is not a leak however small the growth before it).
  static constexpr double MinimumShare = 0.02;

  /// `growth`: the growth rule's factor (0: no growth rule), applied once the front holds
  /// `minimumVoxels`. `maximumVoxels`: the bound (0: none). `texture`: the texture map on the
  /// filter's grid (null: no texture rule); it must outlive the watch.
  FrontLeakWatch(TFilter* filter, double growth, long long minimumVoxels, long long maximumVoxels,
    const TextureMap* texture = nullptr)
    : Filter(filter)
    , Growth(growth)
    , MinimumVoxels(minimumVoxels)
    , MaximumVoxels(maximumVoxels)
    , Texture(texture)
  {
    if (this->Growth > 0.0 || this->MaximumVoxels > 0 || this->Texture)
    {
      auto command = itk::SimpleMemberCommand<FrontLeakWatch>::New();
      command->SetCallbackFunction(this, &FrontLeakWatch::OnIteration);
      this->Tag = filter->AddObserver(itk::IterationEvent(), command);
      this->Observing = true;
    }
  }
  ~FrontLeakWatch()
  {
    if (this->Observing)
    {
      this->Filter->RemoveObserver(this->Tag);
    }
  }
  FrontLeakWatch(const FrontLeakWatch&) = delete;
  FrontLeakWatch& operator=(const FrontLeakWatch&) = delete;

  /// Voxels between two calls of the tick in a check's pass over the front.
  static constexpr size_t TickVoxels = size_t(1) << 20;
  /// Called every TickVoxels voxels while a check counts the front, so progress is reported and
  /// a cancel seen during the count too, not only once per iteration.
  void SetTick(std::function<void()> tick) { this->Tick = std::move(tick); }

  const std::optional<LeakEvent>& GetLeak() const { return this->Leak; }

  /// Writes the front kept at the leak into `phi` (the filter's output buffer, `n` voxels);
  /// false when there is none (the leak was there at the first check).
  bool RestoreFrontBeforeLeak(float* phi, size_t n) const
  {
    if (!this->Kept || this->Kept->Voxels.empty() || n != this->Size)
    {
      return false;
    }
    std::fill_n(phi, n, this->Kept->Outside);
    for (size_t i = 0; i < this->Kept->Voxels.size(); ++i)
    {
      phi[this->Kept->Voxels[i]] = this->Kept->Values[i];
    }
    return true;
  }

private:
  struct Front
  {
    int Iteration = 0;
    long long Inside = 0;
    long long Added = 0;      ///< inside voxels that were not inside at the check before
    long long Parenchyma = 0; ///< of those, the voxels of parenchyma texture
    float Outside = 0.0f;
    std::vector<size_t> Voxels; ///< voxels whose value is below the outside background's
    std::vector<float> Values;
  };

  void OnIteration()
  {
    const auto iterations = this->Filter->GetElapsedIterations();
    if (this->Leak || iterations == 0 || iterations % Step != 0)
    {
      return;
    }
    const auto* phi = this->Filter->GetOutput();
    const float* v = phi->GetBufferPointer();
    const size_t n = phi->GetBufferedRegion().GetNumberOfPixels();
    this->Size = n;
    auto front = std::make_shared<Front>();
    front->Iteration = static_cast<int>(iterations);
    front->Outside = *std::max_element(v, v + n);
    for (size_t i = 0; i < n; ++i)
    {
      this->MaybeTick(i);
      if (v[i] < front->Outside)
      {
        front->Voxels.push_back(i);
        front->Values.push_back(v[i]);
        front->Inside += v[i] <= 0.0f ? 1 : 0;
      }
    }
    if (this->Texture && !this->Fronts.empty())
    {
      this->CountAdded(*this->Fronts.back(), *front);
    }
    lumen::log::Debug("segmentation: " + std::to_string(front->Inside) + " voxels inside after " +
      std::to_string(iterations) + " iterations" +
      (this->Texture ? ", " + std::to_string(front->Added) + " added, " +
            std::to_string(front->Parenchyma) + " of them of parenchyma texture"
                     : std::string()));
    if (this->MaximumVoxels > 0 && front->Inside > this->MaximumVoxels)
    {
      this->Stop(this->Fronts.empty() ? nullptr : this->Fronts.back(), *front, LeakRule::Bound);
      return;
    }
    if (this->TextureLeak(*front))
    {
      this->Stop(this->Clean, *front, LeakRule::Texture);
      return;
    }
    if (const auto least = this->LeastGrowth(*front))
    {
      this->Stop(least, *front, LeakRule::Growth);
      return;
    }
    if (this->Texture && (this->Fronts.empty() || front->Parenchyma == 0))
    {
      this->Clean = front;
    }
    this->Fronts.push_back(std::move(front));
    if (this->Fronts.size() > Window + 1)
    {
      this->Fronts.pop_front();
    }
  }

  /// The voxels inside `now` and not inside `before` (both fronts' voxels ascending), and how
  /// many of them have the texture of parenchyma.
  void CountAdded(const Front& before, Front& now) const
  {
    size_t b = 0;
    for (size_t k = 0; k < now.Voxels.size(); ++k)
    {
      if (now.Values[k] > 0.0f)
      {
        continue;
      }
      const size_t i = now.Voxels[k];
      while (b < before.Voxels.size() && before.Voxels[b] < i)
      {
        ++b;
      }
      if (b < before.Voxels.size() && before.Voxels[b] == i && before.Values[b] <= 0.0f)
      {
        continue;
      }
      ++now.Added;
      now.Parenchyma += this->Texture->Parenchyma[i];
    }
  }

  /// True when at least half of the voxels `now` added, and a ball's worth, have the texture of
  /// parenchyma.
  bool TextureLeak(const Front& now) const
  {
    return this->Texture && this->Clean && 2 * now.Parenchyma >= now.Added &&
      now.Parenchyma >= this->Texture->BallVoxels;
  }

  /// With an explosive growth at `now`: the front of the window's check with the least growth.
  std::shared_ptr<const Front> LeastGrowth(const Front& now) const
  {
    if (this->Growth <= 0.0 || this->Fronts.size() < Window + 1 ||
      this->Fronts.front()->Inside < this->MinimumVoxels)
    {
      return nullptr;
    }
    const long long added = now.Inside - this->Fronts.back()->Inside;
    if (added < MinimumShare * now.Inside)
    {
      return nullptr;
    }
    auto growth = [this](size_t k)
    { return this->Fronts[k]->Inside - this->Fronts[k - 1]->Inside; };
    size_t least = 1;
    for (size_t k = 2; k < this->Fronts.size(); ++k)
    {
      if (growth(k) < growth(least))
      {
        least = k;
      }
    }
    const long long leastAdded = std::max<long long>(1, growth(least));
    return added > this->Growth * leastAdded ? this->Fronts[least] : nullptr;
  }

  void Stop(const std::shared_ptr<const Front>& kept, const Front& now, LeakRule rule)
  {
    LeakEvent leak;
    leak.Iteration = kept ? kept->Iteration : 0;
    leak.VoxelsBefore = kept ? kept->Inside : 0;
    leak.VoxelsAfter = now.Inside;
    leak.DetectedIteration = now.Iteration;
    leak.Rule = rule;
    this->Leak = leak;
    this->Kept = kept;
    this->Fronts.clear();
    this->Clean.reset();
    this->Filter->SetNumberOfIterations(static_cast<unsigned int>(now.Iteration));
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
  double Growth;
  long long MinimumVoxels;
  long long MaximumVoxels;
  const TextureMap* Texture;
  unsigned long Tag = 0;
  bool Observing = false;
  size_t Size = 0;
  std::deque<std::shared_ptr<const Front>> Fronts; ///< the last Window + 1 checks, oldest first
  /// The texture rule's front: the last check that added no voxel of parenchyma texture.
  std::shared_ptr<const Front> Clean;
  std::shared_ptr<const Front> Kept;
  std::optional<LeakEvent> Leak;
};

} // namespace detail
} // namespace segmentation
} // namespace lumen

#endif
