#include "lumenError.h"
#include "lumenProgress.h"

#include <gtest/gtest.h>

#include <vector>

TEST(Progress, SubRangesMapIntoTheParentShare)
{
  std::vector<double> seen;
  std::vector<std::string> stages;
  lumen::Progress root([&](double f, const std::string& s) {
    seen.push_back(f);
    stages.push_back(s);
  });
  lumen::Progress second = root.Sub(0.5, 1.0, "write");
  lumen::Progress quarter = second.Sub(0.5, 1.0);
  root.Report(0.25);
  second.Report(0.0);
  second.Report(0.5);
  quarter.Report(1.0);
  quarter.Report(2.0); // clamped
  ASSERT_EQ(seen.size(), 5u);
  EXPECT_DOUBLE_EQ(seen[0], 0.25);
  EXPECT_DOUBLE_EQ(seen[1], 0.5);
  EXPECT_DOUBLE_EQ(seen[2], 0.75);
  EXPECT_DOUBLE_EQ(seen[3], 1.0);
  EXPECT_DOUBLE_EQ(seen[4], 1.0);
  EXPECT_EQ(stages[0], "");
  EXPECT_EQ(stages[3], "write");
}

TEST(Progress, CancellationThrowsAtTheNextReport)
{
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  int calls = 0;
  lumen::Progress p([&](double, const std::string&) { ++calls; }, cancel);
  lumen::Progress sub = p.Sub(0.2, 0.4);
  EXPECT_NO_THROW(sub.Report(0.5));
  cancel->store(true);
  EXPECT_TRUE(sub.IsCancelled());
  EXPECT_THROW(sub.Report(0.6), lumen::CancelledError);
  EXPECT_THROW(p.CheckCancelled(), lumen::CancelledError);
  EXPECT_EQ(calls, 1);
  lumen::Progress silent;
  EXPECT_NO_THROW(silent.Report(0.3));
  EXPECT_FALSE(silent.IsCancelled());
}
