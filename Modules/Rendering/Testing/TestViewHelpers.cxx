// What the viewer calls beside the views: the unfolded image shown flat and picked back texel by
// texel, unseen wall tinted on it, the external surface coloured by coverage, the view from
// inside at any pose, a camera turned back into a pose, and the inside-the-lumen test.
#include "lumenCollision.h"
#include "lumenCoverageTestMeshes.h"
#include "lumenError.h"
#include "lumenOffscreenWindow.h"
#include "lumenScene.h"
#include "lumenSceneExport.h"
#include "lumenUnfoldedDisplay.h"
#include "lumenWalkThrough.h"

#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkReverseSense.h>
#include <vtkUnsignedCharArray.h>

#include <gtest/gtest.h>

using namespace lumen;

namespace
{
constexpr double Length = 100.0;
constexpr double Radius = 10.0;

struct Tube
{
  vtkSmartPointer<vtkPolyData> Mesh = test::MakeTube(Length, Radius, 101, 64);
  vtkSmartPointer<vtkPolyData> Path = test::MakeAxisPath(5.0, 95.0, 1.0);
};
} // namespace

TEST(ViewHelpers, UnfoldedTexelsArePickedWhereTheyAreDrawn)
{
  Tube tube;
  const rendering::UnfoldedView view = rendering::ComputeUnfoldedView(tube.Mesh, tube.Path);
  auto window = test::NewOffscreenWindow(720, 400);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  rendering::ShowUnfoldedImage(view.Image, renderer);
  window->Render();
  // Every texel's centre, projected to the display, picks that texel back.
  double origin[3], spacing[3];
  view.Image->GetOrigin(origin);
  view.Image->GetSpacing(spacing);
  int checked = 0;
  for (int row = 0; row < view.Rows; row += 7)
  {
    for (int column = 0; column < view.Columns; column += 13)
    {
      renderer->SetWorldPoint(
        origin[0] + column * spacing[0], origin[1] + row * spacing[1], 0.0, 1.0);
      renderer->WorldToDisplay();
      double d[3];
      renderer->GetDisplayPoint(d);
      int c = -1, r = -1;
      ASSERT_TRUE(rendering::PickTexel(view, renderer, static_cast<int>(std::lround(d[0])),
        static_cast<int>(std::lround(d[1])), c, r));
      EXPECT_NEAR(c, column, 1) << row << ", " << column;
      EXPECT_NEAR(r, row, 1) << row << ", " << column;
      ++checked;
    }
  }
  EXPECT_GT(checked, 300);
  // The whole image is in the viewport: its corners project inside.
  for (double corner : { 0.0, 1.0 })
  {
    renderer->SetWorldPoint(origin[0] + corner * (view.Columns - 1) * spacing[0],
      origin[1] + corner * (view.Rows - 1) * spacing[1], 0.0, 1.0);
    renderer->WorldToDisplay();
    double d[3];
    renderer->GetDisplayPoint(d);
    EXPECT_GE(d[0], 0.0);
    EXPECT_LE(d[0], 720.0);
    EXPECT_GE(d[1], 0.0);
    EXPECT_LE(d[1], 400.0);
  }
  int c = 0, r = 0;
  EXPECT_FALSE(rendering::PickTexel(view, renderer, 0, 0, c, r)) << "a corner outside the image";
}

TEST(ViewHelpers, UnseenWallIsTintedAndSeenWallKeepsItsColour)
{
  Tube tube;
  const rendering::UnfoldedView view = rendering::ComputeUnfoldedView(tube.Mesh, tube.Path);
  std::vector<unsigned char> seen(static_cast<size_t>(tube.Mesh->GetNumberOfCells()), 0);
  // Cells of the first half of the tube are seen.
  for (vtkIdType i = 0; i < tube.Mesh->GetNumberOfCells(); ++i)
  {
    double bounds[6];
    tube.Mesh->GetCellBounds(i, bounds);
    seen[static_cast<size_t>(i)] = bounds[1] <= 50.0;
  }
  vtkSmartPointer<vtkImageData> tinted = rendering::TintUnseen(view, seen);
  vtkDataArray* cells = view.Image->GetPointData()->GetArray("CellId");
  vtkDataArray* before = view.Image->GetPointData()->GetScalars();
  vtkDataArray* after = tinted->GetPointData()->GetScalars();
  int unseen = 0, kept = 0;
  for (vtkIdType i = 0; i < after->GetNumberOfTuples(); ++i)
  {
    const auto cell = static_cast<size_t>(cells->GetComponent(i, 0));
    if (seen[cell])
    {
      EXPECT_EQ(after->GetComponent(i, 0), before->GetComponent(i, 0));
      EXPECT_EQ(after->GetComponent(i, 1), before->GetComponent(i, 1));
      ++kept;
    }
    else
    {
      EXPECT_GE(after->GetComponent(i, 0), 127.0);
      EXPECT_NEAR(after->GetComponent(i, 1), std::floor(0.5 * before->GetComponent(i, 1)), 1.0);
      ++unseen;
    }
  }
  EXPECT_GT(kept, 1000);
  EXPECT_GT(unseen, 1000);
  EXPECT_THROW(rendering::TintUnseen(view, std::vector<unsigned char>(10, 1)), Error);
}

TEST(ViewHelpers, ExternalSurfaceIsColouredByCoverage)
{
  Tube tube;
  rendering::SceneData data;
  data.Surface = tube.Mesh;
  rendering::Scene scene(data);
  vtkNew<vtkRenderer> renderer;
  scene.Show(rendering::View::External, renderer);
  auto* actor = vtkActor::SafeDownCast(renderer->GetActors()->GetItemAsObject(0));
  ASSERT_TRUE(actor);
  auto* mapper = vtkPolyDataMapper::SafeDownCast(actor->GetMapper());
  EXPECT_FALSE(mapper->GetScalarVisibility());
  std::vector<unsigned char> seen(static_cast<size_t>(tube.Mesh->GetNumberOfCells()), 0);
  seen[0] = 1;
  scene.ShowSeen(&seen);
  EXPECT_TRUE(mapper->GetScalarVisibility());
  vtkDataArray* colours = mapper->GetInput()->GetCellData()->GetScalars();
  ASSERT_TRUE(colours);
  EXPECT_EQ(colours->GetComponent(0, 0), 217.0); // seen: the mucosa's pink
  EXPECT_EQ(colours->GetComponent(1, 2), 230.0); // unseen: blue
  scene.ShowSeen(nullptr);
  EXPECT_FALSE(mapper->GetScalarVisibility());
  std::vector<unsigned char> wrong(3, 1);
  EXPECT_THROW(scene.ShowSeen(&wrong), Error);
}

TEST(ViewHelpers, InsideViewAtAnyPoseAndPoseFromCamera)
{
  Tube tube;
  rendering::SceneData data;
  data.Surface = tube.Mesh;
  rendering::Scene scene(data); // no path: the fly-through still works from a pose
  rendering::CameraPose pose;
  pose.Position = Eigen::Vector3d(30.0, 2.0, -1.0);
  pose.Orientation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
    Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX());
  vtkNew<vtkRenderer> renderer;
  scene.ShowInside(renderer, pose);
  EXPECT_GT(renderer->GetActors()->GetNumberOfItems(), 0);
  const rendering::CameraPose back = rendering::PoseFromCamera(renderer->GetActiveCamera());
  EXPECT_LT((back.Position - pose.Position).norm(), 1e-9);
  EXPECT_LT((back.Direction() - pose.Direction()).norm(), 1e-9);
  EXPECT_LT((back.Up() - pose.Up()).norm(), 1e-9);
  EXPECT_NEAR(renderer->GetActiveCamera()->GetViewAngle(), 110.0, 1e-9);

  vtkSmartPointer<vtkImageData> image = rendering::RenderInside(scene, pose, 160, 120);
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(dims[0], 160);
  EXPECT_EQ(dims[1], 120);
  double range[2];
  image->GetPointData()->GetScalars()->GetRange(range, 0);
  EXPECT_GT(range[1], 20.0) << "the lit wall shows";
}

TEST(ViewHelpers, InsideTheLumenIsTheInnerSideOfTheWall)
{
  Tube tube;
  // The test tube winds inward; the same tube reversed winds outward, as Lumen's surfaces do.
  vtkNew<vtkReverseSense> reverse;
  reverse->SetInputData(tube.Mesh);
  reverse->ReverseCellsOn();
  reverse->Update();
  for (vtkPolyData* mesh : { tube.Mesh.Get(), reverse->GetOutput() })
  {
    rendering::WallCollision collision(mesh);
    EXPECT_TRUE(collision.IsInside(Eigen::Vector3d(50.0, 0.0, 0.0)));
    EXPECT_TRUE(collision.IsInside(Eigen::Vector3d(50.0, 9.0, 0.0)));
    EXPECT_FALSE(collision.IsInside(Eigen::Vector3d(50.0, 9.0, 0.0), 2.0)) << "closer than 2 mm";
    EXPECT_FALSE(collision.IsInside(Eigen::Vector3d(50.0, 11.0, 0.0)));
    EXPECT_FALSE(collision.IsInside(Eigen::Vector3d(50.0, 0.0, 30.0)));
  }
}
