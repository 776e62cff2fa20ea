// The report's 667,900-triangle lumen for the rendering benchmarks: a lapped-textured tube with
// its walk-through, shared by the offscreen views and the viewer's window; the helix path they
// and the rendering tests fly.
#ifndef lumenTubeScene_h
#define lumenTubeScene_h

#include "lumenMucosaTexture.h"
#include "lumenScene.h"
#include "lumenTubeMesh.h"
#include "vtkLumenBSplinePath.h"
#include "vtkLumenLappedTexture.h"

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

namespace lumen
{
namespace test
{

/// The walk-through along `helix` from parameter `from` to `to`: the B-spline path
/// (vtkLumenBSplinePath) fitted to `samples` points of the centreline, with its frames.
template <class Curve>
vtkSmartPointer<vtkPolyData> HelixPath(const Curve& helix, double from, double to, int samples)
{
  vtkNew<vtkPoints> centres;
  vtkNew<vtkCellArray> line;
  line->InsertNextCell(samples);
  for (int i = 0; i < samples; ++i)
  {
    const double t = from + (to - from) * i / (samples - 1);
    line->InsertCellPoint(centres->InsertNextPoint(helix(t).data()));
  }
  vtkNew<vtkPolyData> centroids;
  centroids->SetPoints(centres);
  centroids->SetLines(line);
  vtkNew<vtkLumenBSplinePath> path;
  path->SetInputData(centroids);
  path->Update();
  return path->GetOutput();
}

/// The report's 667,900 triangles as a lumen: a closed tube of radius 10 mm (50 vertices around,
/// 6,679 rings 0.1 mm apart, capped) around a helix of radius 40 mm and pitch 2 pi 30 mm, the
/// 4M-triangle benchmark tube's shape (lumenTubeMesh.h), about 2.1 turns long, so that the view
/// along it ends at a bend as in a colon. Lapped-textured like a run's surface, with the
/// walk-through path fitted to its centreline.
inline lumen::rendering::SceneData TubeSceneData()
{
  const auto helix = Helix(40.0, 30.0);
  const double turns = 13.36; // radians of the helix: 668 mm of centreline
  lumen::rendering::SceneData data;
  data.Surface = MakeTube(helix, 0.0, turns, 6679, 50, 10.0);
  vtkNew<vtkLumenLappedTexture> lapped;
  lapped->SetInputData(data.Surface);
  lapped->Update();
  data.Textured = lapped->GetOutput();
  data.Texture = lumen::texture::GenerateMucosaTexture({});
  data.Path = HelixPath(helix, 0.2, turns - 0.2, 400);
  return data;
}

} // namespace test
} // namespace lumen

#endif
