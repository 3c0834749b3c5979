#include "conetrack/mocap/joint_trajectories.h"

namespace conetrack::mocap {

int JointTrajectories::Index(std::string_view name) const {
  for (int i = 0; i < NumJoints(); ++i) {
    if (names[i] == name) return i;
  }
  return -1;
}

Eigen::Matrix3d ConetrackFromMocap() {
  Eigen::Matrix3d m;
  m << -1, 0, 0,  //
      0, 0, 1,    //
      0, 1, 0;
  return m;
}

}  // namespace conetrack::mocap
