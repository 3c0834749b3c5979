// A synthetic walking sequence for likelihood and tracker tests: the shipped
// 25-DOF body walking across a 640 x 480 view (synth::WalkingGait), rendered
// over the first frame of the shared video (plain grey where the data are
// absent) with sensor noise, and its ground truth. The camera looks from
// 60 degrees to the walker's right (`conetrack synth`'s default).
#pragma once

#include <opencv2/core.hpp>

#include <memory>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/camera/camera.h"

namespace conetrack::testing {

struct WalkingScene {
  std::shared_ptr<const body::BodyModel> render_model;  // with hands and feet
  std::shared_ptr<const body::BodyModel> model;         // the 10 parts a tracker uses
  camera::Camera camera;
  std::vector<body::BodyPose> poses;  // of `model`
  std::vector<body::Joints3d> joints;
  std::vector<cv::Mat> frames;  // CV_8UC3
  bool real_background = false;
};

// num_frames at 30 fps; deterministic.
WalkingScene MakeWalkingScene(int num_frames, int width = 640, int height = 480);

}  // namespace conetrack::testing
