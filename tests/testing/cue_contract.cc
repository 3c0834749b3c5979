#include "testing/cue_contract.h"

#include <gtest/gtest.h>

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

likelihood::CueScore ScoreOf(const likelihood::Cue& cue, const WalkingScene& scene,
                             const image::FrameFeatures& features, const body::BodyPose& pose) {
  const camera::ProjectedBody projected = Project(scene, pose);
  return cue.Score(likelihood::CueContext{scene.camera, projected, nullptr, features});
}

// The pose moved by `offset_in_world` (mm).
body::BodyPose Moved(const body::BodyPose& pose, const Eigen::Vector3d& offset_in_world) {
  body::BodyPose out = pose;
  const auto& t = pose.model().global_translation_dofs();
  for (int k = 0; k < 3; ++k) out.mutable_values()[t[k]] += offset_in_world[k];
  return out;
}

image::FrameFeatures Features(const likelihood::Cue& cue, const cv::Mat& grey, cv::Rect roi) {
  image::FeatureOptions options;
  options.second_order = cue.NeedsSecondOrder();
  options.roi = roi;
  return image::ComputeFrameFeatures(grey, options);
}

}  // namespace

void ExpectCueContract(const likelihood::Cue& cue, const WalkingScene& scene, int frame) {
  SCOPED_TRACE(std::string("cue ") + std::string(cue.Name()));
  cv::Mat grey;
  cv::cvtColor(scene.frames.at(frame), grey, cv::COLOR_BGR2GRAY);
  const image::FrameFeatures features = Features(cue, grey, cv::Rect());
  const body::BodyPose& truth = scene.poses.at(frame);

  const likelihood::CueScore at_truth = ScoreOf(cue, scene, features, truth);
  EXPECT_TRUE(std::isfinite(at_truth.log_ratio));
  EXPECT_GT(at_truth.num_samples, 0);
  const likelihood::CueScore again = ScoreOf(cue, scene, features, truth);
  EXPECT_EQ(again.log_ratio, at_truth.log_ratio);
  EXPECT_EQ(again.num_samples, at_truth.num_samples);

  // Camera axes in the world: x_in_cam = R x_in_world + t, so row k of R is
  // camera axis k.
  const Eigen::Matrix3d cam_from_world = scene.camera.cam_from_world().linear();
  for (int axis : {0, 1}) {
    for (double d : {60.0, 120.0, 240.0}) {
      for (double sign : {-1.0, 1.0}) {
        const Eigen::Vector3d offset = sign * d * cam_from_world.row(axis).transpose();
        const double moved = ScoreOf(cue, scene, features, Moved(truth, offset)).log_ratio;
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
    serial[i] = ScoreOf(cue, scene, features, perturbed[i]).log_ratio;
#pragma omp parallel for schedule(dynamic) num_threads(4)
  for (int i = 0; i < static_cast<int>(perturbed.size()); ++i)
    parallel[i] = ScoreOf(cue, scene, features, perturbed[i]).log_ratio;
  EXPECT_EQ(serial, parallel);

  // Behind the camera: move the body to the camera centre and 2 m further
  // back along the optical axis.
  const Eigen::Vector3d behind = scene.camera.center_in_world() -
                                 2000.0 * cam_from_world.row(2).transpose() -
                                 body::JointPositions(truth).col(0);
  const likelihood::CueScore hidden = ScoreOf(cue, scene, features, Moved(truth, behind));
  EXPECT_EQ(hidden.num_samples, 0);
  EXPECT_EQ(hidden.log_ratio, 0.0);

  // Half outside: the pelvis moved onto the image's left border.
  const camera::ProjectedBody projected = Project(scene, truth);
  const double depth = (scene.camera.cam_from_world() * projected.joints_in_world.col(0)).z();
  const double shift_mm = projected.joints_px(0, 0) * depth / scene.camera.fx();
  const likelihood::CueScore half = ScoreOf(
      cue, scene, features, Moved(truth, -shift_mm * cam_from_world.row(0).transpose()));
  EXPECT_TRUE(std::isfinite(half.log_ratio));
  EXPECT_GT(half.num_samples, 0);

  Eigen::AlignedBox2d box;
  for (const auto& part : projected.parts) box.extend(part.bbox);
  cv::Rect roi(static_cast<int>(box.min().x()) - 16, static_cast<int>(box.min().y()) - 16,
               static_cast<int>(box.sizes().x()) + 33, static_cast<int>(box.sizes().y()) + 33);
  roi &= cv::Rect(0, 0, grey.cols, grey.rows);
  const image::FrameFeatures in_roi = Features(cue, grey, roi);
  const double roi_score = ScoreOf(cue, scene, in_roi, truth).log_ratio;
  EXPECT_NEAR(roi_score, at_truth.log_ratio, 1e-9 * std::abs(at_truth.log_ratio));
}

}  // namespace conetrack::testing
