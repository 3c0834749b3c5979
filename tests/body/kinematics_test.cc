#include "conetrack/body/kinematics.h"

#include <gtest/gtest.h>

#include "conetrack/core/math.h"
#include "conetrack/core/rotation.h"
#include "testing/body_fixtures.h"

namespace conetrack::body {
namespace {

int J(std::string_view name) { return JointIndex(name); }

TEST(Kinematics, ZeroPoseStandsUpright) {
  const BodyPose pose(testing::TestBody());
  const Joints3d j = JointPositions(pose);
  EXPECT_LT((j.col(J("pelvis")) - Eigen::Vector3d(0, 0, 0)).norm(), 1e-12);
  EXPECT_LT((j.col(J("thorax")) - Eigen::Vector3d(0, 0, 520)).norm(), 1e-12);
  EXPECT_LT((j.col(J("head")) - Eigen::Vector3d(0, 0, 780)).norm(), 1e-12);
  EXPECT_LT((j.col(J("right_shoulder")) - Eigen::Vector3d(185, 0, 480)).norm(), 1e-12);
  EXPECT_LT((j.col(J("right_wrist")) - Eigen::Vector3d(185, 0, -70)).norm(), 1e-12);
  EXPECT_LT((j.col(J("left_ankle")) - Eigen::Vector3d(-95, 0, -850)).norm(), 1e-12);
}

// Hand-computed: root at (100, 200, 300) turned 90 deg about z (x -> y,
// y -> -x); right shoulder flexed 90 deg (arm points forward, root +y =
// world -x); elbow flexed 90 deg (forearm points up).
TEST(Kinematics, HandComputedArmChain) {
  BodyPose pose(testing::TestBody());
  pose.Set("global_tx", 100);
  pose.Set("global_ty", 200);
  pose.Set("global_tz", 300);
  pose.SetGlobalRotation(AxisAngle(Eigen::Vector3d::UnitZ(), kPi / 2));
  pose.Set("right_shoulder_flexion", kPi / 2);
  pose.Set("right_elbow", kPi / 2);
  const Joints3d j = JointPositions(pose);
  EXPECT_LT((j.col(J("right_shoulder")) - Eigen::Vector3d(100, 385, 780)).norm(), 1e-9);
  EXPECT_LT((j.col(J("right_elbow")) - Eigen::Vector3d(-190, 385, 780)).norm(), 1e-9);
  EXPECT_LT((j.col(J("right_wrist")) - Eigen::Vector3d(-190, 385, 1040)).norm(), 1e-9);
}

// Knee flexion bends the shin backwards (-y), hip flexion swings the thigh forward.
TEST(Kinematics, HandComputedLegAndAbduction) {
  BodyPose pose(testing::TestBody());
  pose.Set("left_hip_flexion", kPi / 6);
  pose.Set("left_knee", kPi / 3);
  pose.Set("right_hip_abduction", kPi / 2);
  const Joints3d j = JointPositions(pose);
  const Eigen::Vector3d knee(-95, 430 * std::sin(kPi / 6), -430 * std::cos(kPi / 6));
  EXPECT_LT((j.col(J("left_knee")) - knee).norm(), 1e-9);
  // Net shin angle: 30 deg forward - 60 deg back = 30 deg backwards.
  const Eigen::Vector3d ankle = knee + Eigen::Vector3d(0, -420 * std::sin(kPi / 6), -420 * std::cos(kPi / 6));
  EXPECT_LT((j.col(J("left_ankle")) - ankle).norm(), 1e-9);
  // Right leg abducted 90 deg: points to the person's right (+x).
  EXPECT_LT((j.col(J("right_knee")) - Eigen::Vector3d(95 + 430, 0, 0)).norm(), 1e-9);
}

TEST(Kinematics, PartConesFollowTheFrames) {
  BodyPose pose(testing::TestBody());
  pose.Set("neck_flexion", kPi / 2);  // head bows forward (+y)
  const auto frames = ForwardKinematics(pose);
  const auto cones = WorldCones(pose.model(), frames);
  const TruncatedCone& head = cones[pose.model().PartIndex("head")];
  EXPECT_LT((head.proximal - Eigen::Vector3d(0, 0, 520)).norm(), 1e-9);
  EXPECT_LT((head.distal - Eigen::Vector3d(0, 260, 520)).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(head.radius_distal, 95);
}

TEST(Kinematics, BoneLengthsArePreservedForRandomPoses) {
  const auto model = testing::TestBody();
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(model->NumDofs(), -0.9, 1.3);
  const Joints3d j = JointPositions(BodyPose(model, q));
  EXPECT_NEAR((j.col(J("left_elbow")) - j.col(J("left_shoulder"))).norm(), 290, 1e-9);
  EXPECT_NEAR((j.col(J("left_wrist")) - j.col(J("left_elbow"))).norm(), 260, 1e-9);
  EXPECT_NEAR((j.col(J("right_ankle")) - j.col(J("right_knee"))).norm(), 420, 1e-9);
  EXPECT_NEAR((j.col(J("thorax")) - j.col(J("pelvis"))).norm(), 520, 1e-9);
}

}  // namespace
}  // namespace conetrack::body
