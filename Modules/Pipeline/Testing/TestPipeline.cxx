// The pipeline layer gives the same result whichever way it is called: a program calling the
// library, `lumen run`, and the single-stage commands on run.json's parameters write
// byte-identical files; a medium phantom run matches the saved digests of its outputs and
// reports progress at least every 0.4 s in every stage.
#include "lumenPipeline.h"
#include "lumenTestSupport.h"

#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <mutex>

namespace fs = std::filesystem;
using namespace lumen;
using lumen::pipeline::Stage;

namespace
{

bool SameBytes(const fs::path& a, const fs::path& b)
{
  return fs::exists(a) && fs::exists(b) && test::ReadFileText(a) == test::ReadFileText(b);
}

/// A run through the library, every stage's files written into `folder` as `lumen run` does.
pipeline::RunResult RunIntoFolder(pipeline::RunParameters& parameters, const fs::path& folder,
  const pipeline::RunCallbacks& extra = {})
{
  pipeline::RunCallbacks callbacks = extra;
  callbacks.End = [&](Stage stage, const pipeline::RunParameters& p, const pipeline::RunResult& r)
  {
    if (extra.End)
    {
      extra.End(stage, p, r);
    }
    pipeline::WriteStageOutputs(stage, p, r, folder);
    if (stage == Stage::Source)
    {
      pipeline::WriteRunParameters(p, folder);
    }
  };
  pipeline::RunResult result = pipeline::ExecuteRun(parameters, callbacks);
  pipeline::WriteRunParameters(parameters, folder);
  return result;
}

} // namespace

TEST(Pipeline, LibraryRunAndStageCommandsWriteTheSameFiles)
{
  test::ScratchFolder scratch;
  const fs::path library = scratch / "library";
  const fs::path cli = scratch / "cli";
  const fs::path stages = scratch / "stages";

  pipeline::RunParameters parameters;
  const pipeline::RunResult result = RunIntoFolder(parameters, library);
  EXPECT_GT(result.Evaluation["segmentation"]["dice"].get<double>(), 0.98);

  const auto run = test::RunLumen({ "-q", "run", "phantom", "--out", cli.string() });
  ASSERT_EQ(run.ExitCode, 0) << run.Err;
  for (const std::string& name : pipeline::RunOutputNames())
  {
    EXPECT_TRUE(SameBytes(library / name, cli / name)) << name;
  }

  // Each stage alone, on the previous stage's output and run.json's parameters.
  const std::string config = (cli / "run.json").string();
  const auto segment =
    test::RunLumen({ "-q", "segment", (cli / "volume.nrrd").string(), "--config", config, "--out",
      (stages / "mask.nrrd").string(), "--levelset", (stages / "levelset.nrrd").string() });
  ASSERT_EQ(segment.ExitCode, 0) << segment.Err;
  const auto surface = test::RunLumen({ "-q", "surface", (stages / "levelset.nrrd").string(),
    "--config", config, "--out", (stages / "surface.vtp").string() });
  ASSERT_EQ(surface.ExitCode, 0) << surface.Err;
  const auto texture = test::RunLumen({ "-q", "texture", (stages / "surface.vtp").string(),
    "--config", config, "--out", (stages / "surface-textured.vtp").string() });
  ASSERT_EQ(texture.ExitCode, 0) << texture.Err;
  const auto path = test::RunLumen({ "-q", "path", (stages / "surface.vtp").string(), "--config",
    config, "--out", (stages / "path.vtp").string() });
  ASSERT_EQ(path.ExitCode, 0) << path.Err;

  const std::map<std::string, std::string> same{ { "mask.nrrd", "mask.nrrd" },
    { "levelset.nrrd", "levelset.nrrd" }, { "surface.vtp", "surface.vtp" },
    { "surface-model.vtp", "surface-model.vtp" },
    { "surface-textured.vtp", "surface-textured.vtp" },
    { "surface-textured-texture.png", "surface-texture.png" }, { "path.vtp", "path.vtp" },
    { "path-centroids.vtp", "centroids.vtp" } };
  for (const auto& [mine, theirs] : same)
  {
    EXPECT_TRUE(SameBytes(stages / mine, cli / theirs)) << mine << " vs " << theirs;
  }
}

TEST(Pipeline, MediumPhantomRunMatchesSavedDigestsAndReportsProgressOften)
{
  test::ScratchFolder scratch;
  pipeline::RunParameters parameters;
  parameters.Phantom.Size = "medium";

  using Clock = std::chrono::steady_clock;
  std::mutex mutex;
  std::map<Stage, std::vector<Clock::time_point>> reports;
  pipeline::RunCallbacks callbacks;
  callbacks.Begin = [&](Stage stage)
  {
    {
      std::lock_guard<std::mutex> lock(mutex);
      reports[stage].push_back(Clock::now());
    }
    return Progress(
      [&, stage](double, const std::string&)
      {
        std::lock_guard<std::mutex> lock(mutex);
        reports[stage].push_back(Clock::now());
      });
  };
  callbacks.End = [&](Stage stage, const pipeline::RunParameters&, const pipeline::RunResult&)
  {
    std::lock_guard<std::mutex> lock(mutex);
    reports[stage].push_back(Clock::now());
  };
  RunIntoFolder(parameters, scratch.path(), callbacks);

  for (const auto& [stage, times] : reports)
  {
    double longest = 0.0;
    for (size_t i = 1; i < times.size(); ++i)
    {
      longest = std::max(longest, std::chrono::duration<double>(times[i] - times[i - 1]).count());
    }
    const double total = std::chrono::duration<double>(times.back() - times.front()).count();
    // 0.4 s: the surface's decimation (vtkQuadricDecimation) reports once per 10,000 edge collapses
    // and the later ones take longest: up to 0.19 s apart on an idle machine here, 0.26 s
    // when it ran slower. A cancel is seen at those reports, so it still lands within 0.5 s.
    if (!test::SanitizedBuild())
    {
      EXPECT_LE(longest, 0.4) << pipeline::StageName(stage) << ": " << times.size()
                              << " reports over " << total << " s";
    }
  }

  // The digests were taken from the outputs of `lumen run phantom --size medium` before the
  // pipeline layer existed (run.json is left out: its keys were renamed since). After a
  // deliberate change of the results, regenerate them with
  //   (cd OUT && sha256sum $(ls | grep -v 'run.json\|view-')) >
  //   Testing/Data/run-phantom-medium.sha256
  const std::string command = "cd '" + scratch.path().string() + "' && sha256sum --quiet -c '" +
    std::string(LUMEN_RUN_DIGESTS) + "' 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[256];
  while (std::fgets(buffer, sizeof(buffer), pipe))
  {
    output += buffer;
  }
  EXPECT_EQ(::pclose(pipe), 0) << output;
}

TEST(Pipeline, ParameterErrorsNameTheRunJsonKey)
{
  pipeline::RunParameters parameters;
  parameters.Path.PlaneSpacing = -1.0;
  try
  {
    parameters.Validate();
    FAIL() << "a negative plane spacing was accepted";
  }
  catch (const ParameterError& e)
  {
    EXPECT_EQ(e.GetParameter(), "path.plane_spacing");
    EXPECT_EQ(std::string(e.what()).rfind("path.plane_spacing: ", 0), 0u) << e.what();
  }
  parameters = pipeline::RunParameters();
  parameters.Source = "ct.nrrd";
  segmentation::Seed seed;
  seed.Radius = -2.0;
  parameters.Segmentation.Seeds = { segmentation::Seed(), segmentation::Seed(), seed };
  try
  {
    parameters.CheckSeeds();
    FAIL() << "a negative seed radius was accepted";
  }
  catch (const ParameterError& e)
  {
    EXPECT_EQ(e.GetParameter(), "segmentation.seeds[2]");
  }
}

TEST(Pipeline, StageSectionReadsARunJsonOrAStageFile)
{
  const Json run = { { "source", "phantom" }, { "path", { { "plane_spacing", 4.0 } } } };
  EXPECT_EQ(pipeline::StageSection(run, "path")["plane_spacing"].get<double>(), 4.0);
  const Json stage = { { "plane_spacing", 3.0 } };
  EXPECT_EQ(pipeline::StageSection(stage, "path")["plane_spacing"].get<double>(), 3.0);
  const auto parameters = path::PathParameters::FromJson(pipeline::StageSection(run, "path"), "x");
  EXPECT_EQ(parameters.PlaneSpacing, 4.0);
}

TEST(Pipeline, OrganSetsTheSegmentationAndThePathForAViewer)
{
  EXPECT_EQ(
    lumen::pipeline::OrganNames(), lumen::segmentation::SegmentationParameters::OrganNames());
  for (const std::string& organ : lumen::pipeline::OrganNames())
  {
    lumen::pipeline::RunParameters p;
    lumen::pipeline::ApplyOrgan(p, organ);
    EXPECT_TRUE(p.SegmentationModeChosen) << organ;
    EXPECT_EQ(p.Segmentation.Mode, "threshold") << organ;
    EXPECT_NO_THROW(p.Validate()) << organ;
    lumen::path::PathParameters path;
    path.ApplyOrgan(organ);
    EXPECT_EQ(p.Path.ToJson(), path.ToJson()) << organ;
  }
  lumen::pipeline::RunParameters colon;
  lumen::pipeline::ApplyOrgan(colon, "colon");
  EXPECT_DOUBLE_EQ(colon.Path.MinimumClearanceRatio, 0.1);
  lumen::pipeline::RunParameters airway;
  lumen::pipeline::ApplyOrgan(airway, "airway");
  EXPECT_LT(airway.Path.PlaneSpacing, lumen::path::PathParameters().PlaneSpacing);
  EXPECT_THROW(lumen::pipeline::ApplyOrgan(airway, "kidney"), lumen::ParameterError);
}
