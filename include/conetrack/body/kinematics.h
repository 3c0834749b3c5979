// Forward kinematics of a BodyModel (the product of frames in body_model.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/body/cone.h"

namespace conetrack::body {

using Joints3d = Eigen::Matrix<double, 3, kNumJoints>;  // columns in kJointNames order, mm

// world_from_part for every part, given the DOF vector q (size NumDofs()).
// `world_from_part` is resized; reusing it avoids allocation in hot loops.
void ForwardKinematics(const BodyModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       std::vector<Eigen::Isometry3d>* world_from_part);
std::vector<Eigen::Isometry3d> ForwardKinematics(const BodyPose& pose);

// The 15 HumanEva joints in the world (mm).
Joints3d JointPositions(const BodyModel& model, const std::vector<Eigen::Isometry3d>& world_from_part);
Joints3d JointPositions(const BodyPose& pose);

// The solid of part `part` in the world.
TruncatedCone PartCone(const BodyModel& model, int part, const Eigen::Isometry3d& world_from_part);
std::vector<TruncatedCone> WorldCones(const BodyModel& model,
                                      const std::vector<Eigen::Isometry3d>& world_from_part);

}  // namespace conetrack::body
