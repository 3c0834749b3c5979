// The ground truth of a synthetic sequence (HDF5), written frame by frame so
// that a killed run leaves every completed frame readable (h5_store.h).
//
// Layout, format_version 1 (N frames, D DOFs, 15 HumanEva joints in
// body::kJointNames order; strings are variable-length UTF-8):
//
//   /                          attributes:
//     format            str      "conetrack.groundtruth"
//     format_version    int64    1
//     conetrack_version str      version of the writer
//     created           str      ISO 8601 UTC, e.g. "2025-01-31T12:00:00Z"
//     status            str      "complete", or "incomplete" if the writer did not finish
//     fps               float64  frames per second
//     config            str      the configuration that produced the sequence (YAML text)
//   /pose         [N, D]     float64  DOF values; attrs dof_names [D] str,
//                                     dof_units [D] str ("rad" or "mm")
//   /joints3d     [N, 15, 3] float64  world positions; attrs joint_names [15] str,
//                                     units = "mm", frame = "world"
//   /joints2d     [N, 15, 2] float64  pixel positions (u right, v down; (0, 0) the
//                                     centre of the top-left pixel); attrs
//                                     joint_names [15] str, units = "px"
//   /frame_index  [N]        int64    index of each frame in the sequence
//   /camera                  group; attrs image_width, image_height (int64)
//     camera_matrix              [3, 3] float64
//     distortion_coefficients    [k]    float64 (k = 0, 4, 5 or 8, OpenCV order)
//     cam_from_world_rotation    [3]    float64 rotation vector (radians)
//     cam_from_world_translation [3]    float64 mm; x_in_cam = R x_in_world + t
//   /body_model              group; attrs name (str), yaml (str: the model in
//                            the body-model file format, body_model_io.h)
//
// The row datasets pose, joints3d, joints2d and frame_index are extendible
// (chunked, unlimited first dimension). After a kill they may differ in
// length by the frame in progress; readers use the shortest (ReadGroundTruth
// does). In Python:
//
//   import h5py
//   with h5py.File("gt.h5", "r", swmr=True) as f:   # swmr=True also opens killed runs
//       n = min(f[k].shape[0] for k in ("pose", "joints3d", "joints2d", "frame_index"))
//       pose = f["pose"][:n]; names = list(f["pose"].attrs["dof_names"])
//       status = f.attrs["status"]
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/camera/camera.h"
#include "conetrack/camera/joint_projection.h"
#include "conetrack/io/h5_store.h"

namespace conetrack::io {

// Pixel positions of the 15 joints, and the projection that makes them: the
// camera module's (camera/joint_projection.h), which eval compares too.
using camera::Joints2d;
using camera::ProjectJoints;

inline constexpr const char* kGroundTruthFormat = "conetrack.groundtruth";
inline constexpr int64_t kGroundTruthFormatVersion = 1;

class GroundTruthWriter {
 public:
  // Creates the file with everything but the frames and switches it to SWMR
  // writing. Throws InputError naming the path when it cannot be created, or
  // when fps is not > 0.
  GroundTruthWriter(const std::filesystem::path& path, const camera::Camera& camera,
                    const body::BodyModel& body_model, double fps, const std::string& config_yaml);

  // Appends one frame and flushes it to the file. pose_values has NumDofs()
  // entries (radians / mm).
  void AppendFrame(int64_t frame_index, const Eigen::VectorXd& pose_values,
                   const body::Joints3d& joints3d, const Joints2d& joints2d);
  // Marks the file complete and closes it.
  void Close();

  int64_t num_frames() const { return num_frames_; }

 private:
  std::unique_ptr<H5Writer> writer_;
  int num_dofs_;
  int64_t num_frames_ = 0;
};

struct GroundTruth {
  double fps = 0.0;
  std::string status;  // "complete" or "incomplete"
  std::string conetrack_version;
  std::string created;
  std::string config_yaml;
  std::vector<std::string> dof_names;
  std::vector<std::string> dof_units;
  Eigen::MatrixXd poses;  // N x D
  std::vector<body::Joints3d> joints3d;
  std::vector<Joints2d> joints2d;
  std::vector<int64_t> frame_indices;
  camera::Camera camera;
  std::shared_ptr<const body::BodyModel> body_model;

  int NumFrames() const { return static_cast<int>(frame_indices.size()); }
  bool complete() const { return status == "complete"; }
};

// Reads a ground-truth file, also one left incomplete by a killed writer (its
// completed frames). Throws InputError naming the file for a missing file,
// another format or version, missing or malformed contents.
GroundTruth ReadGroundTruth(const std::filesystem::path& path);

}  // namespace conetrack::io
