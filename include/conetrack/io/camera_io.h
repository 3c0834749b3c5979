// Camera calibration files, in the OpenCV FileStorage format that OpenCV's
// calibration samples (samples/cpp/calibration.cpp, camera_calibration.cpp)
// write after cv::calibrateCamera:
//
//   %YAML:1.0
//   ---
//   image_width: 768                      # required, pixels, > 0
//   image_height: 576                     # required, pixels, > 0
//   camera_matrix: !!opencv-matrix        # required, 3x3
//      rows: 3
//      cols: 3
//      dt: d
//      data: [ 800., 0., 383.5, 0., 800., 287.5, 0., 0., 1. ]
//   distortion_coefficients: !!opencv-matrix   # required, Nx1 or 1xN, N = 0, 4, 5 or 8
//      rows: 5                                  # (k1, k2, p1, p2[, k3[, k4, k5, k6]])
//      cols: 1
//      dt: d
//      data: [ -0.1, 0.01, 0., 0., 0. ]
//   cam_from_world_rotation: !!opencv-matrix    # optional, 3x1 rotation vector (radians)
//   cam_from_world_translation: !!opencv-matrix # optional, 3x1 (mm)
//
// x_in_cam = R(cam_from_world_rotation) * x_in_world + cam_from_world_translation
// (R by Rodrigues, as cv::Rodrigues). The two extrinsic fields go together;
// when both are absent cam_from_world is the identity. Other keys that the
// samples write (nframes, flags, avg_reprojection_error, extrinsic_parameters,
// ...) are ignored. FileStorage also reads the same fields from .xml and
// .json; WriteCamera picks the format by extension (.yaml, .yml, .xml, .json).
//
// Errors: InputError naming the file and the field (and the line for a
// syntax error).
#pragma once

#include <filesystem>

#include "conetrack/camera/camera.h"

namespace conetrack::io {

camera::Camera ReadCamera(const std::filesystem::path& path);

// Writes every field above, extrinsics included. Doubles are written with 17
// significant digits, so intrinsics and the translation read back exactly and
// the rotation to within 1e-15 (through its rotation vector).
void WriteCamera(const std::filesystem::path& path, const camera::Camera& camera);

}  // namespace conetrack::io
