// The cone body as BVH: written, read back by the BVH reader, and its
// forward kinematics compared with the body's own.
#include "conetrack/mocap/body_animation.h"

#include <gtest/gtest.h>

#include <random>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/mocap/animation_file.h"
#include "conetrack/mocap/bvh.h"
#include "testing/body_fixtures.h"
#include "testing/testing.h"

namespace conetrack::mocap {
namespace {

// Poses spread over the joint ranges, turning and walking about.
std::vector<Eigen::VectorXd> RandomPoses(const body::BodyModel& model, int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::VectorXd> poses;
  for (int f = 0; f < n; ++f) {
    Eigen::VectorXd q(model.NumDofs());
    for (int d = 0; d < model.NumDofs(); ++d) {
      const body::Dof& dof = model.dof(d);
      const double lo = std::isfinite(dof.min) ? dof.min : (dof.type == body::DofType::kPrismatic ? -2000 : -2);
      const double hi = std::isfinite(dof.max) ? dof.max : (dof.type == body::DofType::kPrismatic ? 2000 : 2);
      q[d] = lo + (hi - lo) * unit(gen);
    }
    poses.push_back(q);
  }
  return poses;
}

TEST(EulerZxy, RecoversTheRotationAndPicksTheSolutionNearest) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d truth(angle(gen), 0.5 * angle(gen), angle(gen));
    const Eigen::Matrix3d m = (Eigen::AngleAxisd(truth[0], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(truth[1], Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(truth[2], Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
    const Eigen::Vector3d near_truth = EulerZxyNear(m, truth + Eigen::Vector3d::Constant(0.1));
    EXPECT_LT((near_truth - truth).norm(), 1e-9) << truth.transpose();
    // Near an angle 2 pi away, the same rotation unwrapped by 2 pi.
    const Eigen::Vector3d shifted = EulerZxyNear(m, truth + Eigen::Vector3d(2 * M_PI, 0, -2 * M_PI));
    EXPECT_LT((shifted - truth - Eigen::Vector3d(2 * M_PI, 0, -2 * M_PI)).norm(), 1e-9);
  }
}

TEST(BodyAnimation, BvhRoundTripReproducesEveryPartAndJointTo0p1mm) {
  const auto model = testing::TestBody();
  const std::vector<Eigen::VectorXd> poses = RandomPoses(*model, 40, 7);
  const Animation animation = BodyAnimation(*model, poses, 30.0);
  testing::TempDir dir;
  const auto path = dir / "body.bvh";
  WriteBvh(path, animation);
  const Animation back = ReadBvh(path);
  ASSERT_EQ(back.NumFrames(), 40);
  EXPECT_NEAR(back.fps, 30.0, 1e-4);
  const JointTrajectories points = ToJointTrajectories(back);
  double worst = 0.0;
  std::vector<Eigen::Isometry3d> world_from_part;
  for (int f = 0; f < 40; ++f) {
    body::ForwardKinematics(*model, poses[f], &world_from_part);
    for (int i = 0; i < model->NumParts(); ++i) {
      const body::Part& part = model->part(i);
      const int origin = points.Index(part.name);
      ASSERT_GE(origin, 0) << part.name;
      worst = std::max(worst, (points.frames[f].col(origin) - world_from_part[i].translation()).norm());
      const int end = points.Index(part.name + "_end");
      if (end >= 0) {
        const Eigen::Vector3d distal = world_from_part[i] * (part.direction * part.length);
        worst = std::max(worst, (points.frames[f].col(end) - distal).norm());
      }
    }
    // The 15 joints are among those points: each is a part's origin or end.
    const body::Joints3d joints = body::JointPositions(*model, world_from_part);
    for (int j = 0; j < body::kNumJoints; ++j) {
      double nearest = 1e300;
      for (int k = 0; k < points.NumJoints(); ++k)
        nearest = std::min(nearest, (points.frames[f].col(k) - joints.col(j)).norm());
      EXPECT_LT(nearest, 0.1) << "frame " << f << " joint " << body::kJointNames[j];
    }
  }
  EXPECT_LT(worst, 0.1);
}

TEST(BodyAnimation, EulerAnglesAreContinuousThroughATurn) {
  const auto model = testing::TestBody();
  const int rz = model->RequireDof("global_rz");
  std::vector<Eigen::VectorXd> poses;
  for (int f = 0; f <= 60; ++f) {  // two full turns about the vertical in 60 frames
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model->NumDofs());
    const double angle = std::remainder(4 * M_PI * f / 60.0, 2 * M_PI);  // rotation vector, |angle| <= pi
    q[rz] = angle;
    poses.push_back(q);
  }
  const Animation animation = BodyAnimation(*model, poses, 30.0);
  const int first = animation.skeleton.joints[0].first_channel + 3;
  for (int f = 1; f <= 60; ++f) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_LT(std::abs(animation.values(first + c, f) - animation.values(first + c, f - 1)), 12.5)
          << "frame " << f << " channel " << c;
    }
  }
  // The heading channel (file Y: the vertical) winds up to two turns.
  EXPECT_NEAR(std::abs(animation.values(first + 2, 60) - animation.values(first + 2, 0)), 720.0, 1e-6);
}

TEST(BodyAnimation, RejectsPosesOfTheWrongSize) {
  const auto model = testing::TestBody();
  EXPECT_THROW(BodyAnimation(*model, {Eigen::VectorXd::Zero(3)}, 30.0), InputError);
  EXPECT_THROW(BodyAnimation(*model, {}, 0.0), InputError);
}

}  // namespace
}  // namespace conetrack::mocap
