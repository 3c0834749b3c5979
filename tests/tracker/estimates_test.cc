#include "conetrack/tracker/estimates.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "conetrack/body/body_pose.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/random.h"
#include "conetrack/core/rotation.h"
#include "testing/body_fixtures.h"

namespace conetrack::tracker {
namespace {
using filter::ParticleSet;

constexpr double kInf = std::numeric_limits<double>::infinity();

ParticleSet TwoParticles(const body::BodyModel& model) {
  ParticleSet p(1, model.NumDofs(), 2);
  return p;
}

TEST(Estimates, MeanOfRotationsPlusMinusAboutAnAxisIsIdentity) {
  const auto model = testing::TestBody();
  const int r = model->global_rotation_dof();
  ASSERT_GE(r, 0);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -0.5).normalized();
  // For a < pi/2: sum_i R_i = 2 (cos a I + (1 - cos a) n n^T) projects to I.
  // (For a > pi/2 the two rotations are nearer to each other through pi, and
  // their chordal mean is the rotation by pi: checked below.)
  for (const double angle : {0.3, 1.0, 1.5}) {
    ParticleSet p = TwoParticles(*model);
    p.poses.block<3, 1>(r, 0) = angle * axis;
    p.poses.block<3, 1>(r, 1) = -angle * axis;
    const Eigen::VectorXd mean = WeightedMeanPose(*model, p.poses, p.log_weights);
    EXPECT_LT(mean.segment<3>(r).norm(), 1e-12) << angle;
  }
  // Near pi the rotation-vector average is wrong: +-(pi - 0.05) about z are
  // rotations 0.1 apart around angle pi; their mean is the rotation by pi, not 0.
  ParticleSet p = TwoParticles(*model);
  p.poses.block<3, 1>(r, 0) = (kPi - 0.05) * Eigen::Vector3d::UnitZ();
  p.poses.block<3, 1>(r, 1) = -(kPi - 0.05) * Eigen::Vector3d::UnitZ();
  const Eigen::VectorXd mean = WeightedMeanPose(*model, p.poses, p.log_weights);
  EXPECT_LT((SO3Exp(mean.segment<3>(r)) - AxisAngle(Eigen::Vector3d::UnitZ(), kPi)).norm(), 1e-9);
}

TEST(Estimates, WeightedMeanOfJointAnglesAndRotation) {
  const auto model = testing::TestBody();
  const int r = model->global_rotation_dof();
  const int knee = model->DofIndex("left_knee");
  const int tx = model->DofIndex("global_tx");
  ParticleSet p = TwoParticles(*model);
  p.poses(knee, 0) = 0.2;
  p.poses(knee, 1) = 1.0;
  p.poses(tx, 0) = 100;
  p.poses(tx, 1) = 500;
  p.poses.block<3, 1>(r, 1) = 0.8 * Eigen::Vector3d::UnitY();
  p.log_weights << std::log(0.75), std::log(0.25);
  const Eigen::VectorXd mean = WeightedMeanPose(*model, p.poses, p.log_weights);
  EXPECT_NEAR(mean[knee], 0.4, 1e-12);
  EXPECT_NEAR(mean[tx], 200, 1e-10);
  // Chordal mean of rotations about one axis by 0 and 0.8 with weights 3:1:
  // the angle atan2(0.25 sin 0.8, 0.75 + 0.25 cos 0.8) about y.
  const double expected = std::atan2(0.25 * std::sin(0.8), 0.75 + 0.25 * std::cos(0.8));
  EXPECT_LT((mean.segment<3>(r) - expected * Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(Estimates, MapParticle) {
  Eigen::VectorXd l(5);
  l << -3, std::numeric_limits<double>::quiet_NaN(), kInf, -1, -1;
  EXPECT_EQ(MapIndex(l), 3);  // the first of equals; NaN and +inf ignored
  EXPECT_EQ(MapIndex(Eigen::VectorXd::Constant(3, -kInf)), 0);
  EXPECT_EQ(MapIndex(Eigen::VectorXd()), -1);

  const auto model = testing::TestBody();
  ParticleSet p(2, model->NumDofs(), 3);
  for (int i = 0; i < 3; ++i) p.poses.col(i).setConstant(0.01 * (i + 1));
  p.log_weights << -5e3, -4e3, -4.5e3;
  const PoseEstimate e = ComputeEstimate(*model, p);
  EXPECT_EQ(e.map_index, 1);
  EXPECT_EQ(e.map_pose, p.poses.col(1));
  EXPECT_NEAR(e.ess, 1.0, 1e-12);
  EXPECT_FALSE(e.degenerate);
  // The weight is all on particle 1: the mean is its pose, the spread zero.
  EXPECT_LT((e.mean_pose - p.poses.col(1)).norm(), 1e-12);
  EXPECT_LT(e.joint_spread.maxCoeff(), 1e-9);
}

TEST(Estimates, SpreadIsZeroForIdenticalParticles) {
  const auto model = testing::TestBody();
  Rng rng(17);
  ParticleSet p(1, model->NumDofs(), 50);
  Eigen::VectorXd q(model->NumDofs());
  for (int d = 0; d < q.size(); ++d) q[d] = rng.Uniform(-0.5, 0.5);
  q.head<3>() << 120, -40, 900;
  for (int i = 0; i < p.size(); ++i) {
    p.poses.col(i) = q;
    p.log_weights[i] = rng.Uniform(-30, 0);
  }
  const PoseEstimate e = ComputeEstimate(*model, p);
  EXPECT_LT(e.joint_spread.maxCoeff(), 1e-9);
  const body::Joints3d j = body::JointPositions(body::BodyPose(model, q));
  EXPECT_LT((e.mean_joints - j).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((e.mean_pose - q).cwiseAbs().maxCoeff(), 1e-9);  // |q| up to 900 mm
}

TEST(Estimates, SpreadOfTwoTranslatedParticles) {
  // Two particles a = 30 mm apart along x, weights 1/4 and 3/4: every joint
  // moves with the root, mean at 3/4 of the way, spread
  // sqrt(w (1 - w)) a = sqrt(3) / 4 * 30 mm.
  const auto model = testing::TestBody();
  ParticleSet p = TwoParticles(*model);
  const int tx = model->DofIndex("global_tx");
  p.poses(model->DofIndex("left_elbow"), 0) = 0.7;
  p.poses(model->DofIndex("left_elbow"), 1) = 0.7;
  p.poses(tx, 1) = 30;
  p.log_weights << std::log(0.25) - 1e4, std::log(0.75) - 1e4;
  const JointStatistics s = WeightedJointStatistics(*model, p.poses, p.log_weights);
  const body::Joints3d j0 = body::JointPositions(body::BodyPose(model, p.poses.col(0)));
  for (int k = 0; k < body::kNumJoints; ++k) {
    EXPECT_NEAR(s.spread[k], std::sqrt(3.0) / 4 * 30, 1e-9) << body::kJointNames[k];
    EXPECT_NEAR(s.mean(0, k), j0(0, k) + 22.5, 1e-9);
    EXPECT_NEAR(s.mean(1, k), j0(1, k), 1e-9);
  }
}

TEST(Estimates, SpreadOfTwoKneeAngles) {
  // Knee at 0 and at pi/2, equal weights: the ankle of a shin of length L
  // moves between two points L sqrt(2) apart, spread L sqrt(2) / 2; the hip
  // and knee do not move.
  const auto model = testing::TestBody();
  const double shin = model->part(model->PartIndex("left_shin")).length;
  ParticleSet p = TwoParticles(*model);
  p.poses(model->DofIndex("left_knee"), 1) = kPi / 2;
  const JointStatistics s = WeightedJointStatistics(*model, p.poses, p.log_weights);
  auto joint = [](std::string_view name) {
    for (int k = 0; k < body::kNumJoints; ++k)
      if (body::kJointNames[k] == name) return k;
    return -1;
  };
  EXPECT_NEAR(s.spread[joint("left_ankle")], shin * std::sqrt(2.0) / 2, 1e-9);
  EXPECT_NEAR(s.spread[joint("left_knee")], 0.0, 1e-9);
  EXPECT_NEAR(s.spread[joint("right_ankle")], 0.0, 1e-9);
}

TEST(Estimates, DegenerateWeightsAreUniformAndFlagged) {
  const auto model = testing::TestBody();
  ParticleSet p = TwoParticles(*model);
  const int knee = model->DofIndex("left_knee");
  p.poses(knee, 0) = 0.2;
  p.poses(knee, 1) = 0.6;
  p.log_weights.setConstant(std::numeric_limits<double>::quiet_NaN());
  const PoseEstimate e = ComputeEstimate(*model, p);
  EXPECT_TRUE(e.degenerate);
  EXPECT_NEAR(e.mean_pose[knee], 0.4, 1e-12);
  EXPECT_FALSE(e.mean_pose.hasNaN());
  EXPECT_FALSE(e.mean_joints.hasNaN());
  EXPECT_FALSE(e.joint_spread.hasNaN());
  EXPECT_DOUBLE_EQ(e.ess, 2.0);
}

TEST(Estimates, RejectsEmptyAndMismatchedSets) {
  const auto model = testing::TestBody();
  ParticleSet empty(1, model->NumDofs(), 0);
  EXPECT_THROW(ComputeEstimate(*model, empty), InternalError);
  ParticleSet wrong(1, model->NumDofs() - 1, 3);
  EXPECT_THROW(ComputeEstimate(*model, wrong), InternalError);
}

}  // namespace
}  // namespace conetrack::tracker
