// vtkLumenLappedTexture on a mesh of the report's largest size (4,007,400 triangles): progress
// events keep coming through every step (the two halves growing at once and the splotch layers
// included), and
// SetAbortExecute from another thread stops the execution promptly with an empty output.
#include "lumenMucosaTexture.h"
#include "lumenTestMeshes.h"
#include "lumenTestSupport.h"
#include "vtkLumenLappedTexture.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

namespace
{

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d)
{
  return std::chrono::duration<double>(d).count();
}

// The report's largest tube: 2 x 50 x 40,074 triangles, 1 mm rings of radius 10 mm.
vtkPolyData* LargeTube()
{
  static vtkSmartPointer<vtkPolyData> tube = lumen::test::MakeTube(50, 40074, 10.0, 40074.0);
  return tube;
}

// The times of a filter's progress events (and of its start and end).
struct ProgressLog
{
  std::vector<Clock::time_point> Times;
  std::vector<double> Fractions;
  vtkNew<vtkCallbackCommand> Callback;
  explicit ProgressLog(vtkAlgorithm* filter)
  {
    this->Callback->SetClientData(this);
    this->Callback->SetCallback(
      [](vtkObject* caller, unsigned long, void* data, void*)
      {
        auto* self = static_cast<ProgressLog*>(data);
        self->Times.push_back(Clock::now());
        self->Fractions.push_back(static_cast<vtkAlgorithm*>(caller)->GetProgress());
      });
    filter->AddObserver(vtkCommand::StartEvent, this->Callback);
    filter->AddObserver(vtkCommand::ProgressEvent, this->Callback);
    filter->AddObserver(vtkCommand::EndEvent, this->Callback);
  }
  double LongestGap(double& at) const
  {
    double longest = 0.0;
    for (size_t i = 1; i < this->Times.size(); ++i)
    {
      const double gap = Seconds(this->Times[i] - this->Times[i - 1]);
      if (gap > longest)
      {
        longest = gap;
        at = this->Fractions[i - 1];
      }
    }
    return longest;
  }
};

} // namespace

TEST(LappedTextureFilterProgress, ProgressArrivesAtLeastEveryQuarterSecondOnFourMillionTriangles)
{
  vtkPolyData* tube = LargeTube();
  ASSERT_EQ(tube->GetNumberOfPolys(), 4007400);
  // Without and with splotch layers.
  for (const bool splotches : { false, true })
  {
    vtkNew<vtkLumenLappedTexture> filter;
    filter->SetInputData(tube);
    if (splotches)
    {
      filter->SetAlphaMask(lumen::texture::GenerateSplotchMask(512, 0.75));
    }
    ProgressLog log(filter);
    const Clock::time_point start = Clock::now();
    filter->Update();
    const double total = Seconds(Clock::now() - start);
    ASSERT_EQ(filter->GetOutput()->GetNumberOfPolys(), 4007400 + filter->GetNumberOfOverlayCells());
    EXPECT_EQ(filter->GetNumberOfOverlayCells() > 0, splotches);
    ASSERT_GE(log.Times.size(), 3u);
    double at = 0.0;
    const double longest = log.LongestGap(at);
    std::printf("mapped 4,007,400 triangles%s in %.2f s: %zu progress events, longest gap "
                "%.3f s (after progress %.3f)\n",
      splotches ? " with splotches" : "", total, log.Times.size(), longest, at);
    if (!lumen::test::SanitizedBuild())
    {
      EXPECT_LT(longest, 0.25) << "after progress " << at;
    }
    const auto down = std::is_sorted_until(log.Fractions.begin() + 1, log.Fractions.end() - 1);
    EXPECT_EQ(down, log.Fractions.end() - 1)
      << "progress goes back from " << *(down - 1) << " to " << *down;
  }
}

TEST(LappedTextureFilterProgress, AbortFromAnotherThreadStopsTheMappingWithAnEmptyOutput)
{
  vtkPolyData* tube = LargeTube();
  // Aborted at three moments of the execution (which steps they fall in depends on the
  // machine: here the normals, the mapping's first passes, the halves growing or the output):
  // wherever the abort comes, Update returns soon after with an empty output.
  for (const double delay : { 0.3, 0.8, 1.5 })
  {
    vtkNew<vtkLumenLappedTexture> filter;
    filter->SetInputData(tube);
    std::atomic<bool> returned{ false };
    Clock::time_point end;
    std::thread run(
      [&]()
      {
        filter->Update();
        end = Clock::now();
        returned = true;
      });
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    const double progress = filter->GetProgress();
    const bool finishedEarly = returned;
    const Clock::time_point abort = Clock::now();
    filter->SetAbortExecute(1);
    run.join();
    if (finishedEarly)
    {
      std::printf("abort after %.1f s: the mapping had finished already\n", delay);
      continue;
    }
    const double latency = Seconds(end - abort);
    std::printf("abort after %.1f s (progress %.3f): Update returned %.3f s later\n", delay,
      progress, latency);
    EXPECT_LT(latency, 0.5) << "abort after " << delay << " s at progress " << progress;
    EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 0);
    EXPECT_EQ(filter->GetOutput()->GetNumberOfCells(), 0);
    EXPECT_EQ(filter->GetNumberOfOverlayCells(), 0);
    EXPECT_TRUE(filter->GetResult().Patches.empty());
  }
  // An abort stops one execution only: the next one maps.
  vtkNew<vtkLumenLappedTexture> filter;
  auto small = lumen::test::MakeTube(32, 20);
  filter->SetInputData(small);
  filter->SetAbortExecute(1);
  filter->Update();
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPolys(), small->GetNumberOfPolys());
}
