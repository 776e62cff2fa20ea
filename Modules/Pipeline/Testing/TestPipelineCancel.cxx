// Cancel reaches into every stage: a cancel request from another thread stops the stage within
// 0.5 s with lumen::CancelledError, and the run writes none of that stage's files (the earlier
// stages' files stay whole).
#include "lumenPipeline.h"
#include "lumenTestSupport.h"
#include "lumenTubeMesh.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace fs = std::filesystem;
using namespace lumen;
using lumen::pipeline::Stage;
using Clock = std::chrono::steady_clock;

namespace
{

double Seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

/// Runs `step` with a cancellable progress on another thread, asks it to stop `delay` seconds
/// after the step set `started` (the part to cancel began), and expects it to end with
/// CancelledError within 0.5 s of the request.
void ExpectCancelledWithinHalfASecond(
  const std::function<void(const Progress&, std::atomic<bool>& started)>& step, double delay,
  const std::string& what)
{
  std::atomic<bool> started{ false };
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  const Progress progress([](double, const std::string&) {}, cancel);
  std::atomic<bool> cancelled{ false };
  std::atomic<bool> finished{ false };
  std::string error;
  Clock::time_point ended;
  std::thread worker(
    [&]
    {
      try
      {
        step(progress, started);
      }
      catch (const CancelledError&)
      {
        cancelled = true;
      }
      catch (const std::exception& e)
      {
        error = e.what();
      }
      ended = Clock::now();
      finished = true;
    });
  while (!finished && !started)
  {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const Clock::time_point start = Clock::now();
  while (!finished && Seconds(start, Clock::now()) < delay)
  {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const bool endedBeforeRequest = finished;
  const Clock::time_point requested = Clock::now();
  *cancel = true;
  worker.join();
  ASSERT_FALSE(endedBeforeRequest) << what << " finished in under " << delay
                                   << " s, before the cancel request: the case is too small";
  EXPECT_TRUE(error.empty()) << what << ": " << error;
  EXPECT_TRUE(cancelled) << what << " was not cancelled";
  EXPECT_LE(Seconds(requested, ended), 0.5) << what;
}

/// The 4M-triangle helix tube of the path and texture benchmarks.
vtkSmartPointer<vtkPolyData> LargeTube()
{
  static vtkSmartPointer<vtkPolyData> tube =
    test::MakeTube(test::Helix(40.0, 30.0), 0.0, 2 * M_PI, 2000, 1000, 10.0);
  return tube;
}

/// A medium phantom run cancelled `delay` seconds into `target`: nothing of that stage (or
/// later ones) is written, the stages before it are.
void ExpectRunCancelledIn(Stage target, double delay)
{
  test::ScratchFolder scratch;
  pipeline::RunParameters parameters;
  parameters.Phantom.Size = "medium";
  pipeline::RunResult result;
  {
    result = pipeline::LoadSource(parameters);
    pipeline::WriteStageOutputs(Stage::Source, parameters, result, scratch.path());
  }
  std::vector<Stage> written;
  ExpectCancelledWithinHalfASecond(
    [&](const Progress& progress, std::atomic<bool>& started)
    {
      pipeline::RunCallbacks callbacks;
      callbacks.Begin = [&](Stage stage)
      {
        if (stage != target)
        {
          return Progress();
        }
        started = true;
        return progress;
      };
      callbacks.End = [&](
                        Stage stage, const pipeline::RunParameters& p, const pipeline::RunResult& r)
      {
        pipeline::WriteStageOutputs(stage, p, r, scratch.path());
        written.push_back(stage);
      };
      pipeline::RunStages(parameters, result, callbacks);
    },
    delay, pipeline::StageName(target));
  for (Stage stage : written)
  {
    EXPECT_LT(static_cast<int>(stage), static_cast<int>(target)) << pipeline::StageName(stage);
  }
  const std::map<Stage, const char*> firstFile{ { Stage::Segmentation, "mask.nrrd" },
    { Stage::Surface, "surface.vtp" }, { Stage::Texture, "surface-textured.vtp" },
    { Stage::Path, "path.vtp" } };
  for (const auto& [stage, file] : firstFile)
  {
    EXPECT_EQ(fs::exists(scratch / file), static_cast<int>(stage) < static_cast<int>(target))
      << file;
  }
  EXPECT_TRUE(fs::exists(scratch / "volume.nrrd"));
}

} // namespace

TEST(PipelineCancel, SegmentationStopsWithinHalfASecond)
{
  ExpectRunCancelledIn(Stage::Segmentation, 1.0);
}

TEST(PipelineCancel, SurfaceStopsWithinHalfASecond)
{
  ExpectRunCancelledIn(Stage::Surface, 0.15);
}

TEST(PipelineCancel, TextureStopsWithinHalfASecond)
{
  ExpectRunCancelledIn(Stage::Texture, 0.1);
}

TEST(PipelineCancel, TextureOnFourMillionTrianglesStopsWithinHalfASecond)
{
  vtkSmartPointer<vtkPolyData> tube = LargeTube();
  ASSERT_GT(tube->GetNumberOfPolys(), 3900000);
  texture::TextureStageParameters parameters;
  ExpectCancelledWithinHalfASecond(
    [&](const Progress& progress, std::atomic<bool>& started)
    {
      started = true;
      texture::ApplyLappedTexture(tube, 512, 512, nullptr, parameters, progress, "the tube");
    },
    0.15, "texture on the 4M-triangle tube");
}

TEST(PipelineCancel, PathOnFourMillionTrianglesStopsWithinHalfASecond)
{
  vtkSmartPointer<vtkPolyData> tube = LargeTube();
  path::PathParameters parameters;
  ExpectCancelledWithinHalfASecond(
    [&](const Progress& progress, std::atomic<bool>& started)
    {
      started = true;
      pipeline::ComputePathWithRetry(tube, parameters, 0.0, progress);
    },
    0.15, "path on the 4M-triangle tube");
}
