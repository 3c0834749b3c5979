#include "conetrack/io/camera_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <opencv2/core.hpp>
#include <string>

#include "conetrack/core/error.h"
#include "conetrack/core/rotation.h"
#include "file_util.h"

namespace conetrack::io {
namespace {

// OpenCV reports parse errors as "...<file>(<line>): <message>' ...".
[[noreturn]] void ThrowParseError(const std::string& source, const cv::Exception& e) {
  const std::string what = e.what();
  const size_t close = what.find("): ");
  const size_t open = close == std::string::npos ? std::string::npos : what.rfind('(', close);
  if (open != std::string::npos && close > open + 1 &&
      std::all_of(what.begin() + open + 1, what.begin() + close,
                  [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    const int line = std::stoi(what.substr(open + 1, close - open - 1));
    std::string message = what.substr(close + 3);
    message = message.substr(0, message.find('\''));
    throw InputError(source, line, fmt::format("not a valid OpenCV FileStorage file: {}", message));
  }
  throw InputError(source, 0, fmt::format("not a valid OpenCV FileStorage file: {}", e.err));
}

int ReadPositiveInt(const cv::FileStorage& fs, const std::string& source, const char* field) {
  const cv::FileNode node = fs[field];
  if (node.isNone()) throw InputError(source, 0, fmt::format("missing field '{}'", field));
  if (!node.isInt() || static_cast<int>(node) <= 0)
    throw InputError(source, 0,
                     fmt::format("field '{}' must be a positive integer (pixels)", field));
  return static_cast<int>(node);
}

// The matrix `field`, as CV_64F; empty when absent and not required.
cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::string& source, const char* field,
                   bool required) {
  const cv::FileNode node = fs[field];
  if (node.isNone()) {
    if (required) throw InputError(source, 0, fmt::format("missing field '{}'", field));
    return {};
  }
  cv::Mat m;
  if (node.isMap()) {
    try {
      node >> m;
    } catch (const cv::Exception&) {
      m = cv::Mat();
    }
  }
  if (!node.isMap() || (m.empty() && node["rows"].isNone()) || m.channels() != 1)
    throw InputError(
        source, 0,
        fmt::format("field '{}' must be a matrix (!!opencv-matrix with rows, cols, dt, "
                    "data)",
                    field));
  cv::Mat out;
  if (!m.empty()) m.convertTo(out, CV_64F);
  return out;
}

std::string Shape(const cv::Mat& m) { return fmt::format("{}x{}", m.rows, m.cols); }

Eigen::Vector3d ReadVector3(const cv::Mat& m, const std::string& source, const char* field) {
  if (m.total() != 3 || (m.rows != 1 && m.cols != 1))
    throw InputError(source, 0,
                     fmt::format("field '{}' must be a 3x1 vector (got {})", field, Shape(m)));
  return {m.at<double>(0), m.at<double>(1), m.at<double>(2)};
}

}  // namespace

camera::Camera ReadCamera(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(source, 0, "cannot open camera file: no such file");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(source, 0, "cannot open camera file: it is a directory");
  cv::FileStorage fs;
  try {
    fs.open(source, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    ThrowParseError(source, e);
  }
  if (!fs.isOpened())
    throw InputError(source, 0, "cannot open camera file (not an OpenCV FileStorage file)");

  const int width = ReadPositiveInt(fs, source, "image_width");
  const int height = ReadPositiveInt(fs, source, "image_height");
  const cv::Mat k = ReadMatrix(fs, source, "camera_matrix", true);
  if (k.rows != 3 || k.cols != 3)
    throw InputError(source, 0,
                     fmt::format("field 'camera_matrix' must be 3x3 (got {})", Shape(k)));
  const cv::Mat d = ReadMatrix(fs, source, "distortion_coefficients", true);
  if (!d.empty() && d.rows != 1 && d.cols != 1)
    throw InputError(
        source, 0,
        fmt::format("field 'distortion_coefficients' must be a vector (got {})", Shape(d)));
  const int n = static_cast<int>(d.total());
  if (n != 0 && n != 4 && n != 5 && n != 8)
    throw InputError(source, 0,
                     fmt::format("field 'distortion_coefficients' must have 0, 4, 5 or 8 values "
                                 "(k1, k2, p1, p2[, k3[, k4, k5, k6]]); got {} (thin-prism and "
                                 "tilt models are not supported)",
                                 n));
  const cv::Mat r = ReadMatrix(fs, source, "cam_from_world_rotation", false);
  const cv::Mat t = ReadMatrix(fs, source, "cam_from_world_translation", false);
  if (r.empty() != t.empty())
    throw InputError(
        source, 0,
        fmt::format("field '{}' is missing (cam_from_world_rotation and "
                    "cam_from_world_translation go together)",
                    r.empty() ? "cam_from_world_rotation" : "cam_from_world_translation"));

  Eigen::Matrix3d camera_matrix;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) camera_matrix(i, j) = k.at<double>(i, j);
  Eigen::VectorXd distortion(n);
  for (int i = 0; i < n; ++i) distortion[i] = d.at<double>(i);
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
  if (!r.empty()) {
    const Eigen::Vector3d w = ReadVector3(r, source, "cam_from_world_rotation");
    const Eigen::Vector3d translation = ReadVector3(t, source, "cam_from_world_translation");
    if (!w.allFinite() || !translation.allFinite())
      throw InputError(source, 0, "cam_from_world_rotation and _translation must be finite");
    cam_from_world.linear() = SO3Exp(w);
    cam_from_world.translation() = translation;
  }
  if (!camera_matrix.allFinite() || !distortion.allFinite())
    throw InputError(source, 0, "camera_matrix and distortion_coefficients must be finite");
  try {
    return camera::Camera(width, height, camera_matrix, distortion, cam_from_world);
  } catch (const InputError& e) {
    throw WithFile(e, source);
  }
}

void WriteCamera(const std::filesystem::path& path, const camera::Camera& camera) {
  const std::string source = path.string();
  const std::string ext = internal::LowerExtension(path);
  if (ext != ".yaml" && ext != ".yml" && ext != ".xml" && ext != ".json")
    throw InputError(
        source, 0,
        fmt::format("unknown camera file extension '{}' (use .yaml, .yml, .xml or .json)", ext));
  internal::CheckParentDirectory(path, "camera file");
  cv::FileStorage fs;
  try {
    fs.open(source, cv::FileStorage::WRITE);
  } catch (const cv::Exception& e) {
    throw InputError(source, 0, fmt::format("cannot write camera file: {}", e.err));
  }
  if (!fs.isOpened()) throw InputError(source, 0, "cannot write camera file");

  cv::Mat k(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) k.at<double>(i, j) = camera.camera_matrix()(i, j);
  const int n = camera.num_distortion_coefficients();
  cv::Mat d(n, 1, CV_64F);
  for (int i = 0; i < n; ++i) d.at<double>(i) = camera.distortion()[i];
  const Eigen::Vector3d w = SO3Log(camera.cam_from_world().linear());
  const Eigen::Vector3d t = camera.cam_from_world().translation();
  const cv::Mat r_mat = (cv::Mat_<double>(3, 1) << w.x(), w.y(), w.z());
  const cv::Mat t_mat = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());

  if (ext != ".json")
    fs.writeComment(
        "conetrack camera. x_in_cam = R(cam_from_world_rotation) * x_in_world + "
        "cam_from_world_translation (mm; rotation vector in radians)");
  fs << "image_width" << camera.width();
  fs << "image_height" << camera.height();
  fs << "camera_matrix" << k;
  fs << "distortion_coefficients" << (n > 0 ? d : cv::Mat());
  fs << "cam_from_world_rotation" << r_mat;
  fs << "cam_from_world_translation" << t_mat;
  fs.release();
}

}  // namespace conetrack::io
