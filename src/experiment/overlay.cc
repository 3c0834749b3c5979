#include "conetrack/experiment/overlay.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string_view>

namespace conetrack::experiment {
namespace {

cv::Scalar SideColour(int joint) {
  const std::string_view name = body::kJointNames[joint];
  if (name.starts_with("left")) return {255, 128, 0};   // BGR blue
  if (name.starts_with("right")) return {0, 0, 255};    // red
  return {0, 200, 0};                                    // green
}

}  // namespace

using body::JointIndex;

const int kBones[kNumBones][2] = {
    {JointIndex("pelvis"), JointIndex("thorax")},
    {JointIndex("thorax"), JointIndex("head")},
    {JointIndex("thorax"), JointIndex("left_shoulder")},
    {JointIndex("left_shoulder"), JointIndex("left_elbow")},
    {JointIndex("left_elbow"), JointIndex("left_wrist")},
    {JointIndex("thorax"), JointIndex("right_shoulder")},
    {JointIndex("right_shoulder"), JointIndex("right_elbow")},
    {JointIndex("right_elbow"), JointIndex("right_wrist")},
    {JointIndex("pelvis"), JointIndex("left_hip")},
    {JointIndex("left_hip"), JointIndex("left_knee")},
    {JointIndex("left_knee"), JointIndex("left_ankle")},
    {JointIndex("pelvis"), JointIndex("right_hip")},
    {JointIndex("right_hip"), JointIndex("right_knee")},
    {JointIndex("right_knee"), JointIndex("right_ankle")}};

void DrawSkeleton(cv::Mat* image, const Eigen::Matrix<double, 2, body::kNumJoints>& joints_px) {
  const auto point = [&](int j) {
    return cv::Point2d(joints_px(0, j), joints_px(1, j));
  };
  const auto valid = [&](int j) { return std::isfinite(joints_px(0, j)) && std::isfinite(joints_px(1, j)); };
  constexpr int kShift = 4;  // sub-pixel drawing: coordinates * 16
  const auto fixed = [&](int j) { return cv::Point(cvRound(point(j).x * 16), cvRound(point(j).y * 16)); };
  for (const auto& bone : kBones) {
    if (!valid(bone[0]) || !valid(bone[1])) continue;
    cv::line(*image, fixed(bone[0]), fixed(bone[1]), SideColour(bone[1]), 2, cv::LINE_AA, kShift);
  }
  for (int j = 0; j < body::kNumJoints; ++j) {
    if (!valid(j)) continue;
    cv::circle(*image, fixed(j), 4 * 16, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(*image, fixed(j), 3 * 16, SideColour(j), cv::FILLED, cv::LINE_AA, kShift);
  }
}

}  // namespace conetrack::experiment
