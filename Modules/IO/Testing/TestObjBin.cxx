// The report's ObjBIN dump: exact layout, byte-exact round trip, and refusal of damaged files
// before anything is allocated for their counts.
#include "lumenError.h"
#include "lumenMeshIO.h"
#include "lumenObjBin.h"
#include "lumenTestSupport.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <chrono>
#include <cstring>
#include <fstream>

using lumen::test::PutF32;
using lumen::test::PutU32;
using lumen::test::ReadFileText;
using lumen::test::ScratchFolder;
using lumen::test::WriteBytes;

namespace
{
/// A tetrahedron in ObjBIN bytes, laid out by hand from the report's description.
std::string TetrahedronBytes()
{
  const float points[4][3] = { { 0.1f, 0.2f, 0.3f }, { 10.5f, -2.25f, 3.0f },
    { -4.0f, 7.125f, 1.0e-3f }, { 2.0f, 2.0f, 9.75f } };
  const std::uint32_t triangles[4][3] = { { 0, 1, 2 }, { 0, 3, 1 }, { 1, 3, 2 }, { 2, 3, 0 } };
  const float uv[4][2] = { { 0.0f, 0.0f }, { 1.0f, 0.0f }, { 0.5f, 1.0f }, { 0.25f, 0.75f } };
  std::string bytes;
  PutU32(bytes, 4);
  PutU32(bytes, 4);
  for (const auto& p : points)
  {
    for (float c : p)
    {
      PutF32(bytes, c);
    }
  }
  for (const auto& t : triangles)
  {
    for (std::uint32_t c : t)
    {
      PutU32(bytes, c);
    }
  }
  for (const auto& t : uv)
  {
    for (float c : t)
    {
      PutF32(bytes, c);
    }
  }
  return bytes;
}
} // namespace

TEST(ObjBin, ReadsTheReportLayout)
{
  ScratchFolder scratch;
  const auto path = scratch / "tetra.objbin";
  WriteBytes(path, TetrahedronBytes());
  auto mesh = lumen::io::ReadMesh(path);
  ASSERT_EQ(mesh->GetNumberOfPoints(), 4);
  ASSERT_EQ(mesh->GetNumberOfPolys(), 4);
  double p[3];
  mesh->GetPoint(1, p);
  EXPECT_FLOAT_EQ(p[0], 10.5f);
  EXPECT_FLOAT_EQ(p[1], -2.25f);
  EXPECT_FLOAT_EQ(p[2], 3.0f);
  vtkNew<vtkIdList> cell;
  mesh->GetPolys()->GetCellAtId(2, cell);
  ASSERT_EQ(cell->GetNumberOfIds(), 3);
  EXPECT_EQ(cell->GetId(0), 1);
  EXPECT_EQ(cell->GetId(1), 3);
  EXPECT_EQ(cell->GetId(2), 2);
  vtkDataArray* tcoords = mesh->GetPointData()->GetTCoords();
  ASSERT_NE(tcoords, nullptr);
  EXPECT_FLOAT_EQ(tcoords->GetComponent(3, 0), 0.25f);
  EXPECT_FLOAT_EQ(tcoords->GetComponent(3, 1), 0.75f);
}

TEST(ObjBin, WritingWhatWasReadGivesTheSameBytes)
{
  ScratchFolder scratch;
  const std::string original = TetrahedronBytes();
  WriteBytes(scratch / "in.objbin", original);
  auto mesh = lumen::io::ReadMesh(scratch / "in.objbin");
  lumen::io::WriteMesh(mesh, scratch / "out.objbin");
  const std::string written = ReadFileText(scratch / "out.objbin");
  ASSERT_EQ(written.size(), original.size());
  EXPECT_TRUE(written == original) << "bytes differ";
  // A second generation too, and through the .bin spelling.
  lumen::io::WriteMesh(lumen::io::ReadMesh(scratch / "out.objbin"), scratch / "again.bin");
  EXPECT_TRUE(ReadFileText(scratch / "again.bin") == original);
}

TEST(ObjBin, MeshWithoutTextureCoordinatesGetsZeros)
{
  ScratchFolder scratch;
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(0, 0, 0);
  points->InsertNextPoint(1, 0, 0);
  points->InsertNextPoint(1, 1, 0);
  points->InsertNextPoint(0, 1, 0);
  vtkNew<vtkCellArray> polys;
  const vtkIdType quad[4] = { 0, 1, 2, 3 };
  polys->InsertNextCell(4, quad);
  vtkNew<vtkPolyData> mesh;
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  lumen::io::WriteMesh(mesh, scratch / "quad.objbin");
  const std::string bytes = ReadFileText(scratch / "quad.objbin");
  // The quad is triangulated: 4 points, 2 triangles.
  ASSERT_EQ(bytes.size(), lumen::io::ObjBinExpectedSize(4, 2));
  const auto data = lumen::io::ParseObjBin(
    reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), "quad");
  EXPECT_EQ(data.Triangles.size(), 6u);
  ASSERT_EQ(data.TCoords.size(), 8u);
  for (float t : data.TCoords)
  {
    EXPECT_EQ(t, 0.0f);
  }
}

TEST(ObjBin, TruncatedFileIsRefused)
{
  ScratchFolder scratch;
  const std::string bytes = TetrahedronBytes();
  for (size_t keep : { size_t(0), size_t(5), size_t(8), bytes.size() / 2, bytes.size() - 1 })
  {
    const auto path = scratch / ("cut" + std::to_string(keep) + ".objbin");
    WriteBytes(path, bytes.substr(0, keep));
    try
    {
      lumen::io::ReadMesh(path);
      ADD_FAILURE() << "a file cut to " << keep << " bytes was read";
    }
    catch (const lumen::Error& e)
    {
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos);
    }
  }
}

TEST(ObjBin, AbsurdCountIsRefusedBeforeAllocating)
{
  ScratchFolder scratch;
  std::string bytes;
  PutU32(bytes, 0x80000000u); // numVert = 2^31
  PutU32(bytes, 1);
  bytes += std::string(64, '\0');
  const auto path = scratch / "huge.objbin";
  WriteBytes(path, bytes);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(lumen::io::ReadMesh(path), lumen::Error);
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Allocating and filling 2^31 points would take far longer (and 40 GB).
  EXPECT_LT(seconds, 0.5);
  // The buffer parser applies the same check.
  EXPECT_THROW(lumen::io::ParseObjBin(
                 reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), "huge"),
    lumen::Error);
}

TEST(ObjBin, IndexOutOfRangeIsAnError)
{
  ScratchFolder scratch;
  std::string bytes = TetrahedronBytes();
  // Triangle 1's second corner (offset 8 + 48 + 12 + 4) -> point 4 of 4.
  bytes[8 + 48 + 12 + 4] = 4;
  WriteBytes(scratch / "bad.objbin", bytes);
  try
  {
    lumen::io::ReadMesh(scratch / "bad.objbin");
    ADD_FAILURE() << "an out-of-range index was accepted";
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("point 4"), std::string::npos) << e.what();
  }
}

TEST(ObjBin, LinesOnlyMeshCannotBeWritten)
{
  ScratchFolder scratch;
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(0, 0, 0);
  points->InsertNextPoint(1, 0, 0);
  vtkNew<vtkCellArray> lines;
  const vtkIdType line[2] = { 0, 1 };
  lines->InsertNextCell(2, line);
  vtkNew<vtkPolyData> mesh;
  mesh->SetPoints(points);
  mesh->SetLines(lines);
  EXPECT_THROW(lumen::io::WriteMesh(mesh, scratch / "line.objbin"), lumen::Error);
  EXPECT_EQ(lumen::test::CountFiles(scratch.path()), 0u);
}
