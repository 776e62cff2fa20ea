// `lumen run`: the main job on the phantom, every stage's results written and compared with the
// ground truth, reproducible from run.json; bad inputs refused before any work.
#include "lumenMeshIO.h"
#include "lumenPhantom.h"
#include "lumenPhantomAnatomy.h"
#include "lumenTestSupport.h"

#include <vtkPolyData.h>

#include <nlohmann/json.hpp>

#include <regex>
#include <set>

using lumen::test::ReadFileText;
using lumen::test::RunLumen;

TEST(CliRun, PhantomRunsEveryStageAndReproducesFromRunJson)
{
  lumen::test::ScratchFolder scratch;
  const auto a = scratch / "lumen-out";
  const auto r = RunLumen({ "run", "phantom", "--out", a.string(), "--size", "small" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  for (const char* name :
    { "volume.nrrd", "truth-mask.nrrd", "truth-centerline.vtp", "seeds.json", "phantom.json",
      "mask.nrrd", "levelset.nrrd", "surface.vtp", "surface-model.vtp", "surface-textured.vtp",
      "surface-texture.png", "centroids.vtp", "path.vtp", "evaluation.json", "run.json" })
  {
    EXPECT_TRUE(std::filesystem::exists(a / name)) << name;
  }
  EXPECT_NE(r.Out.find("Results in " + a.string()), std::string::npos) << r.Out;

  const auto run = nlohmann::json::parse(ReadFileText(a / "run.json"));
  EXPECT_EQ(run["source"], "phantom");
  EXPECT_EQ(run["phantom"]["size"], "small");
  EXPECT_FALSE(run["segmentation"]["seeds"].empty());

  // The run's own comparison with the phantom's exact ground truth. README: Dice 0.989; the path
  // on the segmented surface mean 0.41 mm, max 5.3 mm (at the pylorus) from the true centreline,
  // 100 % inside (LumenClearance on surface.vtp, what the spline refinement enforces), 98.9 % of
  // its length. Bounds: Dice the claim less 0.01, distances the claim x 1.25.
  const auto evaluation = nlohmann::json::parse(ReadFileText(a / "evaluation.json"));
  const auto& path = evaluation["path"];
  EXPECT_GE(evaluation["segmentation"]["dice"].get<double>(), 0.979) << evaluation.dump(2);
  EXPECT_DOUBLE_EQ(path["inside_fraction"].get<double>(), 1.0) << evaluation.dump(2);
  EXPECT_LE(path["mean_distance"].get<double>(), 0.41 * 1.25) << evaluation.dump(2);
  EXPECT_LE(path["max_distance"].get<double>(), 5.3 * 1.25) << evaluation.dump(2);
  EXPECT_GE(path["coverage"].get<double>(), 0.989 - 0.01) << evaluation.dump(2);
  // Inside the phantom's exact analytic lumen too, every point of path.vtp.
  const auto written = lumen::io::ReadMesh(a / "path.vtp");
  ASSERT_GT(written->GetNumberOfPoints(), 100);
  const auto& anatomy = lumen::phantom::Anatomy::Get();
  const auto& centre = lumen::phantom::FieldOfViewCentre;
  vtkIdType outside = 0;
  for (vtkIdType i = 0; i < written->GetNumberOfPoints(); ++i)
  {
    double x[3];
    written->GetPoint(i, x);
    const Eigen::Vector3d relative(x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]);
    outside += anatomy.Evaluate(relative).Distance < 0.0 ? 0 : 1;
  }
  EXPECT_EQ(outside, 0) << "of " << written->GetNumberOfPoints() << " path points";
  // The lapped texture covers every triangle of the surface, none mirrored.
  EXPECT_DOUBLE_EQ(evaluation["texture"]["coverage"].get<double>(), 1.0) << evaluation.dump(2);
  EXPECT_EQ(evaluation["texture"]["flipped_triangles"].get<long long>(), 0) << evaluation.dump(2);
  EXPECT_GT(evaluation["texture"]["patches"].get<long long>(), 1) << evaluation.dump(2);
  EXPECT_EQ(run["texture"]["enabled"], true);
  const std::string textured = ReadFileText(a / "surface-textured.vtp");
  EXPECT_NE(textured.find("TCoords"), std::string::npos);
  EXPECT_NE(textured.find("PatchId"), std::string::npos);

  // run.json reproduces the run byte for byte.
  const auto b = scratch / "again";
  const auto again =
    RunLumen({ "run", "--config", (a / "run.json").string(), "--out", b.string() });
  ASSERT_EQ(again.ExitCode, 0) << again.Err;
  for (const char* name : { "volume.nrrd", "mask.nrrd", "surface-textured.vtp", "run.json" })
  {
    EXPECT_EQ(ReadFileText(a / name), ReadFileText(b / name)) << name;
  }
}

TEST(CliRun, FluidLevelPhantomWithoutTexture)
{
  // Gas and gastric fluid are both lumen: the run segments them as two threshold bands from the
  // phantom's seeds (one of them in the fluid), and the path still stays inside. --no-texture
  // skips the texture stage.
  lumen::test::ScratchFolder scratch;
  const auto a = scratch / "out";
  const auto r =
    RunLumen({ "run", "phantom", "--fluid-level", "--out", a.string(), "--no-texture" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_TRUE(std::filesystem::exists(a / "path.vtp"));
  EXPECT_FALSE(std::filesystem::exists(a / "surface-textured.vtp"));
  EXPECT_FALSE(std::filesystem::exists(a / "surface-texture.png"));
  const auto run = nlohmann::json::parse(ReadFileText(a / "run.json"));
  EXPECT_EQ(run["texture"]["enabled"], false);
  EXPECT_EQ(run["segmentation"]["mode"], "threshold");
  EXPECT_FALSE(run["segmentation"]["threshold_bands"].empty());
  const auto evaluation = nlohmann::json::parse(ReadFileText(a / "evaluation.json"));
  EXPECT_FALSE(evaluation.contains("texture"));
  EXPECT_GE(evaluation["segmentation"]["dice"].get<double>(), 0.95) << evaluation.dump(2);
  EXPECT_DOUBLE_EQ(evaluation["path"]["inside_fraction"].get<double>(), 1.0) << evaluation.dump(2);
  EXPECT_GE(evaluation["path"]["coverage"].get<double>(), 0.95) << evaluation.dump(2);
}

TEST(CliRun, RefusesToOverwriteItsOwnConfig)
{
  lumen::test::ScratchFolder scratch;
  const std::string config = R"({"source": "phantom", "phantom": {"size": "small"}})";
  {
    std::ofstream(scratch / "run.json") << config;
  }
  const auto r = RunLumen(
    { "run", "--config", (scratch / "run.json").string(), "--out", scratch.path().string() });
  EXPECT_LUMEN_ERROR(r, 2, "run.json");
  EXPECT_EQ(ReadFileText(scratch / "run.json"), config);
  EXPECT_EQ(lumen::test::CountFiles(scratch.path()), 1u);
}

TEST(CliRun, BadInputsAreOneLineAndWriteNothing)
{
  lumen::test::ScratchFolder scratch;
  const auto out = scratch / "out";
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", (scratch / "missing.nrrd").string(), "--out", out.string() }), 1,
    "missing.nrrd");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "phantom", "--size", "huge", "--out", out.string() }), 2, "size");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "phantom", "--spacing", "1,2", "--out", out.string() }), 2, "--spacing");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "phantom", "--seed", "1,2", "--out", out.string() }), 2, "--seed");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "phantom", "--preset", "fastest", "--out", out.string() }), 2, "--preset");
  lumen::test::ScratchFolder configs;
  {
    std::ofstream(configs / "bad.json") << R"({"source": "phantom", "colour": "blue"})";
    std::ofstream(configs / "badstage.json") << R"({"surface": {"smoothing": "lots"}})";
    std::ofstream(configs / "broken.json") << R"({"source": )";
    std::ofstream(configs / "badtexture.json") << R"({"texture": {"patch_size": -4}})";
    std::ofstream(configs / "texturekey.json") << R"({"texture": {"texels": 8}})";
  }
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "--config", (configs / "bad.json").string(), "--out", out.string() }), 2,
    "colour");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "--config", (configs / "badstage.json").string(), "--out", out.string() }), 2,
    "surface");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "--config", (configs / "broken.json").string(), "--out", out.string() }), 1,
    "broken.json");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "--config", (configs / "badtexture.json").string(), "--out", out.string() }),
    2, "patch_size");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "--config", (configs / "texturekey.json").string(), "--out", out.string() }),
    2, "texels");
  EXPECT_FALSE(std::filesystem::exists(out));
}

namespace
{
/// The long flags ("--name") listed in a command's --help.
std::set<std::string> HelpFlags(const std::string& command)
{
  const auto r = RunLumen({ command, "--help" });
  EXPECT_EQ(r.ExitCode, 0) << r.Err;
  std::set<std::string> flags;
  const std::regex flag("(^|[ ,])(--[a-z][a-z-]*)");
  for (auto it = std::sregex_iterator(r.Out.begin(), r.Out.end(), flag);
       it != std::sregex_iterator(); ++it)
  {
    flags.insert((*it)[2]);
  }
  return flags;
}
} // namespace

TEST(CliRun, EverySegmentationFlagOfSegmentIsOnRun)
{
  const std::set<std::string> segment = HelpFlags("segment");
  const std::set<std::string> run = HelpFlags("run");
  ASSERT_GT(segment.size(), 20u);
  // The files of `lumen segment` alone: its input seeds file, outputs and --config.
  const std::set<std::string> own{ "--seeds", "--out", "--levelset", "--config", "--help" };
  for (const std::string& flag : segment)
  {
    if (own.count(flag) == 0)
    {
      EXPECT_EQ(run.count(flag), 1u) << flag << " is on `lumen segment` but not on `lumen run`";
    }
  }
}

TEST(CliRun, SegmentationFlagsReachTheRunsParameters)
{
  lumen::test::ScratchFolder scratch;
  const auto a = scratch / "out";
  const auto r = RunLumen({ "-q", "run", "phantom", "--size", "small", "--no-texture", "--out",
    a.string(), "--mode", "edge", "--preset", "itksnap-edge", "--lower", "-1100", "--upper", "-400",
    "--band", "-15,25", "--smoothness", "8", "--region-sigma", "1.5", "--roi-margin", "20",
    "--iterations", "600", "--curvature", "0.3" });
  // The threshold values are saved though edge speed does not use them: the run is reproducible
  // from run.json whatever mode a later run picks.
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  const auto run = nlohmann::json::parse(ReadFileText(a / "run.json"))["segmentation"];
  EXPECT_EQ(run["mode"], "edge");
  EXPECT_EQ(run["advection"].get<double>(), 2.0);
  EXPECT_EQ(run["threshold_lower"].get<double>(), -1100.0);
  EXPECT_EQ(run["threshold_upper"].get<double>(), -400.0);
  ASSERT_EQ(run["threshold_bands"].size(), 1u);
  EXPECT_EQ(run["threshold_bands"][0][0].get<double>(), -15.0);
  EXPECT_EQ(run["threshold_bands"][0][1].get<double>(), 25.0);
  EXPECT_EQ(run["threshold_smoothness"].get<double>(), 8.0);
  EXPECT_EQ(run["region_sigma"].get<double>(), 1.5);
  EXPECT_EQ(run["roi_margin"].get<double>(), 20.0);
  EXPECT_EQ(run["iterations"].get<int>(), 600);
  EXPECT_EQ(run["curvature"].get<double>(), 0.3);
  const auto evaluation = nlohmann::json::parse(ReadFileText(a / "evaluation.json"));
  EXPECT_GE(evaluation["segmentation"]["dice"].get<double>(), 0.95) << evaluation.dump(2);

  const auto out = (scratch / "bad").string();
  EXPECT_LUMEN_ERROR(RunLumen({ "run", "phantom", "--band", "25,-15", "--out", out }), 2, "--band");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "phantom", "--smoothness", "-1", "--out", out }), 2, "--smoothness");
  EXPECT_LUMEN_ERROR(RunLumen({ "run", "phantom", "--roi", "1,2,3", "--out", out }), 2, "--roi");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliRun, OrganFlagGeneratesThatOrgansPhantom)
{
  // The phantom is written before the stages run, so one iteration is enough to see which
  // phantom `--organ` made (the run itself may then stop at a later stage).
  lumen::test::ScratchFolder scratch;
  const auto out = scratch / "colon";
  RunLumen({ "-q", "run", "phantom", "--organ", "colon", "--collapsed", "--iterations", "1",
    "--no-texture", "--out", out.string() });
  const auto phantom = nlohmann::json::parse(ReadFileText(out / "phantom.json"));
  EXPECT_EQ(phantom["organ"], "colon");
  EXPECT_EQ(phantom["collapsed"], true);
  const auto run = nlohmann::json::parse(ReadFileText(out / "run.json"));
  EXPECT_EQ(run["phantom"]["organ"], "colon");
  EXPECT_EQ(run["segmentation"]["threshold_upper"].get<double>(), -700.0);
  const auto seeds = nlohmann::json::parse(ReadFileText(out / "seeds.json"));
  EXPECT_GE(seeds["centerline_length"].get<double>(), 1200.0);
  // An upper-GI organ keeps the upper-GI phantom, which has no collapsed segments.
  EXPECT_LUMEN_ERROR(RunLumen({ "run", "phantom", "--organ", "stomach", "--collapsed", "--out",
                       (scratch / "stomach").string() }),
    2, "collapsed");
}
