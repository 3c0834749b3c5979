// The 15 joints in pixels: what the ground-truth and results files store
// beside the 3D joints (io/ground_truth.h, io/results.h), and what the 2D
// metrics compare (eval/metrics.h).
#pragma once

#include <Eigen/Core>

#include "conetrack/body/kinematics.h"
#include "conetrack/camera/camera.h"

namespace conetrack::camera {

// Pixels (u right, v down; camera.h) of the 15 joints, columns in
// body::kJointNames order; NaN for a joint the camera does not see in front.
using Joints2d = Eigen::Matrix<double, 2, body::kNumJoints>;

// Camera::Project of each column of joints3d (world, mm); a joint not in
// front of the camera (depth <= Camera::kMinDepth) is (NaN, NaN).
Joints2d ProjectJoints(const Camera& camera, const body::Joints3d& joints3d);

}  // namespace conetrack::camera
