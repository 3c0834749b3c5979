// A tracked motion (the mean estimates of a results file, results.h) or a
// recorded one (a ground truth, ground_truth.h: `conetrack synth`,
// `conetrack retarget`) as CSV or JSON, for spreadsheets and scripts
// (`conetrack export`; BVH is mocap/bvh.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/io/ground_truth.h"

namespace conetrack::io {

// Per frame a pose and its joints.
struct ExportedMotion {
  std::string kind;  // "results" or "groundtruth"
  double fps = 0.0;
  std::shared_ptr<const body::BodyModel> model;
  std::vector<std::string> dof_names;
  std::vector<int64_t> frame_indices;
  std::vector<Eigen::VectorXd> poses;
  std::vector<body::Joints3d> joints3d;
  std::vector<Joints2d> joints2d;
};

// A ground truth (by its format attribute) or else a results file (its mean
// poses). InputError for a missing file, a file of neither layout, or one
// without frames.
ExportedMotion ReadExportedMotion(const std::filesystem::path& path);

// One row per frame: frame,time_s (frame row / fps), every DOF, then per joint
// of kJointNames J_x_mm,J_y_mm,J_z_mm,J_u_px,J_v_px; 10 significant digits.
// InputError naming the file if it cannot be written.
void WriteMotionCsv(const std::filesystem::path& path, const ExportedMotion& motion);

// {format: "conetrack.motion", source: kind, fps, body_model, dof_names,
// joint_names, units, frames: [{frame, pose, joints3d: [[x,y,z]...],
// joints2d: [[u,v]...]}]}. InputError naming the file if it cannot be written.
void WriteMotionJson(const std::filesystem::path& path, const ExportedMotion& motion);

}  // namespace conetrack::io
