#include "conetrack/camera/joint_projection.h"

#include <gtest/gtest.h>

#include <cmath>

namespace conetrack::camera {
namespace {

TEST(ProjectJoints, EachJointAsCameraProjectNaNBehindTheCamera) {
  Eigen::Matrix3d K;
  K << 800, 0, 319.5, 0, 780, 239.5, 0, 0, 1;
  Eigen::VectorXd d(5);
  d << -0.25, 0.08, 0.002, -0.001, -0.01;
  const Camera camera(640, 480, K, d, LookAt({0, -4000, 1000}, {0, 0, 1000}));
  body::Joints3d joints;
  for (int j = 0; j < body::kNumJoints; ++j)
    joints.col(j) = Eigen::Vector3d(20.0 * j, 0, 900 + 40.0 * j);
  joints.col(3) = Eigen::Vector3d(0, -4500, 1000);  // behind the camera
  joints.col(4) = Eigen::Vector3d(0, -4000, 1000);  // at its centre

  const Joints2d px = ProjectJoints(camera, joints);
  for (int j = 0; j < body::kNumJoints; ++j) {
    Eigen::Vector2d expected;
    if (camera.Project(joints.col(j), &expected)) {
      EXPECT_EQ(px.col(j), expected) << j;
    } else {
      EXPECT_TRUE(std::isnan(px(0, j)) && std::isnan(px(1, j))) << j;
    }
  }
  EXPECT_TRUE(std::isnan(px(0, 3)) && std::isnan(px(1, 4)));
  EXPECT_TRUE(px.col(0).allFinite());
}

}  // namespace
}  // namespace conetrack::camera
