#include "conetrack/synth/pose_track.h"

#include <gtest/gtest.h>

#include "conetrack/core/error.h"
#include "conetrack/core/rotation.h"
#include "conetrack/synth/walking.h"
#include "synth/synth_fixtures.h"

namespace conetrack::synth {
namespace {

TEST(PoseTrack, ReturnsTheSamplesAtTheirTimesAndClampsOutside) {
  const auto model = testing::FullBody();
  const auto poses = WalkingGait(model, {}).Sequence(120.0, 9);
  const PoseTrack track(poses, 120.0);
  EXPECT_DOUBLE_EQ(track.duration_s(), 8.0 / 120.0);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(track.Pose(i / 120.0).values(), poses[i].values()) << i;
  EXPECT_EQ(track.Pose(-1.0).values(), poses.front().values());
  EXPECT_EQ(track.Pose(10.0).values(), poses.back().values());
}

TEST(PoseTrack, InterpolatesJointsLinearlyAndTheGlobalRotationAlongTheGeodesic) {
  const auto model = testing::FullBody();
  body::BodyPose a(model), b(model);
  a.Set("left_knee", 0.2);
  b.Set("left_knee", 1.0);
  a.Set("global_tx", 100.0);
  b.Set("global_tx", 300.0);
  a.SetGlobalRotation(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix());
  b.SetGlobalRotation(Eigen::AngleAxisd(1.5, Eigen::Vector3d::UnitZ()).toRotationMatrix());
  const PoseTrack track({a, b}, 10.0);
  const body::BodyPose mid = track.Pose(0.025);  // a quarter of the way
  EXPECT_NEAR(mid.Get("left_knee"), 0.4, 1e-12);
  EXPECT_NEAR(mid.Get("global_tx"), 150.0, 1e-9);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((mid.GlobalRotation() - expected).norm(), 1e-9);
  EXPECT_TRUE(mid.LimitViolations().empty());
}

TEST(PoseTrack, RejectsAnEmptyTrackAndBadRates) {
  const auto model = testing::FullBody();
  EXPECT_THROW(PoseTrack({}, 30.0), InputError);
  EXPECT_THROW(PoseTrack({body::BodyPose(model)}, 0.0), InputError);
}

}  // namespace
}  // namespace conetrack::synth
