#include "conetrack/prior/motion_trial.h"

#include <gtest/gtest.h>

#include "conetrack/body/body_pose.h"
#include "testing/body_fixtures.h"

namespace conetrack::prior {
namespace {

TEST(WithMirrorImages, AppendsEachTrialsMirrorImageWithLeftAndRightSwapped) {
  const auto model = testing::TestBody();
  body::BodyPose pose(model);
  pose.Set("right_elbow", 1.2);
  pose.Set("left_elbow", 0.3);
  pose.Set("global_tx", 100.0);
  MotionTrial a{"a.amc", "walking", 30.0, {pose.values(), body::BodyPose(model).values()}};
  MotionTrial b{"b.bvh", "jogging", 30.0, {pose.values()}};
  const std::vector<MotionTrial> trials = WithMirrorImages(*model, {a, b});
  ASSERT_EQ(trials.size(), 4u);
  EXPECT_EQ(trials[0].name, "a.amc");
  EXPECT_EQ(trials[1].name, "b.bvh");
  EXPECT_EQ(trials[2].name, "a.amc (mirrored)");
  EXPECT_EQ(trials[3].name, "b.bvh (mirrored)");
  EXPECT_EQ(trials[2].motion_type, "walking");
  EXPECT_EQ(trials[2].NumFrames(), 2);
  const body::BodyPose mirrored(model, trials[2].poses[0]);
  EXPECT_DOUBLE_EQ(mirrored.Get("left_elbow"), 1.2);
  EXPECT_DOUBLE_EQ(mirrored.Get("right_elbow"), 0.3);
  EXPECT_DOUBLE_EQ(mirrored.Get("global_tx"), -100.0);  // x -> -x
  // Mirroring the mirror images gives the trials back.
  const std::vector<MotionTrial> twice = WithMirrorImages(*model, {trials[2]});
  EXPECT_TRUE(twice[1].poses[0].isApprox(a.poses[0], 1e-12));
}

}  // namespace
}  // namespace conetrack::prior
