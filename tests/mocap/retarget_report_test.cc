#include "conetrack/mocap/retarget_report.h"

#include <gtest/gtest.h>

#include <string>

namespace conetrack::mocap {
namespace {

RetargetResult AResult() {
  RetargetResult r;
  r.input_frames = 240;
  r.input_fps = 120;
  r.fps = 30;
  r.per_joint[4] = {12.25, 30.5};
  r.overall = {6.5, 30.5};
  r.dimensions.pelvis_to_thorax_mm = 480.0;
  r.restarts = 2;
  return r;
}

TEST(RetargetReport, JsonHasTheResidualsTheTurnAndTheDimensions) {
  JointTrajectories motion;
  const nlohmann::json j = RetargetReportJson(AResult(), motion, {900.0, 17});
  EXPECT_EQ(j["input_frames"], 240);
  EXPECT_EQ(j["frames"], 0);
  EXPECT_EQ(j["fps"], 30.0);
  EXPECT_EQ(j["residual"]["mean_mm"], 6.5);
  EXPECT_EQ(j["residual"]["per_joint"][std::string(body::kJointNames[4])]["mean_mm"], 12.25);
  EXPECT_EQ(j["largest_root_turn"]["frame"], 17);
  EXPECT_EQ(j["restarts"], 2);
  EXPECT_EQ(j["body_dimensions"].size(), AResult().dimensions.Named().size());
}

TEST(RetargetReport, TextIsATablePerJointThenTheTurnAndTheDimensions) {
  const std::string text = RetargetReportText(AResult(), {900.0, 17});
  EXPECT_EQ(text.rfind("residual |fitted joint - mocap point| (mm):\n", 0), 0u) << text;
  EXPECT_NE(text.find("  " + std::string(body::kJointNames[4])), std::string::npos) << text;
  EXPECT_NE(text.find("12.2      30.5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  all                    6.5      30.5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("fastest turn of the root: 900 degrees/s, frames 16 to 17\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("body dimensions fitted (mm):\n"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace conetrack::mocap
