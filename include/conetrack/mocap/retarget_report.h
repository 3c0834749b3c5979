// The report of a retargeting (retarget.h), as `conetrack retarget` prints
// it: the residual |fitted joint - mocap point| per joint and overall, the
// fastest turn of the root (body_pose.h LargestRootTurn: a glitch of the
// capture when over kImplausibleRootTurnDegPerS) and the fitted dimensions.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "conetrack/body/body_pose.h"
#include "conetrack/mocap/joint_trajectories.h"
#include "conetrack/mocap/retarget.h"

namespace conetrack::mocap {

// {skeleton_family, input_frames, input_fps, frames, fps, residual: {mean_mm,
// max_mm, per_joint: {JOINT: {mean_mm, max_mm}}}, body_dimensions: {NAME:
// mm, scale}, largest_root_turn: {degrees_per_s, frame}, restarts}.
nlohmann::json RetargetReportJson(const RetargetResult& r, const JointTrajectories& motion,
                                  const body::RootTurn& turn);
// The same as a text table (mm), lines ending in '\n'.
std::string RetargetReportText(const RetargetResult& r, const body::RootTurn& turn);

}  // namespace conetrack::mocap
