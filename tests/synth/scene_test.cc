#include "conetrack/synth/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/synth/renderer.h"
#include "conetrack/synth/walking.h"
#include "synth/synth_fixtures.h"

namespace conetrack::synth {
namespace {

std::vector<body::BodyPose> SixtyFrameWalk(double heading = 0.0) {
  WalkingOptions walk;
  walk.heading_rad = heading;
  walk.start_xy_mm = {300.0, -1200.0};
  return WalkingGait(testing::FullBody(), walk).Sequence(30.0, 60);
}

TEST(CameraForSequence, KeepsAllJointsInTheImageForASixtyFrameWalk) {
  const std::vector<body::BodyPose> walk = SixtyFrameWalk(0.4);
  for (const double azimuth : {-kPi / 2, kPi / 2, kPi / 4, -3 * kPi / 4, 0.0}) {
    SequenceCameraOptions options;
    options.azimuth_rad = azimuth;
    const camera::Camera camera = CameraForSequence(walk, options);
    EXPECT_TRUE(SequenceInView(camera, walk, options.margin_px - 1e-6)) << "azimuth " << azimuth;
    for (const body::BodyPose& pose : walk) {
      const body::Joints3d joints = body::JointPositions(pose);
      for (int j = 0; j < body::kNumJoints; ++j) {
        Eigen::Vector2d pixel;
        ASSERT_TRUE(camera.Project(joints.col(j), &pixel)) << body::kJointNames[j];
        EXPECT_TRUE(camera.InImage(pixel, options.margin_px)) << body::kJointNames[j] << " azimuth " << azimuth;
      }
    }
  }
}

TEST(CameraForSequence, RenderedSilhouetteNeverTouchesTheBorder) {
  const std::vector<body::BodyPose> walk = SixtyFrameWalk();
  const camera::Camera camera = CameraForSequence(walk, SequenceCameraOptions{});
  RenderOptions render;
  render.supersampling = 1;
  const Appearance appearance = Appearance::Default(walk.front().model());
  int min_col = camera.width(), max_col = -1;
  for (size_t f = 0; f < walk.size(); f += 10) {
    const Rendering r = Render(camera, walk[f].model(), body::ForwardKinematics(walk[f]), cv::Mat(),
                               appearance, render, 1);
    for (int v = 0; v < r.labels.rows; ++v) {
      for (int u = 0; u < r.labels.cols; ++u) {
        if (r.labels.at<uint8_t>(v, u) == 0) continue;
        min_col = std::min(min_col, u);
        max_col = std::max(max_col, u);
        ASSERT_TRUE(u >= 4 && v >= 4 && u < camera.width() - 4 && v < camera.height() - 4)
            << "frame " << f << " pixel " << u << ", " << v;
      }
    }
  }
  // The fit is tight: the walk spans most of the image width in a side view.
  EXPECT_GT(max_col - min_col, 0.8 * camera.width());
}

TEST(CameraForSequence, AutomaticDistanceIsTheNearestThatFits) {
  const std::vector<body::BodyPose> walk = SixtyFrameWalk();
  SequenceCameraOptions options;
  const camera::Camera camera = CameraForSequence(walk, options);
  EXPECT_TRUE(SequenceInView(camera, walk, options.margin_px - 1e-6));
  // Side view from the subject's right: the walk goes along +y, the camera sits on +x.
  const Eigen::Vector3d eye = camera.center_in_world();
  EXPECT_GT(eye.x(), 1000.0);
  EXPECT_NEAR(eye.z(), options.camera_height_mm, 1e-6);
  // Tight: at the chosen distance the largest focal length that fits is the
  // one asked for, so 1% more no longer fits.
  Eigen::Matrix3d K = camera.camera_matrix();
  K(0, 0) *= 1.01;
  K(1, 1) *= 1.01;
  const camera::Camera zoomed(camera.width(), camera.height(), K, Eigen::VectorXd(), camera.cam_from_world());
  EXPECT_FALSE(SequenceInView(zoomed, walk, options.margin_px));
  EXPECT_NEAR(camera.fx(), 0.5 * camera.width() / std::tan(0.5 * options.horizontal_fov_rad), 1e-9);
}

TEST(CameraForSequence, FixedDistanceSolvesTheFieldOfView) {
  const std::vector<body::BodyPose> walk = SixtyFrameWalk();
  SequenceCameraOptions options;
  options.distance_mm = 7000.0;
  options.horizontal_fov_rad = 0.0;
  options.azimuth_rad = kPi / 2;
  const camera::Camera camera = CameraForSequence(walk, options);
  EXPECT_TRUE(SequenceInView(camera, walk, options.margin_px - 1e-6));
  // Tight: 1% more focal length and it no longer fits.
  Eigen::Matrix3d K = camera.camera_matrix();
  K(0, 0) *= 1.01;
  K(1, 1) *= 1.01;
  const camera::Camera zoomed(camera.width(), camera.height(), K, Eigen::VectorXd(), camera.cam_from_world());
  EXPECT_FALSE(SequenceInView(zoomed, walk, options.margin_px));
  // From the subject's left: the walk goes along +y, so the camera is on -x.
  EXPECT_LT(camera.center_in_world().x(), -5000.0);
}

TEST(SequenceCameraOptions, CheckRejectsValuesOutOfRange) {
  EXPECT_NO_THROW(SequenceCameraOptions{}.Check());
  auto expect_throw = [](auto modify) {
    SequenceCameraOptions o;
    modify(o);
    EXPECT_THROW(o.Check(), InputError);
  };
  expect_throw([](SequenceCameraOptions& o) { o.width = 0; });
  expect_throw([](SequenceCameraOptions& o) { o.horizontal_fov_rad = kPi; });
  expect_throw([](SequenceCameraOptions& o) { o.horizontal_fov_rad = 0.0; });
  expect_throw([](SequenceCameraOptions& o) { o.distance_mm = -1.0; });
  expect_throw([](SequenceCameraOptions& o) { o.margin_px = 300.0; });
  EXPECT_THROW(CameraForSequence({}, SequenceCameraOptions{}), InputError);
}

}  // namespace
}  // namespace conetrack::synth
