// 2D joint labels of still images, as in shared/data/images/lspet/joints.csv
// (Johnson & Everingham, "Learning effective human pose estimation from
// inaccurate annotation", CVPR 2011; decoded as the data README describes).
//
// Format: a CSV file with the header `image,joint,x,y,visible` and one row
// per (image, joint); the rows of one image are consecutive. x, y are pixels
// (origin top-left, x right, y down); visible is 1 for an annotated joint and
// 0 for one that is not (its x, y are then placeholders and are ignored).
// Joint names are the 14 of the LSP set (kLspJointNames); every image has
// each exactly once.
#pragma once

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace conetrack::io {

inline constexpr int kNumLspJoints = 14;
inline constexpr std::array<std::string_view, kNumLspJoints> kLspJointNames = {
    "right_ankle", "right_knee",     "right_hip",     "left_hip",   "left_knee",
    "left_ankle",  "right_wrist",    "right_elbow",   "right_shoulder", "left_shoulder",
    "left_elbow",  "left_wrist",     "neck",          "head_top"};

// Index of an LSP joint name, or -1.
int LspJointIndex(std::string_view name);

struct LabelledImage {
  std::string image;  // file name, relative to the CSV's directory
  Eigen::Matrix<double, 2, kNumLspJoints> joints_px = Eigen::Matrix<double, 2, kNumLspJoints>::Zero();
  std::array<bool, kNumLspJoints> visible{};

  bool Visible(std::string_view joint) const;
  // The joint's position; throws InputError if it is not visible.
  Eigen::Vector2d At(std::string_view joint) const;
};

// Reads every image's labels, in file order. Throws InputError with the file
// and line for a missing file, a wrong header, a row with other than 5
// fields, an unknown joint name, a non-number, a visible flag other than 0 or
// 1, an image whose rows are not consecutive, or one that lacks a joint.
std::vector<LabelledImage> ReadJointLabels(const std::filesystem::path& csv);

}  // namespace conetrack::io
