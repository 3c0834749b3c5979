#include "conetrack/io/camera_io.h"

#include <gtest/gtest.h>

#include <ctime>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/rotation.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

using conetrack::testing::ErrorOf;

using conetrack::testing::TempDir;
using conetrack::testing::WriteTextFile;

camera::Camera SomeCamera(int num_coefficients) {
  Eigen::Matrix3d k;
  k << 812.5, 0, 383.25, 0, 809.125, 287.75, 0, 0, 1;
  Eigen::VectorXd d(num_coefficients);
  const double values[8] = {-0.21, 0.043, 0.0011, -0.0007, 0.012, 0.001, -0.002, 0.0003};
  for (int i = 0; i < num_coefficients; ++i) d[i] = values[i];
  const Eigen::Isometry3d cam_from_world =
      camera::LookAt(Eigen::Vector3d(1234.5, -4321.25, 1600), Eigen::Vector3d(10, 20, 900));
  return camera::Camera(768, 576, k, d, cam_from_world);
}

void ExpectSameCamera(const camera::Camera& a, const camera::Camera& b) {
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(a.height(), b.height());
  EXPECT_EQ(a.camera_matrix(), b.camera_matrix());
  EXPECT_EQ(a.num_distortion_coefficients(), b.num_distortion_coefficients());
  EXPECT_EQ(a.distortion(), b.distortion());
  EXPECT_EQ(a.cam_from_world().translation(), b.cam_from_world().translation());
  EXPECT_LT((a.cam_from_world().linear() - b.cam_from_world().linear()).cwiseAbs().maxCoeff(),
            1e-15);
}

TEST(CameraIo, RoundTrip) {
  TempDir dir;
  for (int n : {0, 4, 5, 8}) {
    for (const char* name : {"camera.yaml", "camera.xml", "camera.json"}) {
      const camera::Camera c = SomeCamera(n);
      WriteCamera(dir / name, c);
      ExpectSameCamera(c, ReadCamera(dir / name));
    }
  }
}

// Writes the file the way OpenCV's samples/cpp/calibration.cpp does
// (saveCameraParams), from a real cv::calibrateCamera on synthetic views of
// a 9x6 chessboard.
TEST(CameraIo, ReadsTheOpenCvCalibrationSampleFormat) {
  const cv::Size image_size(640, 480);
  const cv::Matx33d true_k(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
  const cv::Mat true_d = (cv::Mat_<double>(5, 1) << -0.2, 0.05, 0.001, -0.001, 0.0);
  std::vector<cv::Point3f> board;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 9; ++j) board.emplace_back(j * 25.f, i * 25.f, 0.f);
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  for (int v = 0; v < 8; ++v) {
    const cv::Vec3d rvec(0.3 * std::sin(v), 0.3 * std::cos(v), 0.1 * v - 0.4);
    const cv::Vec3d tvec(-100 + 10 * v, -60, 450 + 25 * v);
    std::vector<cv::Point2f> projected;
    cv::projectPoints(board, rvec, tvec, true_k, true_d, projected);
    object_points.push_back(board);
    image_points.push_back(projected);
  }
  cv::Mat k, d;
  std::vector<cv::Mat> rvecs, tvecs;
  const double rms =
      cv::calibrateCamera(object_points, image_points, image_size, k, d, rvecs, tvecs);
  ASSERT_LT(rms, 1e-3);

  TempDir dir;
  const std::string path = (dir / "out_camera_data.yml").string();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    const std::time_t tt = std::time(nullptr);
    char buf[1024];
    std::strftime(buf, sizeof(buf) - 1, "%c", std::localtime(&tt));
    fs << "calibration_time" << buf;
    fs << "nframes" << static_cast<int>(rvecs.size());
    fs << "image_width" << image_size.width;
    fs << "image_height" << image_size.height;
    fs << "board_width" << 9;
    fs << "board_height" << 6;
    fs << "square_size" << 25.0;
    fs.writeComment("flags: +fix_aspectRatio");
    fs << "flags" << 0;
    fs << "camera_matrix" << k;
    fs << "distortion_coefficients" << d;
    fs << "avg_reprojection_error" << rms;
    cv::Mat extrinsics(static_cast<int>(rvecs.size()), 6, CV_64F);
    for (size_t i = 0; i < rvecs.size(); ++i) {
      rvecs[i].reshape(1, 1).copyTo(extrinsics(cv::Rect(0, static_cast<int>(i), 3, 1)));
      tvecs[i].reshape(1, 1).copyTo(extrinsics(cv::Rect(3, static_cast<int>(i), 3, 1)));
    }
    fs.writeComment("a set of 6-tuples (rotation vector + translation vector) for each view");
    fs << "extrinsic_parameters" << extrinsics;
  }
  const camera::Camera c = ReadCamera(path);
  EXPECT_EQ(c.width(), 640);
  EXPECT_EQ(c.height(), 480);
  EXPECT_EQ(c.num_distortion_coefficients(), static_cast<int>(d.total()));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(c.camera_matrix()(i, j), k.at<double>(i, j));
  EXPECT_NEAR(c.fx(), 600, 0.01);
  EXPECT_NEAR(c.distortion()[0], -0.2, 1e-4);
  EXPECT_TRUE(c.cam_from_world().isApprox(Eigen::Isometry3d::Identity()));
}

TEST(CameraIo, ReadsExtrinsicsAsRotationVectorAndTranslation) {
  TempDir dir;
  const std::string path = (dir / "c.yaml").string();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 100 << "image_height" << 80;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(90, 0, 49.5, 0, 90, 39.5, 0, 0, 1));
    fs << "distortion_coefficients" << cv::Mat(cv::Matx14d(0.1, 0, 0, 0));
    fs << "cam_from_world_rotation" << cv::Mat(cv::Vec3d(0, 0, kPi / 2));
    fs << "cam_from_world_translation" << cv::Mat(cv::Vec3d(1, 2, 3000));
  }
  const camera::Camera c = ReadCamera(path);
  EXPECT_TRUE(c.cam_from_world().linear().isApprox(SO3Exp(Eigen::Vector3d(0, 0, kPi / 2))));
  EXPECT_EQ(c.cam_from_world().translation(), Eigen::Vector3d(1, 2, 3000));
  EXPECT_EQ(c.num_distortion_coefficients(), 4);
}

TEST(CameraIo, BadFilesNameTheFileAndField) {
  TempDir dir;
  const auto read_error = [&](const std::string& name, const std::string& text) {
    WriteTextFile(dir / name, text);
    const InputError e = ErrorOf([&] { ReadCamera(dir / name); });
    EXPECT_EQ(e.file(), (dir / name).string());
    return e.message();
  };
  const std::string header = "%YAML:1.0\n---\n";
  const std::string k =
      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
      "   data: [ 500., 0., 319.5, 0., 500., 239.5, 0., 0., 1. ]\n";
  const std::string d =
      "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
      "   data: [ 0., 0., 0., 0., 0. ]\n";
  const std::string size = "image_width: 640\nimage_height: 480\n";
  // Sanity: the pieces make a good file.
  WriteTextFile(dir / "good.yaml", header + size + k + d);
  EXPECT_EQ(ReadCamera(dir / "good.yaml").fx(), 500);

  EXPECT_NE(read_error("a.yaml", header + size + d).find("missing field 'camera_matrix'"),
            std::string::npos);
  EXPECT_NE(read_error("b.yaml", header + size + k).find("missing field 'distortion_coefficients'"),
            std::string::npos);
  EXPECT_NE(read_error("c.yaml", header + "image_height: 480\n" + k + d)
                .find("missing field 'image_width'"),
            std::string::npos);
  EXPECT_NE(read_error("d.yaml", header + "image_width: wide\nimage_height: 480\n" + k + d)
                .find("field 'image_width' must be a positive integer"),
            std::string::npos);
  EXPECT_NE(read_error("e.yaml", header + size + "camera_matrix: 5\n" + d)
                .find("field 'camera_matrix' must be a matrix"),
            std::string::npos);
  const std::string k23 =
      "camera_matrix: !!opencv-matrix\n   rows: 2\n   cols: 3\n   dt: d\n"
      "   data: [ 500., 0., 319.5, 0., 500., 239.5 ]\n";
  EXPECT_NE(read_error("f.yaml", header + size + k23 + d)
                .find("field 'camera_matrix' must be 3x3 (got 2x3)"),
            std::string::npos);
  std::string d3 = d;
  d3.replace(d3.find("rows: 5"), 7, "rows: 3");
  d3.replace(d3.find("0., 0., 0., 0., 0."), 18, "0., 0., 0.");
  EXPECT_NE(read_error("g.yaml", header + size + k + d3).find("must have 0, 4, 5 or 8 values"),
            std::string::npos);
  EXPECT_NE(
      read_error("h.yaml", header + size + k + d +
                               "cam_from_world_rotation: !!opencv-matrix\n   rows: 3\n   cols: 1\n"
                               "   dt: d\n   data: [ 0., 0., 0. ]\n")
          .find("field 'cam_from_world_translation' is missing"),
      std::string::npos);
  // A syntax error reports OpenCV's line.
  const std::string broken =
      header + size + "camera_matrix: !!opencv-matrix\n   rows: 3\n   data: [ 1., 2.\n";
  WriteTextFile(dir / "i.yaml", broken);
  const InputError syntax = ErrorOf([&] { ReadCamera(dir / "i.yaml"); });
  EXPECT_NE(syntax.message().find("not a valid OpenCV FileStorage file"), std::string::npos)
      << syntax.what();
  EXPECT_GT(syntax.line(), 0) << syntax.what();
  EXPECT_NE(read_error("j.yaml", "hello world\n").find("not a valid OpenCV FileStorage file"),
            std::string::npos);
  // Refused by camera::Camera (skew), reported with the file.
  std::string skew = k;
  skew.replace(skew.find("500., 0., 319.5"), 15, "500., 3., 319.5");
  EXPECT_FALSE(read_error("k.yaml", header + size + skew + d).empty());

  InputError e = ErrorOf([&] { ReadCamera(dir / "missing.yaml"); });
  EXPECT_NE(e.message().find("no such file"), std::string::npos);
  EXPECT_EQ(e.file(), (dir / "missing.yaml").string());
  e = ErrorOf([&] { WriteCamera(dir / "no_dir" / "c.yaml", SomeCamera(5)); });
  EXPECT_EQ(e.file(), (dir / "no_dir" / "c.yaml").string());
  EXPECT_NE(e.message().find("does not exist"), std::string::npos) << e.what();
  e = ErrorOf([&] { WriteCamera(dir / "c.txt", SomeCamera(5)); });
  EXPECT_NE(e.message().find("unknown camera file extension"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace conetrack::io
