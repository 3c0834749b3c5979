#include "conetrack/body/body_pose.h"

#include <gtest/gtest.h>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/random.h"
#include "conetrack/core/rotation.h"
#include "testing/body_fixtures.h"

namespace conetrack::body {
namespace {

TEST(BodyPose, NamedAccess) {
  BodyPose pose(testing::TestBody());
  pose.Set("left_knee", 0.5);
  EXPECT_DOUBLE_EQ(pose.Get("left_knee"), 0.5);
  EXPECT_DOUBLE_EQ(pose.values()[pose.model().DofIndex("left_knee")], 0.5);
  EXPECT_THROW(pose.Set("left_kneee", 1.0), InputError);
}

TEST(BodyPose, PlusMinusRoundTripOnTheManifold) {
  Rng rng(11);
  const auto model = testing::TestBody();
  for (int i = 0; i < 50; ++i) {
    Eigen::VectorXd q(model->NumDofs()), d(model->NumDofs());
    for (int k = 0; k < q.size(); ++k) {
      q[k] = rng.Uniform(-1, 1);
      d[k] = rng.Uniform(-0.5, 0.5);
    }
    const BodyPose a(model, q);
    const BodyPose b = a.Plus(d);
    EXPECT_LT((b.Minus(a) - d).norm(), 1e-9);
    EXPECT_LT(a.Minus(a).norm(), 1e-12);
    // The global rotation composes on the right: R(b) = R(a) Exp(d_rot).
    EXPECT_LT((b.GlobalRotation() - a.GlobalRotation() * SO3Exp(d.segment<3>(3))).norm(), 1e-9);
  }
}

TEST(BodyPose, PlusNearPiStaysValid) {
  const auto model = testing::TestBody();
  BodyPose a(model);
  a.SetGlobalRotation(AxisAngle(Eigen::Vector3d::UnitZ(), 3.1));
  Eigen::VectorXd d = Eigen::VectorXd::Zero(model->NumDofs());
  d[5] = 0.1;  // crosses pi about z
  const BodyPose b = a.Plus(d);
  EXPECT_LT((b.GlobalRotation() - AxisAngle(Eigen::Vector3d::UnitZ(), 3.2)).norm(), 1e-9);
  EXPECT_LE(b.values().segment<3>(3).norm(), 3.1416);
}

// A turn about z of 2 degrees a frame with one jump of 90 degrees (and a
// tilt about x at the same step): the jump is the fastest turn, at 90 fps
// degrees/s whatever the axis.
TEST(BodyPose, LargestRootTurnFindsTheJump) {
  const auto model = testing::TestBody();
  std::vector<BodyPose> poses;
  double angle = 0;
  for (int i = 0; i < 10; ++i) {
    angle += i == 6 ? DegToRad(90.0) : DegToRad(2.0);
    BodyPose pose(model);
    pose.SetGlobalRotation(AxisAngle(Eigen::Vector3d::UnitZ(), angle));
    poses.push_back(pose);
  }
  const RootTurn turn = LargestRootTurn(poses, 30.0);
  EXPECT_EQ(turn.frame, 6);
  EXPECT_NEAR(turn.degrees_per_s, 90.0 * 30.0, 1e-6);
  EXPECT_GT(turn.degrees_per_s, kImplausibleRootTurnDegPerS);
  poses.erase(poses.begin() + 6, poses.end());
  const RootTurn smooth = LargestRootTurn(poses, 120.0);
  EXPECT_NEAR(smooth.degrees_per_s, 2.0 * 120.0, 1e-6);
  EXPECT_EQ(LargestRootTurn({poses[0]}, 30.0).frame, 0);
  EXPECT_EQ(LargestRootTurn({}, 30.0).degrees_per_s, 0.0);
}

TEST(BodyPose, ClampingAndLimitViolations) {
  BodyPose pose(testing::TestBody());
  pose.Set("left_knee", -0.3);
  pose.Set("right_elbow", 3.0);
  pose.Set("global_tx", 1e6);  // unbounded
  const auto violations = pose.LimitViolations();
  ASSERT_EQ(violations.size(), 2u);
  EXPECT_NE(violations[0].find("right_elbow = 3 outside [0, 2.7]"), std::string::npos)
      << violations[0];
  const BodyPose clamped = pose.Clamped();
  EXPECT_TRUE(clamped.LimitViolations().empty());
  EXPECT_DOUBLE_EQ(clamped.Get("left_knee"), 0.0);
  EXPECT_DOUBLE_EQ(clamped.Get("right_elbow"), 2.7);
  EXPECT_DOUBLE_EQ(clamped.Get("global_tx"), 1e6);
}

}  // namespace
}  // namespace conetrack::body
