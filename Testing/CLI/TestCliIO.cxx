// `lumen info` and `lumen convert` as a user runs them: the input files are written byte by byte
// here (a NRRD, an ObjBIN, a legacy VTK mesh), so the test does not rely on the code under test
// to make its own inputs.
#include "lumenTestSupport.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

using lumen::test::CountFiles;
using lumen::test::PutF32;
using lumen::test::PutU32;
using lumen::test::RunLumen;
using lumen::test::ScratchFolder;
using lumen::test::WriteBytes;

namespace
{
/// A 4 x 3 x 2 short NRRD, values -1000 + 10 i, oblique-free, origin (5, -7, 12.5).
std::string SmallNrrd()
{
  std::string text = "NRRD0004\n"
                     "type: short\n"
                     "dimension: 3\n"
                     "space: left-posterior-superior\n"
                     "sizes: 4 3 2\n"
                     "space directions: (0.5,0,0) (0,0.75,0) (0,0,2)\n"
                     "endian: little\n"
                     "encoding: raw\n"
                     "space origin: (5,-7,12.5)\n"
                     "\n";
  for (int i = 0; i < 24; ++i)
  {
    const auto v = static_cast<std::uint16_t>(static_cast<std::int16_t>(-1000 + 10 * i));
    text.push_back(static_cast<char>(v & 0xff));
    text.push_back(static_cast<char>(v >> 8));
  }
  return text;
}

/// A tetrahedron as ObjBIN (4 points, 4 triangles, texture coordinates).
std::string TetraObjBin()
{
  std::string bytes;
  PutU32(bytes, 4);
  PutU32(bytes, 4);
  const float p[12] = { 0, 0, 0, 10, 0, 0, 0, 10, 0, 0, 0, 10 };
  for (float f : p)
  {
    PutF32(bytes, f);
  }
  const std::uint32_t t[12] = { 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3 };
  for (std::uint32_t i : t)
  {
    PutU32(bytes, i);
  }
  for (int i = 0; i < 8; ++i)
  {
    PutF32(bytes, 0.125f * i);
  }
  return bytes;
}
} // namespace

TEST(CliIO, InfoDescribesAVolume)
{
  ScratchFolder scratch;
  WriteBytes(scratch / "small.nrrd", SmallNrrd());
  const auto r = RunLumen({ "info", (scratch / "small.nrrd").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Out.find("4 x 3 x 2 voxels"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("0.5 x 0.75 x 2 mm"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("5, -7, 12.5 mm"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("short"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("-1000 .. -770"), std::string::npos) << r.Out;
}

TEST(CliIO, InfoPointInMillimetresOrVoxelIndex)
{
  ScratchFolder scratch;
  WriteBytes(scratch / "small.nrrd", SmallNrrd());
  // Voxel (2, 1, 1) has value -1000 + 10 * (2 + 4 * 1 + 12 * 1) = -820, at mm (6, -6.25, 14.5).
  const auto byIndex = RunLumen(
    { "info", (scratch / "small.nrrd").string(), "--point", "2,1,1", "--index", "--json" });
  ASSERT_EQ(byIndex.ExitCode, 0) << byIndex.Err;
  const auto a = nlohmann::json::parse(byIndex.Out)["points"][0];
  EXPECT_EQ(a["value"].get<double>(), -820.0);
  EXPECT_DOUBLE_EQ(a["mm"][0].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(a["mm"][1].get<double>(), -6.25);
  EXPECT_DOUBLE_EQ(a["mm"][2].get<double>(), 14.5);
  const auto byMm =
    RunLumen({ "info", (scratch / "small.nrrd").string(), "--point", "6,-6.25,14.5" });
  ASSERT_EQ(byMm.ExitCode, 0) << byMm.Err;
  EXPECT_NE(byMm.Out.find("index 2, 1, 1: value -820"), std::string::npos) << byMm.Out;
  const auto outside =
    RunLumen({ "info", (scratch / "small.nrrd").string(), "--point", "100,0,0" });
  EXPECT_NE(outside.Out.find("outside the image"), std::string::npos) << outside.Out;
  EXPECT_LUMEN_ERROR(
    RunLumen({ "info", (scratch / "small.nrrd").string(), "--point", "1,2" }), 2, "--point");
}

TEST(CliIO, InfoJsonForAVolumeAndAMesh)
{
  ScratchFolder scratch;
  WriteBytes(scratch / "small.nrrd", SmallNrrd());
  auto r = RunLumen({ "info", "--json", (scratch / "small.nrrd").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Out.find("\"kind\": \"volume\""), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("\"nan_voxels\": 0"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("\"pixel_type\": \"short\""), std::string::npos) << r.Out;

  WriteBytes(scratch / "tetra.objbin", TetraObjBin());
  r = RunLumen({ "info", "--json", (scratch / "tetra.objbin").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Out.find("\"kind\": \"mesh\""), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("\"points\": 4"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("\"triangles\": 4"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("\"texture_coordinates\": true"), std::string::npos) << r.Out;
}

TEST(CliIO, InfoCountsNonFiniteVoxels)
{
  ScratchFolder scratch;
  std::string text = "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 1\nendian: little\n"
                     "encoding: raw\n\n";
  PutF32(text, 1.5f);
  PutF32(text, std::numeric_limits<float>::quiet_NaN());
  PutF32(text, std::numeric_limits<float>::infinity());
  PutF32(text, -2.0f);
  WriteBytes(scratch / "nan.nrrd", text);
  const auto r = RunLumen({ "info", (scratch / "nan.nrrd").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Out.find("1 NaN, 1 Inf"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("-2 .. 1.5"), std::string::npos) << r.Out;
}

TEST(CliIO, ConvertVolumeAndMesh)
{
  ScratchFolder scratch;
  WriteBytes(scratch / "small.nrrd", SmallNrrd());
  auto r =
    RunLumen({ "convert", (scratch / "small.nrrd").string(), (scratch / "out.mha").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  r = RunLumen({ "info", (scratch / "out.mha").string() });
  EXPECT_NE(r.Out.find("-1000 .. -770"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("5, -7, 12.5 mm"), std::string::npos) << r.Out;

  const std::string tetra = TetraObjBin();
  WriteBytes(scratch / "tetra.objbin", tetra);
  r =
    RunLumen({ "convert", (scratch / "tetra.objbin").string(), (scratch / "tetra.vtp").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  r = RunLumen({ "convert", (scratch / "tetra.vtp").string(), (scratch / "back.objbin").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_TRUE(lumen::test::ReadFileText(scratch / "back.objbin") == tetra)
    << "ObjBIN -> VTP -> ObjBIN changed the bytes";
}

TEST(CliIO, ConvertOntoItsOwnInputIsRefused)
{
  ScratchFolder scratch;
  WriteBytes(scratch / "small.nrrd", SmallNrrd());
  const std::string before = lumen::test::ReadFileText(scratch / "small.nrrd");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "convert", (scratch / "small.nrrd").string(), (scratch / "small.nrrd").string() }),
    2, "input");
  EXPECT_EQ(lumen::test::ReadFileText(scratch / "small.nrrd"), before);
  EXPECT_EQ(CountFiles(scratch.path()), 1u);
}

TEST(CliIO, BadInputGivesOneErrorLineAndWritesNothing)
{
  ScratchFolder scratch;
  const auto out = scratch / "out";
  const std::string o = (out / "result.nrrd").string();
  // Missing file.
  EXPECT_LUMEN_ERROR(RunLumen({ "info", (scratch / "missing.nrrd").string() }), 1, "missing.nrrd");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "convert", (scratch / "missing.nrrd").string(), o }), 1, "missing.nrrd");
  // A folder with no DICOM.
  std::filesystem::create_directories(scratch / "notdicom");
  WriteBytes(scratch / "notdicom" / "readme.txt", "hello\n");
  EXPECT_LUMEN_ERROR(RunLumen({ "convert", (scratch / "notdicom").string(), o }), 1, "no DICOM");
  // An empty folder.
  std::filesystem::create_directories(scratch / "empty");
  EXPECT_LUMEN_ERROR(RunLumen({ "info", (scratch / "empty").string() }), 1, "empty");
  // Garbage and truncated files of each format.
  const std::string nrrd = SmallNrrd();
  WriteBytes(scratch / "cut.nrrd", nrrd.substr(0, nrrd.size() - 10));
  EXPECT_LUMEN_ERROR(RunLumen({ "convert", (scratch / "cut.nrrd").string(), o }), 1, "cut.nrrd");
  for (const char* name :
    { "garbage.nrrd", "garbage.mha", "garbage.nii", "garbage.nii.gz", "garbage.vtp", "garbage.vtk",
      "garbage.stl", "garbage.obj", "garbage.ply", "garbage.3ds", "garbage.objbin" })
  {
    WriteBytes(scratch / name, std::string("certainly not a ") + name + "\n\x01\x02\x03\x04");
    EXPECT_LUMEN_ERROR(RunLumen({ "info", (scratch / name).string() }), 1, name);
  }
  // ObjBIN claiming 2^31 points.
  std::string huge;
  PutU32(huge, 0x80000000u);
  PutU32(huge, 1);
  huge += std::string(32, '\0');
  WriteBytes(scratch / "huge.objbin", huge);
  EXPECT_LUMEN_ERROR(
    RunLumen({ "convert", (scratch / "huge.objbin").string(), (out / "m.vtp").string() }), 1,
    "huge.objbin");
  // Unknown extensions, in and out; a volume to a mesh.
  WriteBytes(scratch / "small.nrrd", nrrd);
  WriteBytes(scratch / "data.xyz", "1 2 3\n");
  EXPECT_LUMEN_ERROR(RunLumen({ "info", (scratch / "data.xyz").string() }), 1, "data.xyz");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "convert", (scratch / "small.nrrd").string(), (out / "v.xyz").string() }), 1,
    "v.xyz");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "convert", (scratch / "small.nrrd").string(), (out / "v.vtp").string() }), 1,
    "lumen surface");
  // A stack without --spacing is a usage error.
  std::filesystem::create_directories(scratch / "stack");
  WriteBytes(scratch / "stack" / "s1.png", "\x89PNG");
  EXPECT_LUMEN_ERROR(RunLumen({ "info", (scratch / "stack").string() }), 2, "--spacing");
  EXPECT_FALSE(std::filesystem::exists(out)) << "something was written";
}

TEST(CliIO, ChestCTInfo)
{
  LUMEN_REQUIRE_SHARED_DATA("chest-ct-dicom");
  const auto r =
    RunLumen({ "info", "--json", (lumen::test::SharedDataDir() / "chest-ct-dicom").string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Out.find("512,\n    512,\n    141"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("-1024"), std::string::npos) << r.Out;
}
