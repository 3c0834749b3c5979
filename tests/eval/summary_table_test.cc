#include "conetrack/eval/summary_table.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace conetrack::eval {
namespace {

Evaluation TwoFrames() {
  Evaluation e;
  e.frames.resize(2);
  e.frames[0].frame_index = 10;
  e.frames[1].frame_index = 11;
  e.mpjpe_mm = {2, 12.5, 12.5, 0.5, 13};
  e.error_2d_px = {0, NAN, NAN, NAN, NAN};
  e.joint_root_relative_mm[5] = {2, 40.75, 40.75, 1, 41};
  return e;
}

TEST(SummaryTable, RowsPerMetricAndJointAndTheFailure) {
  Evaluation e = TwoFrames();
  std::string text = SummaryTable(e);
  EXPECT_EQ(text.rfind("metric", 0), 0u) << text;
  EXPECT_NE(
      text.find("MPJPE (mm)                          12.50      12.50      13.00       0.50\n"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("2D joint error (px)                   n/a"), std::string::npos) << text;
  EXPECT_NE(text.find(fmt::format("PCK3D @ {:g} mm", e.options.pck_threshold_mm)),
            std::string::npos);
  EXPECT_NE(text.find(std::string(body::kJointNames[5])), std::string::npos);
  EXPECT_NE(text.find("       40.8       41.0"), std::string::npos) << text;
  EXPECT_NE(text.find("track failure: none"), std::string::npos) << text;
  e.failure_frame = 1;
  text = SummaryTable(e);
  EXPECT_NE(text.find("track failure: from frame 11 "), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace conetrack::eval
