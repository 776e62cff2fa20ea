// lumen texture: lapped texture coordinates for a mesh with their metrics, the generated mucosa
// texture, and one-line errors that write nothing.
#include "lumenTestSupport.h"

#include <cmath>
#include <fstream>

using lumen::test::CountFiles;
using lumen::test::ReadFileText;
using lumen::test::RunLumen;
using lumen::test::ScratchFolder;

namespace
{

// An open tube (radius 10 mm, 60 mm long) as an OBJ file.
void WriteTubeObj(const std::filesystem::path& path, int around = 48, int along = 30)
{
  std::ofstream obj(path);
  for (int j = 0; j <= along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const double a = 2.0 * M_PI * i / around;
      obj << "v " << 10.0 * std::cos(a) << " " << 10.0 * std::sin(a) << " " << 2.0 * j << "\n";
    }
  }
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const int a = j * around + i + 1, b = j * around + (i + 1) % around + 1;
      obj << "f " << a << " " << b << " " << b + around << "\n";
      obj << "f " << a << " " << b + around << " " << a + around << "\n";
    }
  }
}

} // namespace

TEST(CliTexture, HelpHasAnExample)
{
  const auto r = RunLumen({ "texture", "--help" });
  EXPECT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Out.find("Example:"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("lumen texture "), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("--texels-per-mm"), std::string::npos) << r.Out;
}

TEST(CliTexture, TexturesATubeAndPrintsItsMetrics)
{
  ScratchFolder scratch;
  WriteTubeObj(scratch / "tube.obj");
  const auto r = RunLumen({ "texture", (scratch / "tube.obj").string(), "--out",
    (scratch / "out" / "tube.vtp").string(), "--patch-size", "12", "--seed", "3" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_TRUE(std::filesystem::exists(scratch / "out" / "tube.vtp"));
  EXPECT_TRUE(std::filesystem::exists(scratch / "out" / "tube-texture.png"));
  EXPECT_NE(r.Err.find("triangles: 2880"), std::string::npos) << r.Err;
  EXPECT_NE(r.Err.find("coverage: 100.00 %"), std::string::npos) << r.Err;
  EXPECT_NE(r.Err.find("flipped: 0;"), std::string::npos) << r.Err;
  EXPECT_NE(r.Err.find("angle distortion"), std::string::npos) << r.Err;
  const std::string vtp = ReadFileText(scratch / "out" / "tube.vtp");
  EXPECT_NE(vtp.find("PatchId"), std::string::npos);
  EXPECT_NE(vtp.find("TCoords"), std::string::npos);
  // An explicit texture is used as given and not copied.
  const auto g =
    RunLumen({ "texture", "--generate", "--out", (scratch / "t.png").string(), "--size", "64" });
  ASSERT_EQ(g.ExitCode, 0) << g.Err;
  const auto t = RunLumen({ "texture", (scratch / "tube.obj").string(), "--out",
    (scratch / "b" / "tube.vtp").string(), "--texture", (scratch / "t.png").string() });
  ASSERT_EQ(t.ExitCode, 0) << t.Err;
  EXPECT_EQ(CountFiles(scratch / "b"), 1u);
}

TEST(CliTexture, GenerateWritesASeededPng)
{
  ScratchFolder scratch;
  for (const char* name : { "a.png", "b.png" })
  {
    const auto r = RunLumen({ "texture", "--generate", "--out", (scratch / name).string(), "--size",
      "64", "--seed", "5" });
    ASSERT_EQ(r.ExitCode, 0) << r.Err;
  }
  const auto r = RunLumen({ "texture", "--generate", "--out", (scratch / "c.png").string(),
    "--size", "64", "--seed", "6" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  const std::string a = ReadFileText(scratch / "a.png");
  EXPECT_EQ(a.substr(1, 3), "PNG");
  EXPECT_EQ(a, ReadFileText(scratch / "b.png"));
  EXPECT_NE(a, ReadFileText(scratch / "c.png"));
}

TEST(CliTexture, BadInputIsOneLineAndWritesNothing)
{
  ScratchFolder scratch;
  WriteTubeObj(scratch / "tube.obj", 8, 2);
  const std::string mesh = (scratch / "tube.obj").string();
  const std::string out = (scratch / "out" / "x.vtp").string();
  EXPECT_LUMEN_ERROR(
    RunLumen({ "texture", (scratch / "missing.obj").string(), "--out", out }), 1, "missing.obj");
  EXPECT_LUMEN_ERROR(RunLumen({ "texture", mesh, "--out", out, "--alpha", mesh }), 2, "--alpha");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "texture", mesh, "--out", (scratch / "x.txt").string() }), 2, "--out");
  EXPECT_LUMEN_ERROR(RunLumen({ "texture", mesh, "--out", mesh }), 2, "--out");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "texture", mesh, "--out", out, "--patch-size", "0" }), 2, "--patch-size");
  EXPECT_LUMEN_ERROR(RunLumen({ "texture", "--out", out }), 2, "MESH");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "texture", mesh, "--generate", "--out", (scratch / "m.png").string() }), 2, "MESH");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "texture", "--generate", "--out", (scratch / "m.png").string(), "--size", "3" }), 2,
    "--size");
  // A texture that is not an image, and an alpha mask of another size.
  {
    std::ofstream(scratch / "fake.png") << "not a png";
  }
  EXPECT_LUMEN_ERROR(
    RunLumen({ "texture", mesh, "--out", out, "--texture", (scratch / "fake.png").string() }), 1,
    "fake.png");
  ASSERT_EQ(
    RunLumen({ "texture", "--generate", "--out", (scratch / "t64.png").string(), "--size", "64" })
      .ExitCode,
    0);
  ASSERT_EQ(
    RunLumen({ "texture", "--generate", "--out", (scratch / "t32.png").string(), "--size", "32" })
      .ExitCode,
    0);
  EXPECT_LUMEN_ERROR(RunLumen({ "texture", mesh, "--out", out, "--texture",
                       (scratch / "t64.png").string(), "--alpha", (scratch / "t32.png").string() }),
    1, "t32.png");
  EXPECT_EQ(CountFiles(scratch / "out"), 0u);
}

TEST(CliTexture, AlphaMaskMakesBlendedSplotchOverlays)
{
  ScratchFolder scratch;
  WriteTubeObj(scratch / "tube.obj", 96, 60);
  // A 128-texel texture at 6 texels/mm covers 21.3 mm; 16 mm patches are opaque to 75 %.
  ASSERT_EQ(
    RunLumen({ "texture", "--generate", "--out", (scratch / "t.png").string(), "--size", "128" })
      .ExitCode,
    0);
  const auto m = RunLumen({ "texture", "--generate", "--splotch", "--out",
    (scratch / "mask.png").string(), "--size", "128", "--texels-per-mm", "6" });
  ASSERT_EQ(m.ExitCode, 0) << m.Err;
  EXPECT_NE(m.Err.find("splotch alpha mask, opaque to 75 %"), std::string::npos) << m.Err;
  const auto r = RunLumen({ "texture", (scratch / "tube.obj").string(), "--out",
    (scratch / "out" / "tube.vtp").string(), "--texture", (scratch / "t.png").string(), "--alpha",
    (scratch / "mask.png").string(), "--texels-per-mm", "6" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Err.find("coverage: 100.00 %"), std::string::npos) << r.Err;
  EXPECT_NE(r.Err.find("overlay cells (Layer 1)"), std::string::npos) << r.Err;
  EXPECT_EQ(r.Err.find("splotches: 0 "), std::string::npos) << r.Err;
  EXPECT_TRUE(std::filesystem::exists(scratch / "out" / "tube-texture.png"));
  const std::string vtp = ReadFileText(scratch / "out" / "tube.vtp");
  EXPECT_NE(vtp.find("\"Layer\""), std::string::npos);
  EXPECT_NE(vtp.find("\"SplotchAlpha\""), std::string::npos);
  // A patch too large for the mask to fade: a parameter error naming --patch-size.
  EXPECT_LUMEN_ERROR(RunLumen({ "texture", "--generate", "--splotch", "--out",
                       (scratch / "big.png").string(), "--size", "128", "--patch-size", "30" }),
    2, "--patch-size");
}
