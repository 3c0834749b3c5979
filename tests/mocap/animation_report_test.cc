#include "conetrack/mocap/animation_report.h"

#include <gtest/gtest.h>

#include <string>

#include "conetrack/mocap/bvh.h"
#include "mocap_fixtures.h"
#include "testing/testing.h"

namespace conetrack::mocap {
namespace {

Animation SmallAnimation() {
  ::conetrack::testing::TempDir dir;
  ::conetrack::testing::WriteTextFile(dir / "small.bvh", testing::SmallBvh());
  return ReadBvh(dir / "small.bvh");
}

TEST(AnimationReport, JsonListsTheJointsAndEveryChannelsRange) {
  const nlohmann::json j = AnimationReportJson(SmallAnimation());
  EXPECT_EQ(j["format"], "bvh");
  EXPECT_FALSE(j.contains("skeleton"));
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["fps"], 30.0);
  ASSERT_EQ(j["joints"].size(), 3u);
  EXPECT_TRUE(j["joints"][0]["parent"].is_null());
  EXPECT_EQ(j["joints"][1]["parent"], "Hips");
  ASSERT_EQ(j["channels"].size(), 9u);
  EXPECT_EQ(j["channels"][1]["min"], 900.0);  // Yposition, cm -> mm
  EXPECT_EQ(j["channels"][3]["max"], 10.0);   // Zrotation, degrees
}

TEST(AnimationReport, TextSaysTheSame) {
  const std::string text = AnimationReportText(SmallAnimation());
  EXPECT_NE(text.find("format:     BVH\nframes:     3\nframe rate: 30 Hz\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  Leg                  parent Hips                 3 channels\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("channels:   9\n"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace conetrack::mocap
