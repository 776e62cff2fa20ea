// Mesh formats: write + read round trips, 3DS import from a file built chunk by chunk, and one
// clear lumen::Error (no VTK text on stderr) for garbage, truncated and unknown files.
#include "lumenError.h"
#include "lumenMeshIO.h"
#include "lumenTestMeshes.h"
#include "lumenTestSupport.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFeatureEdges.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>
#include <vtkSphereSource.h>
#include <vtkTextureMapToSphere.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include <cmath>
#include <cstring>
#include <fstream>

using lumen::test::ScratchFolder;

namespace
{
vtkSmartPointer<vtkPolyData> TestSphere()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(12);
  sphere->SetPhiResolution(9);
  sphere->SetRadius(12.5);
  sphere->SetCenter(-30.0, 14.0, 102.5);
  vtkNew<vtkTextureMapToSphere> map;
  map->SetInputConnection(sphere->GetOutputPort());
  map->PreventSeamOff();
  map->Update();
  vtkSmartPointer<vtkPolyData> mesh = vtkPolyData::SafeDownCast(map->GetOutput());
  return mesh;
}

/// Largest distance from a point of `b` to the nearest point of `a` (small meshes only).
double HausdorffOneSided(vtkPolyData* a, vtkPolyData* b)
{
  double worst = 0.0;
  for (vtkIdType i = 0; i < b->GetNumberOfPoints(); ++i)
  {
    double p[3];
    b->GetPoint(i, p);
    double best = 1e300;
    for (vtkIdType j = 0; j < a->GetNumberOfPoints(); ++j)
    {
      double q[3];
      a->GetPoint(j, q);
      const double d = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
        (p[2] - q[2]) * (p[2] - q[2]);
      best = std::min(best, d);
    }
    worst = std::max(worst, std::sqrt(best));
  }
  return worst;
}

void WriteBytes(const std::filesystem::path& path, const std::string& bytes)
{
  std::ofstream stream(path, std::ios::binary);
  stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// A closed tube along z (radius 8, length 60, 24 sides, 31 rings) with a fan cap at each end,
/// every third triangle wound the wrong way round, as a careless exporter writes it (the first
/// triangle faces out).
vtkSmartPointer<vtkPolyData> ClosedTubeMixedWinding()
{
  const int sides = 24, rings = 31;
  std::vector<double> xyz;
  for (int i = 0; i < rings; ++i)
  {
    for (int k = 0; k < sides; ++k)
    {
      const double a = 2.0 * M_PI * k / sides;
      xyz.insert(xyz.end(), { 8.0 * std::cos(a), 8.0 * std::sin(a), 60.0 * i / (rings - 1) });
    }
  }
  xyz.insert(xyz.end(), { 0.0, 0.0, 0.0, 0.0, 0.0, 60.0 });
  std::vector<vtkIdType> tri;
  auto add = [&tri](vtkIdType a, vtkIdType b, vtkIdType c)
  {
    if ((tri.size() / 3) % 3 == 2)
    {
      std::swap(b, c);
    }
    tri.insert(tri.end(), { a, b, c });
  };
  for (int i = 0; i + 1 < rings; ++i)
  {
    for (int k = 0; k < sides; ++k)
    {
      const vtkIdType a = i * sides + k, b = i * sides + (k + 1) % sides;
      add(a, b, b + sides);
      add(a, b + sides, a + sides);
    }
  }
  const vtkIdType bottom = rings * sides, top = bottom + 1;
  for (int k = 0; k < sides; ++k)
  {
    add(bottom, (k + 1) % sides, k);
    add(top, (rings - 1) * sides + k, (rings - 1) * sides + (k + 1) % sides);
  }
  return lumen::test::MakePolyData(xyz, tri);
}

vtkIdType BoundaryEdges(vtkPolyData* mesh)
{
  vtkNew<vtkFeatureEdges> edges;
  edges->SetInputData(mesh);
  edges->BoundaryEdgesOn();
  edges->FeatureEdgesOff();
  edges->ManifoldEdgesOff();
  edges->NonManifoldEdgesOff();
  edges->Update();
  return edges->GetOutput()->GetNumberOfLines();
}

class MeshRoundTrip : public ::testing::TestWithParam<const char*>
{
};
} // namespace

TEST_P(MeshRoundTrip, KeepsPointsTrianglesAndCoordinates)
{
  ScratchFolder scratch;
  auto mesh = TestSphere();
  const auto path = scratch / (std::string("sphere") + GetParam());
  lumen::io::WriteMesh(mesh, path);
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(lumen::test::CountFiles(scratch.path()), 1u) << "staging left behind";
  auto back = lumen::io::ReadMesh(path);
  EXPECT_EQ(back->GetNumberOfPolys(), mesh->GetNumberOfPolys());
  EXPECT_EQ(back->GetPolys()->IsHomogeneous(), 3);
  const std::string ext = GetParam();
  if (ext != ".stl" && ext != ".obj")
  {
    // STL stores no shared points and OBJ may split them by texture coordinate.
    EXPECT_EQ(back->GetNumberOfPoints(), mesh->GetNumberOfPoints());
  }
  EXPECT_LT(HausdorffOneSided(mesh, back), 1e-4);
  EXPECT_LT(HausdorffOneSided(back, mesh), 1e-4);
  if (ext == ".vtp" || ext == ".vtk" || ext == ".obj" || ext == ".ply" || ext == ".objbin")
  {
    EXPECT_NE(back->GetPointData()->GetTCoords(), nullptr) << "texture coordinates lost";
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshRoundTrip,
  ::testing::Values(".vtp", ".vtk", ".stl", ".obj", ".ply", ".objbin"),
  [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param + 1); });

class MeshDamaged : public ::testing::TestWithParam<const char*>
{
};

TEST_P(MeshDamaged, GarbageAndTruncatedFilesGiveOneClearError)
{
  ScratchFolder scratch;
  const std::string ext = GetParam();
  std::string garbage = "This is not a mesh at all, just some text.\n";
  for (int i = 0; i < 64; ++i)
  {
    garbage += static_cast<char>((i * 37 + 11) & 0xff);
  }
  WriteBytes(scratch / ("garbage" + ext), garbage);

  auto mesh = TestSphere();
  const auto good = scratch / ("good" + ext);
  lumen::io::WriteMesh(mesh, good);
  const std::string bytes = lumen::test::ReadFileText(good);
  WriteBytes(scratch / ("truncated" + ext), bytes.substr(0, bytes.size() / 3));
  WriteBytes(scratch / ("empty" + ext), "");

  for (const char* name : { "garbage", "truncated", "empty" })
  {
    const auto path = scratch / (name + ext);
    ::testing::internal::CaptureStderr();
    try
    {
      auto result = lumen::io::ReadMesh(path);
      ADD_FAILURE() << path << " was read: " << result->GetNumberOfPoints() << " points";
    }
    catch (const lumen::Error& e)
    {
      EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos)
        << e.what();
    }
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(err, "") << "VTK text leaked for " << path;
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshDamaged,
  ::testing::Values(".vtp", ".vtk", ".stl", ".ply", ".objbin"),
  [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param + 1); });

TEST(MeshIO, GarbageObjIsRefused)
{
  // A truncated OBJ is just a shorter OBJ (the format has no length), so only garbage and an
  // empty file are checked here.
  ScratchFolder scratch;
  WriteBytes(scratch / "garbage.obj", "hello world\nthis is no mesh\n\x01\x02\x03");
  WriteBytes(scratch / "empty.obj", "");
  for (const char* name : { "garbage.obj", "empty.obj" })
  {
    ::testing::internal::CaptureStderr();
    EXPECT_THROW(lumen::io::ReadMesh(scratch / name), lumen::Error) << name;
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  }
}

TEST(MeshIO, MissingFileAndUnknownExtension)
{
  ScratchFolder scratch;
  try
  {
    lumen::io::ReadMesh(scratch / "nothing.vtp");
    ADD_FAILURE();
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  WriteBytes(scratch / "mesh.xyz", "1 2 3\n");
  EXPECT_THROW(lumen::io::ReadMesh(scratch / "mesh.xyz"), lumen::Error);
  EXPECT_THROW(lumen::io::WriteMesh(TestSphere(), scratch / "out.xyz"), lumen::Error);
  EXPECT_THROW(lumen::io::WriteMesh(TestSphere(), scratch / "out.3ds"), lumen::Error);
  EXPECT_EQ(lumen::test::CountFiles(scratch.path()), 1u);
  EXPECT_TRUE(lumen::io::IsMeshPath("a/b.STL"));
  EXPECT_FALSE(lumen::io::IsMeshPath("a/b.nrrd"));
}

namespace
{
struct Chunk
{
  std::uint16_t Id;
  std::string Body;
};

void PutU16(std::string& out, std::uint16_t v)
{
  out.push_back(static_cast<char>(v & 0xff));
  out.push_back(static_cast<char>(v >> 8));
}

void PutU32(std::string& out, std::uint32_t v)
{
  for (int i = 0; i < 4; ++i)
  {
    out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
}

void PutF32(std::string& out, float f)
{
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  PutU32(out, v);
}

/// A 3DS chunk: id, length (header included), body.
std::string MakeChunk(std::uint16_t id, const std::string& body)
{
  std::string out;
  PutU16(out, id);
  PutU32(out, static_cast<std::uint32_t>(body.size() + 6));
  return out + body;
}

/// A 3DS file with one object: a unit square (2 triangles) shifted to x = 5 and a triangle.
std::string Make3DS()
{
  auto object = [](const std::string& name, const std::vector<std::array<float, 3>>& points,
                  const std::vector<std::array<std::uint16_t, 3>>& faces)
  {
    std::string vertices;
    PutU16(vertices, static_cast<std::uint16_t>(points.size()));
    for (const auto& p : points)
    {
      for (float c : p)
      {
        PutF32(vertices, c);
      }
    }
    std::string faceList;
    PutU16(faceList, static_cast<std::uint16_t>(faces.size()));
    for (const auto& f : faces)
    {
      for (std::uint16_t c : f)
      {
        PutU16(faceList, c);
      }
      PutU16(faceList, 7); // edge flags
    }
    const std::string mesh = MakeChunk(0x4110, vertices) + MakeChunk(0x4120, faceList);
    return MakeChunk(0x4000, name + std::string(1, '\0') + MakeChunk(0x4100, mesh));
  };
  std::string version;
  PutU32(version, 3);
  const std::string editor = MakeChunk(0x3D3D,
    object("square", { { 5, 0, 0 }, { 6, 0, 0 }, { 6, 1, 0 }, { 5, 1, 0 } },
      { { 0, 1, 2 }, { 0, 2, 3 } }) +
      object("tri", { { 0, 0, 2 }, { 1, 0, 2 }, { 0, 1, 2 } }, { { 0, 1, 2 } }));
  return MakeChunk(0x4D4D, MakeChunk(0x0002, version) + editor);
}
} // namespace

TEST(MeshIO, Imports3DS)
{
  ScratchFolder scratch;
  WriteBytes(scratch / "scene.3ds", Make3DS());
  ::testing::internal::CaptureStderr();
  auto mesh = lumen::io::ReadMesh(scratch / "scene.3ds");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(mesh->GetNumberOfPolys(), 3);
  EXPECT_EQ(mesh->GetNumberOfPoints(), 7);
  double bounds[6];
  mesh->GetBounds(bounds);
  EXPECT_NEAR(bounds[0], 0.0, 1e-6);
  EXPECT_NEAR(bounds[1], 6.0, 1e-6);
  EXPECT_NEAR(bounds[3], 1.0, 1e-6);
  EXPECT_NEAR(bounds[4], 0.0, 1e-6);
  EXPECT_NEAR(bounds[5], 2.0, 1e-6);
}

TEST(MeshIO, Garbage3DSIsRefused)
{
  ScratchFolder scratch;
  WriteBytes(scratch / "garbage.3ds", "not a 3ds file, just text that goes on and on\n");
  const std::string good = Make3DS();
  WriteBytes(scratch / "truncated.3ds", good.substr(0, good.size() / 2));
  for (const char* name : { "garbage.3ds", "truncated.3ds" })
  {
    ::testing::internal::CaptureStderr();
    EXPECT_THROW(lumen::io::ReadMesh(scratch / name), lumen::Error) << name;
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << name;
  }
}

namespace
{
/// A one-object 3DS file with a vertex chunk, a face chunk (optionally followed by a material
/// group) and the chunk lengths as given (0: the true length).
std::string Custom3DS(std::uint32_t rootLength, std::uint32_t objectLength,
  std::uint16_t vertexCount, std::uint16_t lastIndex, const std::string& name,
  const std::string& faceTail = "")
{
  std::string vertices;
  PutU16(vertices, vertexCount);
  for (float c : { 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f })
  {
    PutF32(vertices, c);
  }
  std::string faces;
  PutU16(faces, 1);
  for (std::uint16_t c : { std::uint16_t(0), std::uint16_t(1), lastIndex, std::uint16_t(7) })
  {
    PutU16(faces, c);
  }
  const std::string mesh = MakeChunk(0x4110, vertices) + MakeChunk(0x4120, faces + faceTail);
  std::string object = MakeChunk(0x4000, name + std::string(1, '\0') + MakeChunk(0x4100, mesh));
  if (objectLength != 0)
  {
    object.replace(2, 4, std::string(reinterpret_cast<const char*>(&objectLength), 4));
  }
  std::string file = MakeChunk(0x4D4D, MakeChunk(0x3D3D, object));
  if (rootLength != 0)
  {
    file.replace(2, 4, std::string(reinterpret_cast<const char*>(&rootLength), 4));
  }
  return file;
}
} // namespace

// vtk3DSImporter trusts the file: these crashed (face index, unterminated name, material
// group), hung (root length 0xFFFFFFFF) or loaded bytes of other chunks (or of nothing) as
// vertices and material groups.
TEST(MeshIO, ThreeDSWithBogusLengthsCountsOrIndicesIsRefused)
{
  ScratchFolder scratch;
  std::string group = "mat";
  group.push_back('\0');
  PutU16(group, 1);
  PutU16(group, 5);
  std::string firstFace = "mat";
  firstFace.push_back('\0');
  PutU16(firstFace, 1);
  PutU16(firstFace, 0);
  std::string vertices;
  PutU16(vertices, 3);
  for (float c : { 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f })
  {
    PutF32(vertices, c);
  }
  std::string faces;
  PutU16(faces, 1);
  for (std::uint16_t c : { 0, 1, 2, 7 })
  {
    PutU16(faces, c);
  }
  const std::string twoVertexLists = MakeChunk(0x4D4D,
    MakeChunk(0x3D3D,
      MakeChunk(0x4000,
        std::string("tri") + '\0' +
          MakeChunk(0x4100,
            MakeChunk(0x4110, vertices) + MakeChunk(0x4110, vertices) +
              MakeChunk(0x4120, faces)))));
  const struct
  {
    const char* File;
    std::string Bytes;
    const char* Expected;
  } cases[] = {
    { "root-length.3ds", Custom3DS(0xFFFFFFFFu, 0, 3, 2, "tri"), "0x4D4D at byte 0 claims" },
    { "zero-length.3ds", Custom3DS(0, 0, 3, 2, "tri").replace(8, 4, std::string(4, '\0')),
      "0x3D3D at byte 6 claims 0 bytes" },
    { "object-length.3ds", Custom3DS(0, 0x7FFFFFF0u, 3, 2, "tri"), "0x4000 at byte 12 claims" },
    { "vertex-count.3ds", Custom3DS(0, 0, 60000, 2, "tri"), "announces 60000 vertices" },
    { "face-index.3ds", Custom3DS(0, 0, 3, 999, "tri"), "uses vertex 999" },
    { "long-name.3ds", Custom3DS(0, 0, 3, 2, std::string(100, 'n')), "no terminating zero" },
    { "material-face.3ds", Custom3DS(0, 0, 3, 2, "tri", MakeChunk(0x4130, group)), "names face 5" },
    // A second vertex list: the importer dropped the first without freeing it.
    { "two-vertex-lists.3ds", twoVertexLists, "has a second vertex list" },
    // Four stray bytes end the face list: the importer reads them as a material group chunk
    // whose length and body lie past the end of the file.
    { "stray-tail.3ds", Custom3DS(0, 0, 3, 2, "tri", std::string("\x30\x41\x03\x00", 4)),
      "are read as a chunk whose header runs past it" },
  };
  for (const auto& c : cases)
  {
    WriteBytes(scratch / c.File, c.Bytes);
    ::testing::internal::CaptureStderr();
    try
    {
      lumen::io::ReadMesh(scratch / c.File);
      ADD_FAILURE() << c.File << " was read";
    }
    catch (const lumen::Error& e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.File), std::string::npos) << what;
      EXPECT_NE(what.find(c.Expected), std::string::npos) << what;
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << c.File;
  }
  // The same file with honest lengths reads.
  WriteBytes(scratch / "good.3ds", Custom3DS(0, 0, 3, 2, "tri"));
  EXPECT_EQ(lumen::io::ReadMesh(scratch / "good.3ds")->GetNumberOfPolys(), 1);
}

TEST(MeshIO, StlCornersAreMergedIntoAClosedSurfaceWithConsistentNormals)
{
  ScratchFolder scratch;
  auto tube = ClosedTubeMixedWinding();
  ASSERT_EQ(BoundaryEdges(tube), 0);
  const auto path = scratch / "tube.stl";
  lumen::io::WriteMesh(tube, path);
  // As stored: three corners of its own per triangle, so every edge bounds a hole.
  vtkNew<vtkSTLReader> raw;
  raw->SetFileName(path.string().c_str());
  raw->MergingOff();
  raw->Update();
  ASSERT_EQ(raw->GetOutput()->GetNumberOfPoints(), 3 * tube->GetNumberOfPolys());
  EXPECT_EQ(BoundaryEdges(raw->GetOutput()), 3 * tube->GetNumberOfPolys());

  auto mesh = lumen::io::ReadMesh(path);
  EXPECT_EQ(mesh->GetNumberOfPoints(), tube->GetNumberOfPoints());
  EXPECT_EQ(mesh->GetNumberOfPolys(), tube->GetNumberOfPolys());
  EXPECT_EQ(BoundaryEdges(mesh), 0);
  vtkDataArray* normals = mesh->GetPointData()->GetNormals();
  ASSERT_NE(normals, nullptr);
  int inward = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double p[3], n[3];
    mesh->GetPoint(i, p);
    normals->GetTuple(i, n);
    // Outward: away from the axis on the side, along -z / +z at the caps' centres.
    const bool centre = std::hypot(p[0], p[1]) < 1e-6;
    const double out = centre ? (p[2] < 30.0 ? -n[2] : n[2]) : p[0] * n[0] + p[1] * n[1];
    inward += out > 0.0 ? 0 : 1;
  }
  EXPECT_EQ(inward, 0) << "normals not consistent and outward";
}

TEST(MeshIO, TriangleSoupInOtherFormatsIsMergedButSharedPointsAreKept)
{
  ScratchFolder scratch;
  auto tube = ClosedTubeMixedWinding();
  // The same tube as a soup: each triangle with corners of its own.
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> polys;
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  for (tube->GetPolys()->InitTraversal(); tube->GetPolys()->GetNextCell(n, ids);)
  {
    vtkIdType corners[3];
    for (int c = 0; c < 3; ++c)
    {
      corners[c] = points->InsertNextPoint(tube->GetPoint(ids[c]));
    }
    polys->InsertNextCell(3, corners);
  }
  vtkNew<vtkPolyData> soup;
  soup->SetPoints(points);
  soup->SetPolys(polys);
  for (const char* ext : { ".vtk", ".ply", ".obj" })
  {
    const auto path = scratch / (std::string("soup") + ext);
    lumen::io::WriteMesh(soup, path);
    auto mesh = lumen::io::ReadMesh(path);
    EXPECT_EQ(mesh->GetNumberOfPoints(), tube->GetNumberOfPoints()) << ext;
    EXPECT_EQ(BoundaryEdges(mesh), 0) << ext;
  }
  // A mesh that shares its points is read as it is (no merging, the winding as written).
  lumen::io::WriteMesh(tube, scratch / "shared.vtp");
  auto shared = lumen::io::ReadMesh(scratch / "shared.vtp");
  EXPECT_EQ(shared->GetNumberOfPoints(), tube->GetNumberOfPoints());
  EXPECT_EQ(shared->GetPointData()->GetNormals(), nullptr);
}

TEST(MeshIO, AortaSurfaceAsStlIsClosedLikeItsVtp)
{
  LUMEN_REQUIRE_SHARED_DATA("vmtk-aorta/aorta-surface.vtp");
  ScratchFolder scratch;
  auto vtp = lumen::io::ReadMesh(lumen::test::SharedDataDir() / "vmtk-aorta/aorta-surface.vtp");
  ASSERT_EQ(BoundaryEdges(vtp), 0);
  lumen::io::WriteMesh(vtp, scratch / "aorta.stl");
  auto stl = lumen::io::ReadMesh(scratch / "aorta.stl");
  EXPECT_EQ(stl->GetNumberOfPoints(), vtp->GetNumberOfPoints());
  EXPECT_EQ(stl->GetNumberOfPolys(), vtp->GetNumberOfPolys());
  EXPECT_EQ(BoundaryEdges(stl), 0);
}
