#include "conetrack/camera/joint_projection.h"

#include <limits>

namespace conetrack::camera {

Joints2d ProjectJoints(const Camera& camera, const body::Joints3d& joints3d) {
  Joints2d joints2d;
  for (int j = 0; j < body::kNumJoints; ++j) {
    Eigen::Vector2d px = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    camera.Project(joints3d.col(j), &px);
    joints2d.col(j) = px;
  }
  return joints2d;
}

}  // namespace conetrack::camera
