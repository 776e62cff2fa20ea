// Spatial chunks of a mesh hold every triangle once, and drawn as chunks the mesh looks exactly
// as drawn whole.
#include "lumenChunkedActors.h"
#include "lumenOffscreenWindow.h"
#include "lumenRenderWindow.h"
#include "lumenTubeMesh.h"

#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkMassProperties.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

namespace
{
double Area(vtkPolyData* mesh)
{
  vtkNew<vtkMassProperties> mass;
  mass->SetInputData(mesh);
  mass->Update();
  return mass->GetSurfaceArea();
}

vtkSmartPointer<vtkImageData> Draw(const std::vector<vtkSmartPointer<vtkActor>>& actors)
{
  auto window = lumen::test::NewOffscreenWindow(200, 150);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  for (const auto& actor : actors)
  {
    renderer->AddActor(actor);
  }
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(0.0, 0.0, 0.0);
  camera->SetFocalPoint(0.0, 0.0, 10.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->SetViewAngle(110.0);
  camera->SetClippingRange(0.2, 1000.0);
  return lumen::rendering::CaptureWindow(window);
}
} // namespace

TEST(ChunkedActors, EveryTriangleOnceAndTheSamePicture)
{
  auto tube = lumen::test::MakeTube(
    lumen::test::StraightLine(Eigen::Vector3d(0, 0, -100), Eigen::Vector3d(0, 0, 300)), 0.0, 1.0,
    400, 64, 10.0);
  const auto chunks = lumen::rendering::SplitIntoChunks(tube, 5000);
  ASSERT_GT(chunks.size(), 5u);
  vtkIdType triangles = 0;
  double area = 0.0;
  for (const auto& chunk : chunks)
  {
    EXPECT_LE(chunk->GetNumberOfPolys(), 5000);
    triangles += chunk->GetNumberOfPolys();
    area += Area(chunk);
  }
  EXPECT_EQ(triangles, tube->GetNumberOfPolys());
  EXPECT_NEAR(area, Area(tube), 1e-9 * Area(tube));

  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(tube);
  vtkNew<vtkActor> whole;
  whole->SetMapper(mapper);
  whole->GetProperty()->SetColor(0.9, 0.5, 0.4);
  const auto pieces = lumen::rendering::ChunkActor(whole, 5000);
  ASSERT_EQ(pieces.size(), chunks.size());
  EXPECT_EQ(pieces.front()->GetProperty(), whole->GetProperty());
  auto a = Draw({ whole });
  auto b = Draw(pieces);
  const auto* pa = static_cast<unsigned char*>(a->GetScalarPointer());
  const auto* pb = static_cast<unsigned char*>(b->GetScalarPointer());
  const vtkIdType n = a->GetNumberOfPoints() * a->GetNumberOfScalarComponents();
  vtkIdType different = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    different += pa[i] != pb[i];
  }
  EXPECT_EQ(different, 0);
  // A small mesh stays one actor.
  EXPECT_EQ(lumen::rendering::ChunkActor(whole, 1000000).size(), 1u);
}
