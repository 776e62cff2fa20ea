// `lumen bench` as a user runs it: one row of the quick table (the 2,560-triangle dual graph
// against VTK's edge neighbours, seconds to run) printed and written as JSON with its median,
// spread and ratio; a filter matching no row is a usage error; without a display or xvfb-run the
// rendering rows are skipped with a warning.
#include "lumenJson.h"
#include "lumenTestSupport.h"

#include <cstdlib>

using lumen::test::RunLumen;
using lumen::test::ScratchFolder;

TEST(CliBench, QuickRowPrintedAndWrittenAsJson)
{
  ScratchFolder scratch;
  const auto json = scratch / "bench" / "table.json";
  std::filesystem::create_directories(json.parent_path());
  const auto r = RunLumen({ "bench", "--quick", "--filter",
    "^dual graph 2,560, fresh, 1 thread \\| VTK", "--json", json.string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Out.find("| what | Lumen: median (min – max) |"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("| dual graph 2,560, fresh, 1 thread | "), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("VTK edge neighbours, "), std::string::npos) << r.Out;
  EXPECT_EQ(lumen::test::CountLines(r.Out), 3) << r.Out; // header, rule, the one row

  const lumen::Json table = lumen::ReadJsonFile(json);
  EXPECT_EQ(table.at("repetitions").get<int>(), 5);
  EXPECT_TRUE(table.at("quick").get<bool>());
  ASSERT_EQ(table.at("rows").size(), 1u);
  const lumen::Json& row = table["rows"][0];
  EXPECT_EQ(row.at("what"), "dual graph 2,560, fresh, 1 thread");
  EXPECT_EQ(row.at("peer").at("what"), "VTK edge neighbours");
  for (const char* side : { "lumen", "peer" })
  {
    const lumen::Json& s = row.at(side);
    EXPECT_EQ(s.at("repetitions").get<int>(), 5) << side;
    const double median = s.at("median_ms"), low = s.at("min_ms"), high = s.at("max_ms");
    EXPECT_GT(low, 0.0) << side;
    EXPECT_LE(low, median) << side;
    EXPECT_LE(median, high) << side;
  }
  EXPECT_DOUBLE_EQ(row.at("ratio").get<double>(),
    row["peer"]["median_ms"].get<double>() / row["lumen"]["median_ms"].get<double>());
  // The table was written whole: no staging file left beside it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(json.parent_path()),
              std::filesystem::directory_iterator()),
    1);
}

TEST(CliBench, FilterMatchingNoRowIsAUsageError)
{
  EXPECT_LUMEN_ERROR(RunLumen({ "bench", "--filter", "no such row" }), 2, "--filter");
}

TEST(CliBench, RenderingRowsSkippedWithoutDisplayOrXvfb)
{
  // No display and no xvfb-run on the PATH: the rendering rows are left out with a warning, the
  // others are still measured.
  const char* path = std::getenv("PATH");
  const char* display = std::getenv("DISPLAY");
  const std::string savedPath = path ? path : "";
  const std::string savedDisplay = display ? display : "";
  setenv("PATH", "/nonexistent", 1);
  unsetenv("DISPLAY");
  const auto r = RunLumen({ "bench", "--quick", "--filter",
    "^frame, 667,900-triangle tube|^dual graph 2,560, fresh, 1 thread \\| VTK" });
  setenv("PATH", savedPath.c_str(), 1);
  if (display)
  {
    setenv("DISPLAY", savedDisplay.c_str(), 1);
  }
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Err.find("skipped 2 rows"), std::string::npos) << r.Err;
  EXPECT_NE(r.Out.find("| dual graph 2,560, fresh, 1 thread | "), std::string::npos) << r.Out;
  EXPECT_EQ(r.Out.find("frame"), std::string::npos) << r.Out;
  EXPECT_EQ(lumen::test::CountLines(r.Out), 3) << r.Out;
}
