// PathComponent: a surface of one piece is used as it is; of several, the piece that holds the
// start (or the end, or the seed), or the largest with no ends, and a note that says which; a
// start and an end in different pieces are an error that names both.
#include "lumenError.h"
#include "lumenPath.h"
#include "lumenTubeMesh.h"

#include <vtkAppendPolyData.h>

#include <gtest/gtest.h>

namespace
{
using lumen::path::PathComponent;
using lumen::path::PathParameters;

/// A long tube along z at x = 0 (radius 6) and a shorter, narrower one at x = 40 (radius 4).
vtkSmartPointer<vtkPolyData> TwoTubes()
{
  vtkNew<vtkAppendPolyData> append;
  append->AddInputData(
    lumen::test::MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 100 }), 0, 1, 51, 24, 6));
  append->AddInputData(
    lumen::test::MakeTube(lumen::test::StraightLine({ 40, 0, 0 }, { 40, 0, 50 }), 0, 1, 26, 16, 4));
  append->Update();
  return append->GetOutput();
}

/// The bounds' centre of a mesh.
std::array<double, 3> Centre(vtkPolyData* mesh)
{
  double b[6];
  mesh->GetBounds(b);
  return { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
}
} // namespace

TEST(PathComponent, OnePieceIsUsedAsItIs)
{
  auto tube =
    lumen::test::MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 50 }), 0, 1, 26, 16, 4);
  std::string note = "stale";
  EXPECT_EQ(PathComponent(tube, PathParameters(), note).Get(), tube.Get());
  EXPECT_EQ(note, "");
}

TEST(PathComponent, TheLargestWithoutEndsThePieceOfTheStartOtherwise)
{
  vtkSmartPointer<vtkPolyData> both = TwoTubes();
  std::string note;
  vtkSmartPointer<vtkPolyData> largest = PathComponent(both, PathParameters(), note);
  EXPECT_NEAR(Centre(largest)[0], 0.0, 1e-9);
  EXPECT_NEAR(Centre(largest)[2], 50.0, 1e-9);
  EXPECT_EQ(largest->GetNumberOfPolys(), 2 * 24 * 51); // 50 rings of quads and two caps
  EXPECT_EQ(note.rfind("the mesh has 2 components; the path runs in the largest", 0), 0u) << note;
  EXPECT_NE(note.find("component 1 of 2 by size"), std::string::npos) << note;
  // Only the points of the piece are kept (the march counts points it cannot reach).
  EXPECT_LT(largest->GetNumberOfPoints(), both->GetNumberOfPoints());

  PathParameters start;
  start.Start = std::array<double, 3>{ 40.5, 0.5, 5.0 };
  vtkSmartPointer<vtkPolyData> small = PathComponent(both, start, note);
  EXPECT_NEAR(Centre(small)[0], 40.0, 1e-9);
  EXPECT_NEAR(Centre(small)[2], 25.0, 1e-9);
  EXPECT_NE(note.find("holds the start point (40.50, 0.50, 5.00)"), std::string::npos) << note;
  EXPECT_NE(note.find("component 2 of 2 by size"), std::string::npos) << note;

  PathParameters end;
  end.End = std::array<double, 3>{ 40.0, 0.0, 45.0 };
  EXPECT_NEAR(Centre(PathComponent(both, end, note))[0], 40.0, 1e-9);
  EXPECT_NE(note.find("holds the end point"), std::string::npos) << note;

  PathParameters seed;
  seed.Seed = std::array<double, 3>{ 39.0, 1.0, 20.0 };
  EXPECT_NEAR(Centre(PathComponent(both, seed, note))[0], 40.0, 1e-9);
  EXPECT_NE(note.find("holds the seed"), std::string::npos) << note;
}

TEST(PathComponent, AStartAndAnEndInDifferentPiecesAreAnError)
{
  PathParameters parameters;
  parameters.Start = std::array<double, 3>{ 0.0, 0.0, 10.0 };
  parameters.End = std::array<double, 3>{ 40.0, 0.0, 40.0 };
  std::string note;
  try
  {
    PathComponent(TwoTubes(), parameters, note);
    FAIL() << "no error";
  }
  catch (const lumen::Error& e)
  {
    const std::string what = e.what();
    EXPECT_NE(
      what.find("the start point (0.00, 0.00, 10.00) is in component 1 of 2"), std::string::npos)
      << what;
    EXPECT_NE(
      what.find("the end point (40.00, 0.00, 40.00) in component 2 of 2"), std::string::npos)
      << what;
  }
}
