#include "overlay.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string_view>

namespace conetrack::tools {
namespace {

int Joint(std::string_view name) {
  for (int j = 0; j < body::kNumJoints; ++j)
    if (body::kJointNames[j] == name) return j;
  return -1;
}

cv::Scalar SideColour(int joint) {
  const std::string_view name = body::kJointNames[joint];
  if (name.starts_with("left")) return {255, 128, 0};   // BGR blue
  if (name.starts_with("right")) return {0, 0, 255};    // red
  return {0, 200, 0};                                    // green
}

}  // namespace

const int kBones[kNumBones][2] = {
    {Joint("pelvis"), Joint("thorax")},          {Joint("thorax"), Joint("head")},
    {Joint("thorax"), Joint("left_shoulder")},   {Joint("left_shoulder"), Joint("left_elbow")},
    {Joint("left_elbow"), Joint("left_wrist")},  {Joint("thorax"), Joint("right_shoulder")},
    {Joint("right_shoulder"), Joint("right_elbow")}, {Joint("right_elbow"), Joint("right_wrist")},
    {Joint("pelvis"), Joint("left_hip")},        {Joint("left_hip"), Joint("left_knee")},
    {Joint("left_knee"), Joint("left_ankle")},   {Joint("pelvis"), Joint("right_hip")},
    {Joint("right_hip"), Joint("right_knee")},   {Joint("right_knee"), Joint("right_ankle")}};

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

}  // namespace conetrack::tools
