// Cancel latency and progress of Segment() on the medium CT phantom (256 x 256 x 200): cancelled
// from another thread at several moments, it throws CancelledError soon after; uncancelled, it
// reports progress often from its start to its end.
#include "lumenError.h"
#include "lumenPhantom.h"
#include "lumenSegmentation.h"
#include "lumenTestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

using namespace lumen;
using namespace lumen::segmentation;

namespace
{
using Clock = std::chrono::steady_clock;

double SecondsBetween(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

const phantom::Phantom& MediumPhantom()
{
  static const phantom::Phantom ph = []
  {
    phantom::PhantomParameters p;
    p.Size = "medium";
    return phantom::Generate(p);
  }();
  return ph;
}

SegmentationParameters MediumParameters()
{
  SegmentationParameters p;
  p.Seeds = SegmentationParameters::SeedsFromJson(MediumPhantom().Seeds, "seeds.json");
  return p;
}

/// The times and stages of a run's progress reports (thread-safe).
struct Reports
{
  std::mutex Mutex;
  std::vector<Clock::time_point> Times;
  std::vector<std::string> Stages;
  std::vector<double> Fractions;
  void Add(double fraction, const std::string& stage)
  {
    const std::lock_guard<std::mutex> lock(this->Mutex);
    this->Times.push_back(Clock::now());
    this->Stages.push_back(stage);
    this->Fractions.push_back(fraction);
  }
  /// The longest time between consecutive reports, the run's start and end included; `where`
  /// says between which reports (stage and overall fraction) it was.
  double LongestGap(Clock::time_point start, Clock::time_point end, std::string& where)
  {
    const std::lock_guard<std::mutex> lock(this->Mutex);
    double longest = 0.0;
    Clock::time_point last = start;
    for (size_t i = 0; i <= this->Times.size(); ++i)
    {
      const Clock::time_point t = i < this->Times.size() ? this->Times[i] : end;
      if (SecondsBetween(last, t) > longest)
      {
        longest = SecondsBetween(last, t);
        where = (i > 0 ? this->Stages[i - 1] + " " + std::to_string(this->Fractions[i - 1])
                       : std::string("the start")) +
          " and " +
          (i < this->Times.size() ? this->Stages[i] + " " + std::to_string(this->Fractions[i])
                                  : std::string("the end"));
      }
      last = t;
    }
    return longest;
  }
};
} // namespace

TEST(SegmentationCancel, MediumPhantomThrowsSoonAfterTheCancel)
{
  const phantom::Phantom& ph = MediumPhantom();
  const SegmentationParameters p = MediumParameters();
  for (const double at : { 0.5, 1.5, 2.5, 3.5 })
  {
    auto cancel = std::make_shared<std::atomic<bool>>(false);
    Reports reports;
    const Progress progress(
      [&](double f, const std::string& stage) { reports.Add(f, stage); }, cancel);
    std::atomic<bool> done{ false };
    bool cancelled = false;
    std::string other;
    Clock::time_point finished;
    std::thread worker(
      [&]
      {
        try
        {
          Segment(ph.Volume, p, progress);
        }
        catch (const CancelledError&)
        {
          cancelled = true;
        }
        catch (const std::exception& e)
        {
          other = e.what();
        }
        finished = Clock::now();
        done = true;
      });
    const Clock::time_point start = Clock::now();
    while (!done && SecondsBetween(start, Clock::now()) < at)
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const Clock::time_point requested = Clock::now();
    const bool early = done;
    *cancel = true;
    worker.join();
    const double latency = SecondsBetween(requested, finished);
    std::string stage;
    {
      const std::lock_guard<std::mutex> lock(reports.Mutex);
      stage = reports.Stages.empty() ? "(none)" : reports.Stages.back();
    }
    std::cout << "cancelled at " << at << " s (stage '" << stage << "'): threw after " << latency
              << " s" << std::endl;
    EXPECT_FALSE(early) << "the run ended before " << at << " s";
    EXPECT_TRUE(cancelled) << at << " s: " << other;
    EXPECT_LE(latency, 0.5) << "cancelled at " << at << " s, in stage '" << stage << "'";
  }
}

TEST(SegmentationCancel, MediumPhantomReportsProgressOften)
{
  const phantom::Phantom& ph = MediumPhantom();
  Reports reports;
  const Progress progress([&](double f, const std::string& stage) { reports.Add(f, stage); });
  const Clock::time_point start = Clock::now();
  const SegmentationResult r = Segment(ph.Volume, MediumParameters(), progress);
  const Clock::time_point end = Clock::now();
  std::string where;
  const double gap = reports.LongestGap(start, end, where);
  std::cout << "medium phantom: " << SecondsBetween(start, end) << " s, " << reports.Times.size()
            << " reports, longest gap " << gap << " s (between " << where << ")" << std::endl;
  EXPECT_GT(r.Statistics.Voxels, 0);
  // The pipeline's promise (0.4 s). The longest step that cannot report is ITK's set-up of the
  // sparse field (one call scanning the 203 x 130 x 193 box: 0.17 s on an idle machine, 0.3 s
  // when the host is busy); an iteration reports twice, about every 0.15 s.
  if (!test::SanitizedBuild())
  {
    EXPECT_LE(gap, 0.4) << "between " << where;
  }
}
