// Fixtures shared by the synth tests.
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/camera/camera.h"

namespace conetrack::synth::testing {

// The default model's geometry built by hand (testing::TestBodySpec plus
// the optional hands and feet of models/body/sidenbladh.yaml), so that the
// tests do not depend on the YAML reader.
std::shared_ptr<const body::BodyModel> FullBody();

// The zero pose standing upright with the pelvis at (0, 0, pelvis_z_mm).
body::BodyPose StandingPose(std::shared_ptr<const body::BodyModel> model, double pelvis_z_mm = 950.0);

// A 640 x 480, 50-degree camera at `eye` looking at `target` (world, mm).
camera::Camera LookingCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                             int width = 640, int height = 480);

}  // namespace conetrack::synth::testing
