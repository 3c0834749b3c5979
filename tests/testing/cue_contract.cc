#include "testing/cue_contract.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/core/random.h"
#include "conetrack/image/gaussian_derivatives.h"

#include <opencv2/imgproc.hpp>

namespace conetrack::testing {

namespace {

camera::ProjectedBody Project(const WalkingScene& scene, const body::BodyPose& pose) {
  return camera::ProjectBody(scene.camera, *scene.model, body::ForwardKinematics(pose));
}

// The score of `pose` at frame t, with the previous body (the truth at
// t - 1; a flow cue compensates the motion from there) when given.
likelihood::CueScore ScoreOf(const likelihood::Cue& cue, const WalkingScene& scene,
                             const image::FrameFeatures& features, const body::BodyPose& pose,
                             const camera::ProjectedBody* previous) {
  const camera::ProjectedBody projected = Project(scene, pose);
  return cue.Score(likelihood::CueContext{scene.camera, projected, previous, features});
}

// The pose moved by `offset_in_world` (mm).
body::BodyPose Moved(const body::BodyPose& pose, const Eigen::Vector3d& offset_in_world) {
  body::BodyPose out = pose;
  const auto& t = pose.model().global_translation_dofs();
  for (int k = 0; k < 3; ++k) out.mutable_values()[t[k]] += offset_in_world[k];
  return out;
}

cv::Mat Grey(const WalkingScene& scene, int frame) {
  cv::Mat grey;
  cv::cvtColor(scene.frames.at(frame), grey, cv::COLOR_BGR2GRAY);
  return grey;
}

// Features of `frame` with what the cue needs (Cue::AddFeatureNeeds), and
// the previous frame's pyramid when the cue reads one.
image::FrameFeatures Features(const likelihood::Cue& cue, const WalkingScene& scene, int frame,
                              cv::Rect roi) {
  image::FeatureOptions options;
  options.roi = roi;
  options.second_order = false;  // unless the cue asks for it
  cue.AddFeatureNeeds(&options);
  image::FrameFeatures features = image::ComputeFrameFeatures(Grey(scene, frame), options);
  if (options.pyramid_levels > 0 && frame > 0)
    features.previous_levels =
        image::GreyPyramid(Grey(scene, frame - 1), options.pyramid_levels, options.pyramid_sigma);
  return features;
}

}  // namespace

void ExpectCueContract(const likelihood::Cue& cue, const WalkingScene& scene, int frame) {
  SCOPED_TRACE(std::string("cue ") + std::string(cue.Name()));
  const cv::Mat grey = Grey(scene, frame);
  const image::FrameFeatures features = Features(cue, scene, frame, cv::Rect());
  const body::BodyPose& truth = scene.poses.at(frame);
  const camera::ProjectedBody previous_body = Project(scene, scene.poses.at(std::max(frame - 1, 0)));
  const camera::ProjectedBody* previous = frame > 0 ? &previous_body : nullptr;

  const likelihood::CueScore at_truth = ScoreOf(cue, scene, features, truth, previous);
  EXPECT_TRUE(std::isfinite(at_truth.log_ratio));
  EXPECT_GT(at_truth.num_samples, 0);
  const likelihood::CueScore again = ScoreOf(cue, scene, features, truth, previous);
  EXPECT_EQ(again.log_ratio, at_truth.log_ratio);
  EXPECT_EQ(again.num_samples, at_truth.num_samples);

  // Camera axes in the world: x_in_cam = R x_in_world + t, so row k of R is
  // camera axis k.
  const Eigen::Matrix3d cam_from_world = scene.camera.cam_from_world().linear();
  for (int axis : {0, 1}) {
    for (double d : {60.0, 120.0, 240.0}) {
      for (double sign : {-1.0, 1.0}) {
        const Eigen::Vector3d offset = sign * d * cam_from_world.row(axis).transpose();
        const double moved = ScoreOf(cue, scene, features, Moved(truth, offset), previous).log_ratio;
        EXPECT_GT(at_truth.log_ratio, moved) << "axis " << axis << " offset " << sign * d << " mm";
      }
    }
  }

  std::vector<body::BodyPose> perturbed;
  for (int i = 0; i < 64; ++i) {
    Rng rng(7, {static_cast<uint64_t>(i)});
    Eigen::VectorXd delta(truth.model().NumDofs());
    for (int k = 0; k < delta.size(); ++k) delta[k] = 0.05 * rng.Normal();
    for (int k : truth.model().global_translation_dofs()) delta[k] = 40 * rng.Normal();
    perturbed.push_back(truth.Plus(delta).Clamped());
  }
  std::vector<double> serial(perturbed.size()), parallel(perturbed.size());
  for (std::size_t i = 0; i < perturbed.size(); ++i)
    serial[i] = ScoreOf(cue, scene, features, perturbed[i], previous).log_ratio;
#pragma omp parallel for schedule(dynamic) num_threads(4)
  for (int i = 0; i < static_cast<int>(perturbed.size()); ++i)
    parallel[i] = ScoreOf(cue, scene, features, perturbed[i], previous).log_ratio;
  EXPECT_EQ(serial, parallel);

  // Behind the camera: move the body to the camera centre and 2 m further
  // back along the optical axis.
  const Eigen::Vector3d behind = scene.camera.center_in_world() -
                                 2000.0 * cam_from_world.row(2).transpose() -
                                 body::JointPositions(truth).col(0);
  const likelihood::CueScore hidden = ScoreOf(cue, scene, features, Moved(truth, behind), previous);
  EXPECT_EQ(hidden.num_samples, 0);
  EXPECT_EQ(hidden.log_ratio, 0.0);

  // Half outside: the pelvis moved onto the image's left border.
  const camera::ProjectedBody projected = Project(scene, truth);
  const double depth = (scene.camera.cam_from_world() * projected.joints_in_world.col(0)).z();
  const double shift_mm = projected.joints_px(0, 0) * depth / scene.camera.fx();
  const likelihood::CueScore half = ScoreOf(
      cue, scene, features, Moved(truth, -shift_mm * cam_from_world.row(0).transpose()), previous);
  EXPECT_TRUE(std::isfinite(half.log_ratio));
  EXPECT_GT(half.num_samples, 0);

  Eigen::AlignedBox2d box;
  for (const auto& part : projected.parts) box.extend(part.bbox);
  cv::Rect roi(static_cast<int>(box.min().x()) - 16, static_cast<int>(box.min().y()) - 16,
               static_cast<int>(box.sizes().x()) + 33, static_cast<int>(box.sizes().y()) + 33);
  roi &= cv::Rect(0, 0, grey.cols, grey.rows);
  const image::FrameFeatures in_roi = Features(cue, scene, frame, roi);
  const double roi_score = ScoreOf(cue, scene, in_roi, truth, previous).log_ratio;
  EXPECT_NEAR(roi_score, at_truth.log_ratio, 1e-9 * std::abs(at_truth.log_ratio));
}

}  // namespace conetrack::testing
