#include "conetrack/core/progress.h"

#include <gtest/gtest.h>

namespace conetrack {
namespace {

TEST(Progress, LineShowsCountPercentageAndStatus) {
  Progress p("track", 200, "frames");
  p.Tick(50, "ESS 12");
  const std::string line = p.Line("ESS 12");
  EXPECT_NE(line.find("50/200 frames"), std::string::npos) << line;
  EXPECT_NE(line.find("25.0%"), std::string::npos) << line;
  EXPECT_NE(line.find("ESS 12"), std::string::npos) << line;
  EXPECT_EQ(p.done(), 50);
  p.Finish();
}

TEST(Progress, UnknownTotalShowsCountOnly) {
  Progress p("read", 0, "images");
  p.Tick(7);
  const std::string line = p.Line("");
  EXPECT_NE(line.find("7 images"), std::string::npos) << line;
  EXPECT_EQ(line.find('%'), std::string::npos) << line;
}

}  // namespace
}  // namespace conetrack
