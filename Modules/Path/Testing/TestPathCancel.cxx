// Cancel and progress of the path filters on a 4M-triangle helix tube (the benchmark's mesh):
// vtkLumenSliceCentroids::Update() on a second thread, aborted while it runs, returns soon with an
// empty output, and reports progress often on the way; the spline filter's refinement stops on
// abort too.
#include "lumenTubeMesh.h"
#include "vtkLumenBSplinePath.h"
#include "vtkLumenSliceCentroids.h"

#include <gtest/gtest.h>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;

double SecondsBetween(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

/// 2000 rings x 1000 sides x 2 = 4,000,000 triangles around a helix of radius 40 and pitch
/// 2 pi 15 (one turn), tube radius 10.
vtkPolyData* FourMillionTriangleTube()
{
  static vtkSmartPointer<vtkPolyData> tube =
    lumen::test::MakeTube(lumen::test::Helix(40.0, 15.0), 0.0, 2 * M_PI, 2000, 1000, 10.0);
  return tube;
}

/// The times and fractions of an algorithm's progress events (thread-safe).
struct ProgressTimes
{
  explicit ProgressTimes(vtkAlgorithm* algorithm)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback(
      [](vtkObject*, unsigned long, void* client, void* data)
      {
        auto* self = static_cast<ProgressTimes*>(client);
        const std::lock_guard<std::mutex> lock(self->Mutex);
        self->Times.push_back(Clock::now());
        self->Fractions.push_back(*static_cast<double*>(data));
      });
    algorithm->AddObserver(vtkCommand::ProgressEvent, this->Command);
  }
  /// The longest time between two events whose fractions lie in [low, high).
  double LongestGap(double low, double high)
  {
    const std::lock_guard<std::mutex> lock(this->Mutex);
    double longest = 0.0;
    for (size_t i = 1; i < this->Times.size(); ++i)
    {
      if (this->Fractions[i - 1] >= low && this->Fractions[i] < high)
      {
        longest = std::max(longest, SecondsBetween(this->Times[i - 1], this->Times[i]));
      }
    }
    return longest;
  }
  double Last()
  {
    const std::lock_guard<std::mutex> lock(this->Mutex);
    return this->Fractions.empty() ? 0.0 : this->Fractions.back();
  }
  std::mutex Mutex;
  std::vector<Clock::time_point> Times;
  std::vector<double> Fractions;
  vtkNew<vtkCallbackCommand> Command;
};

/// Runs the filter's Update() on a second thread and sets AbortExecute `abortAfter` seconds
/// after its progress has passed `abortAt` (never when abortAfter is negative). Returns how long
/// Update() took after the abort (in all without one).
double UpdateAndAbort(vtkAlgorithm* filter, double abortAfter, double abortAt = -1.0)
{
  ProgressTimes times(filter);
  std::atomic<bool> done{ false };
  Clock::time_point finished;
  const Clock::time_point start = Clock::now();
  std::thread worker(
    [&]
    {
      filter->Update();
      finished = Clock::now();
      done = true;
    });
  Clock::time_point aborted = start;
  if (abortAfter >= 0.0)
  {
    while (!done && times.Last() <= abortAt)
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const Clock::time_point passed = Clock::now();
    while (!done && SecondsBetween(passed, Clock::now()) < abortAfter)
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    aborted = Clock::now();
    EXPECT_FALSE(done) << "the run ended before the abort";
    filter->SetAbortExecute(1);
  }
  worker.join();
  return SecondsBetween(aborted, finished);
}

vtkSmartPointer<vtkLumenSliceCentroids> CentroidFilter()
{
  auto filter = vtkSmartPointer<vtkLumenSliceCentroids>::New();
  filter->SetInputData(FourMillionTriangleTube());
  filter->SetPlaneSpacing(2.0);
  return filter;
}
} // namespace

TEST(PathCancel, SliceCentroidsReportProgressOftenOnFourMillionTriangles)
{
  ASSERT_GE(FourMillionTriangleTube()->GetNumberOfPolys(), 4000000);
  auto filter = CentroidFilter();
  ProgressTimes times(filter);
  const double total = UpdateAndAbort(filter, -1.0);
  // The index's loops report up to 0.05; the edge neighbours (Lumen::Texture's dual graph, one
  // call that reports nothing) run between the reports at 0.05 and 0.06; the start's search and
  // the march report from 0.06 on.
  const double index = times.LongestGap(0.0, 0.05 + 1e-9);
  const double march = times.LongestGap(0.06 - 1e-9, 1.1);
  std::cout << "full run " << total << " s, " << filter->GetOutput()->GetNumberOfPoints()
            << " centroids, " << times.Times.size() << " progress events; longest gap " << index
            << " s in the index, " << march << " s in the start's search and the march, "
            << times.LongestGap(0.0, 1.1) << " s in all" << std::endl;
  {
    const std::lock_guard<std::mutex> lock(times.Mutex);
    const auto march = std::find_if(
      times.Fractions.begin(), times.Fractions.end(), [](double f) { return f > 0.1; });
    if (march != times.Fractions.end())
    {
      std::cout << "the march starts after "
                << SecondsBetween(times.Times.front(),
                     times.Times[static_cast<size_t>(march - times.Fractions.begin())])
                << " s" << std::endl;
    }
  }
  ASSERT_GT(filter->GetOutput()->GetNumberOfPoints(), 100);
  EXPECT_LE(index, 0.25);
  EXPECT_LE(march, 0.25);
}

TEST(PathCancel, SliceCentroidsOnFourMillionTrianglesStopSoonAfterAnAbort)
{
  // At 0.2 s (the mesh's copy and the index), in the start's search (the surface's farthest
  // vertices) and as the march begins (it traces its 130 planes in well under 0.1 s): Update
  // returns within 0.5 s, with nothing.
  struct When
  {
    double Seconds;  ///< after the progress passed Progress
    double Progress; ///< -1: the start
  };
  for (const When when : { When{ 0.2, -1.0 }, When{ 0.0, 0.06 }, When{ 0.0, 0.1 } })
  {
    auto filter = CentroidFilter();
    const double latency = UpdateAndAbort(filter, when.Seconds, when.Progress);
    std::cout << "aborted " << when.Seconds << " s after progress " << when.Progress
              << ": returned " << latency << " s later" << std::endl;
    EXPECT_LE(latency, 0.5) << when.Seconds << " s after " << when.Progress;
    EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 0)
      << when.Seconds << " s after " << when.Progress;
    EXPECT_EQ(filter->GetNumberOfPlanesCut(), 0);
  }
}
