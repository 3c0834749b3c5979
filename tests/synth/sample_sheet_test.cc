#include "conetrack/synth/sample_sheet.h"

#include <gtest/gtest.h>

#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/synth/walking.h"
#include "synth/synth_fixtures.h"

namespace conetrack::synth {
namespace {

std::vector<body::BodyPose> Walk(int frames) {
  return WalkingGait(testing::FullBody(), WalkingOptions{}).Sequence(30.0, frames);
}

// Every cone end of `poses` (its axis points) projects inside the image.
void ExpectAllInView(const camera::Camera& camera, const std::vector<body::BodyPose>& poses) {
  for (const body::BodyPose& pose : poses)
    for (const body::TruncatedCone& cone :
         body::WorldCones(pose.model(), body::ForwardKinematics(pose)))
      for (const Eigen::Vector3d& p : {cone.proximal, cone.distal}) {
        Eigen::Vector2d u;
        ASSERT_TRUE(camera.Project(p, &u));
        EXPECT_GE(u.x(), 0.0);
        EXPECT_LT(u.x(), camera.width());
        EXPECT_GE(u.y(), 0.0);
        EXPECT_LT(u.y(), camera.height());
      }
}

TEST(SideViewCamera, SeesTheWholeWalkFromTheStartsRightWithForwardToTheRight) {
  const std::vector<body::BodyPose> walk = Walk(60);
  const camera::Camera camera = SideViewCamera(walk, walk.front(), 160, 200);
  EXPECT_EQ(camera.width(), 160);
  EXPECT_EQ(camera.height(), 200);
  ExpectAllInView(camera, walk);
  // The default walk faces +y (WalkingOptions heading 0), so its right is +x:
  // the camera stands at larger x, level with the body's middle.
  const Eigen::Vector3d pelvis = body::JointPositions(walk.front()).col(0);
  EXPECT_GT(camera.center_in_world().x(), pelvis.x() + 1000.0);
  Eigen::Vector2d behind, ahead;
  ASSERT_TRUE(camera.Project(pelvis - Eigen::Vector3d(0, 100, 0), &behind));
  ASSERT_TRUE(camera.Project(pelvis + Eigen::Vector3d(0, 100, 0), &ahead));
  EXPECT_GT(ahead.x(), behind.x());
  EXPECT_NEAR(ahead.y(), behind.y(), 0.1);  // looking horizontally
}

TEST(LowestPoint, FollowsTheBodyUpAndDown) {
  const auto model = testing::FullBody();
  const double low = LowestPoint({testing::StandingPose(model, 950.0)});
  EXPECT_LT(low, 100.0);
  EXPECT_NEAR(LowestPoint({testing::StandingPose(model, 1050.0)}), low + 100.0, 1e-9);
  EXPECT_NEAR(LowestPoint({testing::StandingPose(model, 1050.0), testing::StandingPose(model, 900.0)}),
              low - 50.0, 1e-9);
}

int CountColour(const cv::Mat& image, const cv::Vec3b& bgr) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) n += image.at<cv::Vec3b>(y, x) == bgr;
  return n;
}

TEST(DrawConesTile, PaintsLeftBlueRightRedOnALightBackground) {
  const std::vector<body::BodyPose> walk = Walk(10);
  const camera::Camera camera = SideViewCamera(walk, walk.front(), 160, 200);
  const cv::Mat tile = DrawConesTile(camera, walk.front(), LowestPoint(walk));
  ASSERT_EQ(tile.type(), CV_8UC3);
  EXPECT_EQ(tile.cols, 160);
  EXPECT_EQ(tile.rows, 200);
  EXPECT_EQ(tile.at<cv::Vec3b>(0, 0), cv::Vec3b(245, 245, 245));
  EXPECT_GT(CountColour(tile, {200, 120, 40}), 50);   // left parts
  EXPECT_GT(CountColour(tile, {50, 50, 210}), 50);    // right parts
  EXPECT_GT(CountColour(tile, {150, 150, 150}), 50);  // torso and head
}

TEST(SampleSheet, StripAndVideoLayout) {
  const std::vector<body::BodyPose> walk = Walk(11);  // frames 0..10
  const SampleSheet sheet({walk, walk, walk}, walk.front(), {33, 41});
  EXPECT_EQ(sheet.NumSamples(), 3);
  EXPECT_EQ(sheet.NumFrames(), 10);
  EXPECT_EQ(sheet.StripColumns(4), (std::vector<int>{0, 4, 8}));
  const cv::Mat strip = sheet.Strip({0, 4, 8});
  EXPECT_EQ(strip.cols, kSheetLabelWidth + 3 * 33);
  EXPECT_EQ(strip.rows, kSheetHeaderHeight + 3 * 41);
  // The same motion in every row: the rows' tiles are equal (below the
  // separator line that tops every row but the first).
  const cv::Rect row0(kSheetLabelWidth, kSheetHeaderHeight + 1, 3 * 33, 40);
  const cv::Rect row2(kSheetLabelWidth, kSheetHeaderHeight + 2 * 41 + 1, 3 * 33, 40);
  EXPECT_EQ(cv::norm(strip(row0), strip(row2), cv::NORM_INF), 0.0);
  EXPECT_EQ(sheet.GridColumns(), 2);
  EXPECT_EQ(sheet.GridRows(), 2);
  // 2 x 33 = 66 wide; 22 + 2 x 41 = 104 high.
  EXPECT_EQ(sheet.VideoSize(), cv::Size(66, 104));
  const SampleSheet one({walk}, walk.front(), {33, 33});
  EXPECT_EQ(one.VideoSize(), cv::Size(34, 56));  // 33 and 22 + 33 rounded up to even
  EXPECT_EQ(one.VideoFrame(3, "title").size(), cv::Size(34, 56));
}

TEST(SampleSheetOptions, TilesOutsideTheRangeAreInputErrors) {
  EXPECT_NO_THROW((SampleSheetOptions{32, 2048}.Check()));
  EXPECT_THROW((SampleSheetOptions{31, 200}.Check()), InputError);
  EXPECT_THROW((SampleSheetOptions{160, 2049}.Check()), InputError);
}

}  // namespace
}  // namespace conetrack::synth
