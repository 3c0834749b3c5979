// Drawing the 15 HumanEva joints and the skeleton that joins them on a frame.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "conetrack/body/body_model.h"

namespace conetrack::experiment {

// Bones (pairs of kJointNames indices) drawn between joints.
inline constexpr int kNumBones = 14;
extern const int kBones[kNumBones][2];

// Draws bones as lines and joints as filled circles; joints with a NaN
// coordinate (behind the camera) and their bones are skipped. Left limbs are
// drawn in blue, right limbs in red, the trunk in green.
void DrawSkeleton(cv::Mat* image, const Eigen::Matrix<double, 2, body::kNumJoints>& joints_px);

}  // namespace conetrack::experiment
