// `lumen segment`: the mask, its parameters and statistics beside it, reproduction from the
// saved parameters, and one-line errors that write nothing.
#include "lumenTestSupport.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

using lumen::test::CountFiles;
using lumen::test::ReadFileText;
using lumen::test::RunLumen;

namespace
{
std::filesystem::path MakePhantom(
  const lumen::test::ScratchFolder& scratch, const std::string& modality = "ct")
{
  const auto folder = scratch / ("phantom-" + modality);
  const auto r =
    RunLumen({ "phantom", "--out", folder.string(), "--size", "small", "--modality", modality });
  EXPECT_EQ(r.ExitCode, 0) << r.Err;
  return folder;
}
/// A small CT (48^3 voxels of 1 mm, soft tissue at +40 HU) holding an air-filled capsule along z
/// (radius 6 mm, from z = 8 to 40 mm, centred on x = y = 24 mm), like a short airway.
void WriteAirCapsule(const std::filesystem::path& file)
{
  std::string text = "NRRD0004\ntype: short\ndimension: 3\nspace: left-posterior-superior\n"
                     "sizes: 48 48 48\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
                     "endian: little\nencoding: raw\nspace origin: (0,0,0)\n\n";
  for (int k = 0; k < 48; ++k)
  {
    for (int j = 0; j < 48; ++j)
    {
      for (int i = 0; i < 48; ++i)
      {
        const double z = std::clamp(static_cast<double>(k), 8.0, 40.0);
        const double d =
          std::sqrt((i - 24.0) * (i - 24.0) + (j - 24.0) * (j - 24.0) + (k - z) * (k - z));
        const auto v = static_cast<std::uint16_t>(static_cast<std::int16_t>(d < 6.0 ? -1000 : 40));
        text.push_back(static_cast<char>(v & 0xff));
        text.push_back(static_cast<char>(v >> 8));
      }
    }
  }
  lumen::test::WriteBytes(file, text);
}

/// A float NRRD of `n`^3 voxels of `spacing` mm at `origin`: the air capsule's probability (1
/// inside its 6 mm radius, 0 beyond 8 mm, linear between), except the first voxel, `first`
/// (NaN or out of range for the refused images; a negative value makes it a speed image).
void WriteCapsuleMap(const std::filesystem::path& file, int n, double spacing,
  const std::array<double, 3>& origin, float first)
{
  std::ostringstream header;
  header << "NRRD0004\ntype: float\ndimension: 3\nspace: left-posterior-superior\nsizes: " << n
         << " " << n << " " << n << "\nspace directions: (" << spacing << ",0,0) (0," << spacing
         << ",0) (0,0," << spacing << ")\nendian: little\nencoding: raw\nspace origin: ("
         << origin[0] << "," << origin[1] << "," << origin[2] << ")\n\n";
  std::string text = header.str();
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const double x = origin[0] + i * spacing;
        const double y = origin[1] + j * spacing;
        const double z = std::clamp(origin[2] + k * spacing, 8.0, 40.0);
        const double d = std::sqrt((x - 24.0) * (x - 24.0) + (y - 24.0) * (y - 24.0) +
          (origin[2] + k * spacing - z) * (origin[2] + k * spacing - z));
        float v = static_cast<float>(std::clamp((8.0 - d) / 2.0, 0.0, 1.0));
        if (i == 0 && j == 0 && k == 0)
        {
          v = first;
        }
        char bytes[sizeof(float)];
        std::memcpy(bytes, &v, sizeof(float));
        text.append(bytes, sizeof(float));
      }
    }
  }
  lumen::test::WriteBytes(file, text);
}

/// Runs `lumen -q ...`: progress lines would otherwise precede the one error line.
lumen::test::RunResult Quiet(std::vector<std::string> arguments)
{
  arguments.insert(arguments.begin(), "-q");
  return RunLumen(arguments);
}
} // namespace

TEST(CliSegment, HelpEndsWithAnExample)
{
  const auto r = RunLumen({ "segment", "--help" });
  EXPECT_EQ(r.ExitCode, 0);
  EXPECT_NE(r.Out.find("Example:"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("lumen segment "), std::string::npos) << r.Out;
}

TEST(CliSegment, PhantomMaskParametersAndStatisticsReproducible)
{
  lumen::test::ScratchFolder scratch;
  const auto phantom = MakePhantom(scratch);
  const auto out = scratch / "out";
  const auto r = RunLumen({ "segment", (phantom / "volume.nrrd").string(), "--seeds",
    (phantom / "seeds.json").string(), "--mode", "threshold", "--preset", "itksnap-region", "--out",
    (out / "mask.nrrd").string(), "--levelset", (out / "ls.nrrd").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  for (const char* name : { "mask.nrrd", "ls.nrrd", "mask.params.json", "mask.stats.json" })
  {
    EXPECT_TRUE(std::filesystem::exists(out / name)) << name;
  }
  const auto params = nlohmann::json::parse(ReadFileText(out / "mask.params.json"));
  EXPECT_EQ(params["mode"], "threshold");
  EXPECT_EQ(params["advection"], 0.0);
  EXPECT_EQ(params["seeds"].size(), 4u);
  const auto stats = nlohmann::json::parse(ReadFileText(out / "mask.stats.json"));
  EXPECT_GT(stats["volume_ml"].get<double>(), 100.0);
  // Time per phase: the speed image and the iterations at least, within the total.
  const auto& phases = stats["seconds_per_phase"];
  ASSERT_TRUE(phases.contains("speed") && phases.contains("iterations")) << phases.dump();
  double phaseSum = 0.0;
  for (const auto& [phase, seconds] : phases.items())
  {
    EXPECT_GE(seconds.get<double>(), 0.0) << phase;
    phaseSum += seconds.get<double>();
  }
  EXPECT_LE(phaseSum, stats["seconds_total"].get<double>() + 0.01);

  // The saved parameters reproduce the mask exactly; a flag overrides the file.
  const auto again = RunLumen({ "segment", (phantom / "volume.nrrd").string(), "--config",
    (out / "mask.params.json").string(), "--out", (scratch / "again" / "mask.nrrd").string() });
  ASSERT_EQ(again.ExitCode, 0) << again.Err;
  EXPECT_EQ(ReadFileText(out / "mask.nrrd"), ReadFileText(scratch / "again" / "mask.nrrd"));

  // lumen evaluate --mask --truth: the phantom's target.
  const auto e = RunLumen({ "evaluate", "--mask", (out / "mask.nrrd").string(), "--truth",
    (phantom / "truth-mask.nrrd").string() });
  ASSERT_EQ(e.ExitCode, 0) << e.Err;
  const auto metrics = nlohmann::json::parse(e.Out);
  EXPECT_GE(metrics["dice"].get<double>(), 0.95);
  EXPECT_GT(metrics["hausdorff95_mm"].get<double>(), 0.0);
  EXPECT_LUMEN_ERROR(
    RunLumen({ "-q", "evaluate", "--mask", (out / "mask.nrrd").string() }), 2, "--truth");
}

TEST(CliSegment, SweepWritesRowsAndResumes)
{
  lumen::test::ScratchFolder scratch;
  const auto phantom = MakePhantom(scratch);
  const auto config = scratch / "sweep.json";
  {
    std::ofstream(config) << nlohmann::json{
      { "volumes",
        { { { "name", "small" }, { "volume", "phantom-ct/volume.nrrd" },
          { "truth", "phantom-ct/truth-mask.nrrd" }, { "seeds", "phantom-ct/seeds.json" } } } },
      { "base", { { "mode", "threshold" }, { "preset", "itksnap-region" } } },
      { "grid", { { "curvature", { 0.2, 0.5 } } } }
    }.dump();
  }
  const auto out = scratch / "results";
  const auto r = RunLumen({ "sweep", "--config", config.string(), "--out", out.string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  const auto rows = nlohmann::json::parse(ReadFileText(out / "sweep.json"))["rows"];
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows)
  {
    EXPECT_FALSE(row.contains("error")) << row.dump();
    EXPECT_GE(row["metrics"]["dice"].get<double>(), 0.9) << row.dump();
  }
  EXPECT_EQ(lumen::test::CountLines(ReadFileText(out / "sweep.csv")), 3);
  const auto again = RunLumen({ "sweep", "--config", config.string(), "--out", out.string() });
  ASSERT_EQ(again.ExitCode, 0) << again.Err;
  EXPECT_NE(again.Out.find("0 run now"), std::string::npos) << again.Out;

  const auto bad = scratch / "bad.json";
  {
    std::ofstream(bad) << R"({"volumes": [], "grdi": {}})";
  }
  EXPECT_LUMEN_ERROR(
    RunLumen({ "-q", "sweep", "--config", bad.string(), "--out", out.string() }), 2, "grdi");
}

TEST(CliSegment, BadInputsAreOneLineAndWriteNothing)
{
  lumen::test::ScratchFolder scratch;
  const auto phantom = MakePhantom(scratch);
  const std::string volume = (phantom / "volume.nrrd").string();
  const std::string seeds = (phantom / "seeds.json").string();
  const auto out = scratch / "out";
  const std::string mask = (out / "mask.nrrd").string();
  EXPECT_LUMEN_ERROR(
    Quiet({ "segment", (scratch / "missing.nrrd").string(), "--seed", "0,0,0", "--out", mask }), 1,
    "missing.nrrd");
  EXPECT_LUMEN_ERROR(
    Quiet({ "segment", volume, "--seeds", seeds, "--preset", "fast", "--out", mask }), 2,
    "unknown preset 'fast'");
  EXPECT_LUMEN_ERROR(
    Quiet({ "segment", volume, "--seeds", seeds, "--iterations", "0", "--out", mask }), 2,
    "iterations");
  EXPECT_LUMEN_ERROR(
    Quiet({ "segment", volume, "--seed", "1000,0,0", "--out", mask }), 2, "seed 1");
  EXPECT_LUMEN_ERROR(
    Quiet({ "segment", volume, "--index", "--seed", "500,5,5", "--out", mask }), 2, "outside");
  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume, "--seed", "1,2", "--out", mask }), 2, "--seed");
  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume, "--out", mask }), 2, "--seed");
  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume, "--seeds", seeds, "--out", volume }), 2, "--out");
  // Seeds where the speed is negative (the lumen is outside these bounds) cannot grow.
  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume, "--seeds", seeds, "--mode", "threshold", "--lower",
                       "500", "--upper", "600", "--out", mask }),
    1, "speed");
  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume, "--seeds", seeds, "--mode", "threshold", "--band",
                       "30,10", "--out", mask }),
    2, "--band '30,10'");
  EXPECT_LUMEN_ERROR(
    Quiet({ "segment", volume, "--seeds", seeds, "--band", "30", "--out", mask }), 2, "--band");
  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume, "--seeds", seeds, "--mode", "threshold",
                       "--interface-width", "-1", "--out", mask }),
    2, "--interface-width: -1 is out of range");
  EXPECT_LUMEN_ERROR(
    Quiet({ "segment", volume, "--seeds", seeds, "--resample", "50", "--out", mask }), 2,
    "--resample: 50");
  // A value from --config is named by its key and the file, not by a flag.
  const std::string paramsFile = (scratch / "params.json").string();
  lumen::test::WriteBytes(paramsFile, R"({"resample_mm": 50})");
  const auto fromFile =
    Quiet({ "segment", volume, "--seeds", seeds, "--config", paramsFile, "--out", mask });
  EXPECT_LUMEN_ERROR(fromFile, 2, "resample_mm: 50");
  EXPECT_EQ(fromFile.Err.find("--resample"), std::string::npos) << fromFile.Err;
  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume, "--seeds", seeds, "--resample", "2", "--roi",
                       "0,0,0,10,10,10", "--out", mask }),
    2, "resample_mm");
  const auto config = scratch / "bad.json";
  {
    std::ofstream(config) << R"({"propagaton": 1.0})";
  }
  EXPECT_LUMEN_ERROR(
    Quiet({ "segment", volume, "--seeds", seeds, "--config", config.string(), "--out", mask }), 2,
    "propagaton");
  const auto rgb = MakePhantom(scratch, "rgb");
  EXPECT_LUMEN_ERROR(Quiet({ "segment", (rgb / "volume.nrrd").string(), "--seeds",
                       (rgb / "seeds.json").string(), "--mode", "edge", "--out", mask }),
    2, "cluster");
  EXPECT_EQ(CountFiles(out), 0u);
}

TEST(CliSegment, FluidLevelPhantomWithGasAndFluidBandsAndAFluidBubble)
{
  lumen::test::ScratchFolder scratch;
  const auto phantom = scratch / "phantom";
  ASSERT_EQ(
    RunLumen({ "phantom", "--out", phantom.string(), "--size", "small", "--fluid-level" }).ExitCode,
    0);
  const auto out = scratch / "out";
  // The phantom's seeds (one of them in the fluid) and, added to them, one more bubble in the
  // fluid, which lies in the posterior (+y) stomach under the gas.
  const auto r = RunLumen({ "segment", (phantom / "volume.nrrd").string(), "--seeds",
    (phantom / "seeds.json").string(), "--seed", "40,-6.8,-123.4,8", "--mode", "threshold",
    "--preset", "itksnap-region", "--lower", "-1100", "--upper", "-400", "--band", "-15,25",
    "--smoothness", "8", "--region-sigma", "1.5", "--out", (out / "mask.nrrd").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  const auto params = nlohmann::json::parse(ReadFileText(out / "mask.params.json"));
  const auto phantomSeeds = nlohmann::json::parse(ReadFileText(phantom / "seeds.json"));
  EXPECT_EQ(params["seeds"].size(), phantomSeeds["seeds"].size() + 1);
  EXPECT_EQ(params["threshold_bands"], nlohmann::json::parse("[[-15.0, 25.0]]"));
  EXPECT_EQ(params["threshold_smoothness"], 8.0);
  EXPECT_EQ(params["region_sigma"], 1.5);
  EXPECT_EQ(params["threshold_interface_width"], 5.0);
  const auto e = RunLumen({ "evaluate", "--mask", (out / "mask.nrrd").string(), "--truth",
    (phantom / "truth-mask.nrrd").string() });
  ASSERT_EQ(e.ExitCode, 0) << e.Err;
  const auto metrics = nlohmann::json::parse(e.Out);
  EXPECT_GE(metrics["dice"].get<double>(), 0.95) << e.Out;
}

TEST(CliSegment, OrganPresetOnSegmentAndRunWithFlagsOverridingIt)
{
  lumen::test::ScratchFolder scratch;
  const std::string volume = (scratch / "capsule.nrrd").string();
  WriteAirCapsule(volume);
  // segment: the airway's bands with the upper bound given on the command line.
  const auto s = Quiet({ "segment", volume, "--seed", "24,24,24,3", "--organ", "airway", "--upper",
    "-950", "--out", (scratch / "seg" / "mask.nrrd").string() });
  ASSERT_EQ(s.ExitCode, 0) << s.Err;
  const auto params = nlohmann::json::parse(ReadFileText(scratch / "seg" / "mask.params.json"));
  EXPECT_EQ(params["mode"], "threshold");
  EXPECT_EQ(params["threshold_lower"].get<double>(), -1100.0);
  EXPECT_EQ(params["threshold_upper"].get<double>(), -950.0);
  EXPECT_EQ(params["curvature"].get<double>(), 0.3);
  EXPECT_EQ(params["iterations"].get<int>(), 2000);
  const auto stats = nlohmann::json::parse(ReadFileText(scratch / "seg" / "mask.stats.json"));
  // Inside the capsule's air (4,383 voxels, 4.38 mL), none of the tissue around it.
  EXPECT_GT(stats["volume_ml"].get<double>(), 1.0);
  EXPECT_LE(stats["volume_ml"].get<double>(), 4.39);

  // run: the organ sets the path's parameters too; --curvature overrides the organ's.
  const auto out = scratch / "run";
  const auto r = Quiet({ "run", volume, "--seed", "24,24,24,3", "--organ", "airway", "--curvature",
    "0.7", "--no-texture", "--out", out.string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  const auto run = nlohmann::json::parse(ReadFileText(out / "run.json"));
  EXPECT_EQ(run["segmentation"]["mode"], "threshold");
  EXPECT_EQ(run["segmentation"]["threshold_upper"].get<double>(), -930.0);
  EXPECT_EQ(run["segmentation"]["curvature"].get<double>(), 0.7);
  EXPECT_EQ(run["path"]["clearance"].get<double>(), 0.2);
  EXPECT_TRUE(std::filesystem::exists(out / "path.vtp"));

  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume, "--seed", "24,24,24", "--organ", "lung", "--out",
                       (scratch / "bad.nrrd").string() }),
    2, "--organ");
  EXPECT_LUMEN_ERROR(
    Quiet({ "run", volume, "--organ", "lung", "--out", (scratch / "bad").string() }), 2, "--organ");
  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume, "--seed", "24,24,24", "--on-leak", "ignore",
                       "--out", (scratch / "bad.nrrd").string() }),
    2, "--on-leak");
  EXPECT_LUMEN_ERROR(
    Quiet({ "run", volume, "--leak-growth", "0.5", "--out", (scratch / "bad").string() }), 2,
    "--leak-growth");
  // The statistics say there was no leak.
  EXPECT_TRUE(stats.contains("leak"));
  EXPECT_TRUE(stats["leak"].is_null());
  EXPECT_FALSE(std::filesystem::exists(scratch / "bad"));
}

TEST(CliSegment, LeakTextureFlagOnSegmentAndRun)
{
  lumen::test::ScratchFolder scratch;
  const std::string volume = (scratch / "capsule.nrrd").string();
  WriteAirCapsule(volume);
  const auto help = RunLumen({ "segment", "--help" });
  EXPECT_NE(help.Out.find("--leak-texture"), std::string::npos) << help.Out;
  // The capsule's air against soft tissue: nothing in the band is unlike the bubble's air.
  const auto s = Quiet({ "segment", volume, "--seed", "24,24,24,3", "--mode", "threshold",
    "--leak-texture", "5", "--out", (scratch / "seg" / "mask.nrrd").string() });
  ASSERT_EQ(s.ExitCode, 0) << s.Err;
  const auto params = nlohmann::json::parse(ReadFileText(scratch / "seg" / "mask.params.json"));
  EXPECT_EQ(params["leak_texture"].get<double>(), 5.0);
  const auto stats = nlohmann::json::parse(ReadFileText(scratch / "seg" / "mask.stats.json"));
  EXPECT_TRUE(stats["leak"].is_null());
  EXPECT_TRUE(stats["seconds_per_phase"].contains("leak_texture"));
  // The airway preset turns it on; a flag given as well overrides it.
  const auto o = Quiet({ "segment", volume, "--seed", "24,24,24,3", "--organ", "airway",
    "--leak-texture", "0", "--out", (scratch / "off" / "mask.nrrd").string() });
  ASSERT_EQ(o.ExitCode, 0) << o.Err;
  EXPECT_EQ(
    nlohmann::json::parse(ReadFileText(scratch / "off" / "mask.params.json"))["leak_texture"]
      .get<double>(),
    0.0);
  const auto out = scratch / "run";
  const auto r = Quiet({ "run", volume, "--seed", "24,24,24,3", "--organ", "airway", "--no-texture",
    "--out", out.string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  const auto run = nlohmann::json::parse(ReadFileText(out / "run.json"));
  EXPECT_EQ(run["segmentation"]["leak_texture"].get<double>(), 5.0);
  EXPECT_LUMEN_ERROR(
    Quiet({ "run", volume, "--leak-texture", "0.5", "--out", (scratch / "bad").string() }), 2,
    "--leak-texture");
  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume, "--seed", "24,24,24", "--leak-texture", "200",
                       "--out", (scratch / "bad.nrrd").string() }),
    2, "--leak-texture");
  EXPECT_FALSE(std::filesystem::exists(scratch / "bad"));
  EXPECT_FALSE(std::filesystem::exists(scratch / "bad.nrrd"));
}

TEST(CliSegment, SpeedImageReplacesTheComputedSpeedOnSegmentAndRun)
{
  lumen::test::ScratchFolder scratch;
  const auto volume = scratch / "capsule.nrrd";
  WriteAirCapsule(volume);
  const auto help = RunLumen({ "segment", "--help" });
  EXPECT_NE(help.Out.find("--speed-image"), std::string::npos) << help.Out;
  EXPECT_NE(help.Out.find("2p - 1"), std::string::npos) << help.Out;
  // The capsule's probability on a coarser grid (2 mm) with another origin: resampled.
  const auto map = scratch / "map.nrrd";
  WriteCapsuleMap(map, 26, 2.0, { -1.0, -1.0, -1.0 }, 0.0f);
  const auto out = scratch / "out";
  const auto r = Quiet({ "segment", volume.string(), "--seed", "24,24,24,3", "--speed-image",
    map.string(), "--out", (out / "mask.nrrd").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  const auto params = nlohmann::json::parse(ReadFileText(out / "mask.params.json"));
  EXPECT_EQ(params["speed_image"], map.string());
  // The capsule holds pi 6^2 (32 + 4/3 6) mm^3 = 4.52 mL; the map's half-way is at 7 mm.
  const auto stats = nlohmann::json::parse(ReadFileText(out / "mask.stats.json"));
  EXPECT_GT(stats["volume_ml"].get<double>(), 4.0);
  EXPECT_LT(stats["volume_ml"].get<double>(), 8.0);

  // `lumen run` binds the same flag and saves it in run.json under the same key.
  const auto run = scratch / "run";
  const auto rr = Quiet({ "run", volume.string(), "--seed", "24,24,24,3", "--speed-image",
    map.string(), "--no-texture", "--out", run.string() });
  EXPECT_EQ(rr.ExitCode, 0) << rr.Err;
  const auto runJson = nlohmann::json::parse(ReadFileText(run / "run.json"));
  EXPECT_EQ(runJson["segmentation"]["speed_image"], map.string());
  // In run.json it is validated like the other keys.
  const auto config = scratch / "badmap.json";
  {
    std::ofstream(config) << R"({"source": "phantom", "segmentation": {"speed_image": "map.txt"}})";
  }
  EXPECT_LUMEN_ERROR(
    Quiet({ "run", "--config", config.string(), "--out", (scratch / "bad").string() }), 2,
    "segmentation.speed_image");
}

TEST(CliSegment, BadSpeedImagesAreOneLineNamingTheFileAndWriteNothing)
{
  lumen::test::ScratchFolder scratch;
  const auto volume = scratch / "capsule.nrrd";
  WriteAirCapsule(volume);
  WriteCapsuleMap(
    scratch / "nan.nrrd", 48, 1.0, { 0.0, 0.0, 0.0 }, std::numeric_limits<float>::quiet_NaN());
  WriteCapsuleMap(scratch / "range.nrrd", 48, 1.0, { 0.0, 0.0, 0.0 }, 2.5f);
  WriteCapsuleMap(scratch / "away.nrrd", 48, 1.0, { 500.0, 0.0, 0.0 }, 0.0f);
  const auto out = scratch / "out";
  const struct
  {
    const char* File;
    const char* Why;
  } cases[] = { { "missing.nrrd", "missing.nrrd" }, { "nan.nrrd", "NaN" },
    { "range.nrrd", "neither a probability map in [0, 1] nor a speed in [-1, 1]" },
    { "away.nrrd", "does not overlap the volume" } };
  for (const auto& c : cases)
  {
    const auto r = Quiet({ "segment", volume.string(), "--seed", "24,24,24,3", "--speed-image",
      (scratch / c.File).string(), "--out", (out / "mask.nrrd").string() });
    EXPECT_LUMEN_ERROR(r, 1, std::string("speed image '") + (scratch / c.File).string());
    EXPECT_NE(r.Err.find(c.Why), std::string::npos) << r.Err;
  }
  EXPECT_LUMEN_ERROR(Quiet({ "segment", volume.string(), "--seed", "24,24,24,3", "--speed-image",
                       (scratch / "map.txt").string(), "--out", (out / "mask.nrrd").string() }),
    2, "--speed-image");
  EXPECT_EQ(CountFiles(out), 0u);
}
