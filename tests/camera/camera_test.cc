#include "conetrack/camera/camera.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/random.h"
#include "conetrack/core/rotation.h"

namespace conetrack::camera {
namespace {

// Moderate distortion with `n` coefficients, of the size real lenses show.
Eigen::VectorXd RandomDistortion(Rng& rng, int n) {
  Eigen::VectorXd d(n);
  if (n == 0) return d;
  d[0] = rng.Uniform(-0.3, 0.3);                // k1
  d[1] = rng.Uniform(-0.1, 0.1);                // k2
  d[2] = rng.Uniform(-0.01, 0.01);              // p1
  d[3] = rng.Uniform(-0.01, 0.01);              // p2
  if (n >= 5) d[4] = rng.Uniform(-0.05, 0.05);  // k3
  if (n == 8) {
    d[5] = rng.Uniform(-0.2, 0.2);    // k4
    d[6] = rng.Uniform(-0.05, 0.05);  // k5
    d[7] = rng.Uniform(-0.02, 0.02);  // k6
  }
  return d;
}

Eigen::Isometry3d RandomPose(Rng& rng) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = SO3Exp(Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()));
  t.translation() =
      Eigen::Vector3d(rng.Uniform(-2000, 2000), rng.Uniform(-2000, 2000), rng.Uniform(-2000, 2000));
  return t;
}

Camera RandomCamera(Rng& rng, int num_coefficients) {
  const int width = rng.UniformInt(320, 1920);
  const int height = rng.UniformInt(240, 1080);
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  K(0, 0) = rng.Uniform(300, 1500);
  K(1, 1) = K(0, 0) * rng.Uniform(0.9, 1.1);
  K(0, 2) = 0.5 * width + rng.Uniform(-30, 30);
  K(1, 2) = 0.5 * height + rng.Uniform(-30, 30);
  return Camera(width, height, K, RandomDistortion(rng, num_coefficients), RandomPose(rng));
}

// A world point whose normalised coordinates lie in [-0.6, 0.6]^2 (where
// moderate distortion is monotone) at 500..8000 mm depth.
Eigen::Vector3d RandomVisiblePoint(Rng& rng, const Camera& camera) {
  const double z = rng.Uniform(500, 8000);
  const Eigen::Vector3d x_in_cam(rng.Uniform(-0.6, 0.6) * z, rng.Uniform(-0.6, 0.6) * z, z);
  return camera.cam_from_world().inverse() * x_in_cam;
}

class CameraDistortion : public ::testing::TestWithParam<int> {};

TEST_P(CameraDistortion, ProjectMatchesOpenCvProjectPoints) {
  const int num_coefficients = GetParam();
  Rng rng(10, num_coefficients);
  double max_error_px = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Camera camera = RandomCamera(rng, num_coefficients);
    EXPECT_EQ(camera.num_distortion_coefficients(), num_coefficients);
    EXPECT_EQ(camera.has_distortion(), num_coefficients > 0);
    std::vector<cv::Point3d> object;
    std::vector<Eigen::Vector2d> ours;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d x = RandomVisiblePoint(rng, camera);
      Eigen::Vector2d pixel;
      ASSERT_TRUE(camera.Project(x, &pixel));
      object.emplace_back(x.x(), x.y(), x.z());
      ours.push_back(pixel);
    }
    const Eigen::Matrix3d R = camera.cam_from_world().linear();
    const Eigen::Vector3d w = SO3Log(R);
    const Eigen::Vector3d t = camera.cam_from_world().translation();
    cv::Mat rvec = (cv::Mat_<double>(3, 1) << w.x(), w.y(), w.z());
    cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
    cv::Mat K(3, 3, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) K.at<double>(r, c) = camera.camera_matrix()(r, c);
    cv::Mat dist(1, num_coefficients, CV_64F);
    for (int i = 0; i < num_coefficients; ++i) dist.at<double>(0, i) = camera.distortion()[i];
    std::vector<cv::Point2d> expected;
    cv::projectPoints(object, rvec, tvec, K, num_coefficients > 0 ? dist : cv::Mat(), expected);
    for (size_t i = 0; i < ours.size(); ++i) {
      const double error = std::hypot(ours[i].x() - expected[i].x, ours[i].y() - expected[i].y);
      max_error_px = std::max(max_error_px, error);
    }
  }
  EXPECT_LT(max_error_px, 1e-6);
  RecordProperty("max_error_px", fmt::format("{:.3e}", max_error_px));
}

TEST_P(CameraDistortion, UndistortPixelInvertsDistort) {
  const int num_coefficients = GetParam();
  Rng rng(11, num_coefficients);
  double max_reprojection_px = 0.0;
  double max_normalised = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Camera camera = RandomCamera(rng, num_coefficients);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector2d ab(rng.Uniform(-0.6, 0.6), rng.Uniform(-0.6, 0.6));
      const Eigen::Vector2d distorted = camera.Distort(ab);
      const Eigen::Vector2d pixel(camera.fx() * distorted.x() + camera.cx(),
                                  camera.fy() * distorted.y() + camera.cy());
      const Eigen::Vector2d back = camera.UndistortPixel(pixel);
      max_normalised = std::max(max_normalised, (back - ab).norm());
      const Eigen::Vector2d reprojected =
          camera.ProjectFromCam(Eigen::Vector3d(back.x(), back.y(), 1));
      max_reprojection_px = std::max(max_reprojection_px, (reprojected - pixel).norm());
    }
  }
  EXPECT_LT(max_reprojection_px, 1e-6);
  EXPECT_LT(max_normalised, 1e-8);
  RecordProperty("max_reprojection_px", fmt::format("{:.3e}", max_reprojection_px));
}

TEST_P(CameraDistortion, UndistortPixelAgreesWithIteratedOpenCvUndistortPoints) {
  const int num_coefficients = GetParam();
  Rng rng(12, num_coefficients);
  const Camera camera = RandomCamera(rng, num_coefficients);
  cv::Mat K(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = camera.camera_matrix()(r, c);
  cv::Mat dist(1, std::max(num_coefficients, 4), CV_64F, cv::Scalar(0));
  for (int i = 0; i < num_coefficients; ++i) dist.at<double>(0, i) = camera.distortion()[i];
  std::vector<cv::Point2d> pixels;
  for (int i = 0; i < 100; ++i) {
    pixels.emplace_back(rng.Uniform(0.3, 0.7) * camera.width(),
                        rng.Uniform(0.3, 0.7) * camera.height());
  }
  std::vector<cv::Point2d> expected;
  cv::undistortPoints(pixels, expected, K, dist, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT, 200, 0));
  for (size_t i = 0; i < pixels.size(); ++i) {
    const Eigen::Vector2d ours = camera.UndistortPixel({pixels[i].x, pixels[i].y});
    EXPECT_NEAR(ours.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(ours.y(), expected[i].y, 1e-9);
  }
}

TEST_P(CameraDistortion, RayInWorldPassesThroughTheProjectedPoint) {
  const int num_coefficients = GetParam();
  Rng rng(13, num_coefficients);
  double max_distance_mm = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    const Camera camera = RandomCamera(rng, num_coefficients);
    for (int i = 0; i < 100; ++i) {
      const Eigen::Vector3d x = RandomVisiblePoint(rng, camera);
      Eigen::Vector2d pixel;
      ASSERT_TRUE(camera.Project(x, &pixel));
      const Eigen::Vector3d ray = camera.RayInWorld(pixel);
      EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
      const Eigen::Vector3d to_x = x - camera.center_in_world();
      EXPECT_GT(ray.dot(to_x), 0.0);  // forwards, not backwards
      max_distance_mm = std::max(max_distance_mm, (to_x - ray.dot(to_x) * ray).norm());
    }
  }
  // 8 m away, 1e-9 normalised units are 8e-6 mm.
  EXPECT_LT(max_distance_mm, 1e-4);
}

TEST_P(CameraDistortion, ProjectionJacobianMatchesFiniteDifferences) {
  const int num_coefficients = GetParam();
  Rng rng(14, num_coefficients);
  for (int trial = 0; trial < 10; ++trial) {
    const Camera camera = RandomCamera(rng, num_coefficients);
    const Eigen::Vector3d x_in_cam = camera.cam_from_world() * RandomVisiblePoint(rng, camera);
    Eigen::Matrix<double, 2, 3> J;
    const Eigen::Vector2d pixel = camera.ProjectFromCam(x_in_cam, &J);
    EXPECT_LT((pixel - camera.ProjectFromCam(x_in_cam)).norm(), 1e-12);
    const double h = 1e-3;  // mm
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d dx = Eigen::Vector3d::Unit(c) * h;
      const Eigen::Vector2d numeric =
          (camera.ProjectFromCam(x_in_cam + dx) - camera.ProjectFromCam(x_in_cam - dx)) / (2 * h);
      EXPECT_LT((numeric - J.col(c)).norm(), 1e-6 * (1.0 + J.col(c).norm())) << "column " << c;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Coefficients, CameraDistortion, ::testing::Values(0, 4, 5, 8));

// Strong distortion: barrel (k1 = -0.45, where the fixed point contracts
// slowly) and pincushion (k1 = 1.2, where k1 r^2 > 1 makes the fixed point
// x <- x0 / radial(x) diverge, so Newton has to finish the job).
TEST(Camera, UndistortPixelConvergesUnderStrongDistortion) {
  Eigen::Matrix3d K;
  K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  Eigen::VectorXd barrel(5), pincushion(4);
  barrel << -0.45, 0.2, 0.001, -0.002, -0.04;
  pincushion << 1.2, 0.0, 0.0, 0.0;
  for (const Eigen::VectorXd& d : {barrel, pincushion}) {
    const Camera camera(640, 480, K, d);
    double worst_px = 0.0;
    for (double a = -0.9; a <= 0.9; a += 0.05) {
      for (double b = -0.7; b <= 0.7; b += 0.05) {
        const Eigen::Vector2d pixel = camera.ProjectFromCam(Eigen::Vector3d(a, b, 1));
        const Eigen::Vector2d back = camera.UndistortPixel(pixel);
        worst_px = std::max(
            worst_px,
            (camera.ProjectFromCam(Eigen::Vector3d(back.x(), back.y(), 1)) - pixel).norm());
        EXPECT_LT((back - Eigen::Vector2d(a, b)).norm(), 1e-8) << d[0] << ": " << a << " " << b;
      }
    }
    EXPECT_LT(worst_px, 1e-6) << "k1 = " << d[0];
  }
}

TEST(Camera, FromFieldOfViewNumbers) {
  const Eigen::Isometry3d pose = LookAt({0, -5000, 1000}, {0, 0, 1000});
  const Camera camera = Camera::FromFieldOfView(640, 480, DegToRad(50), pose);
  // fx = 320 / tan(25 deg) = 320 / 0.4663077 = 686.2422...
  EXPECT_NEAR(camera.fx(), 686.242215, 1e-5);
  EXPECT_DOUBLE_EQ(camera.fy(), camera.fx());
  EXPECT_DOUBLE_EQ(camera.cx(), 319.5);
  EXPECT_DOUBLE_EQ(camera.cy(), 239.5);
  EXPECT_FALSE(camera.has_distortion());
  EXPECT_EQ(camera.num_distortion_coefficients(), 0);
  EXPECT_EQ(camera.distortion().size(), 8);
  // A point on the edge of the horizontal field projects to the image border
  // u = -0.5 or w - 0.5 (the principal point is at the pixel-grid centre).
  const double half = std::tan(DegToRad(25));
  const Eigen::Vector2d right = camera.ProjectFromCam(Eigen::Vector3d(half, 0, 1));
  const Eigen::Vector2d left = camera.ProjectFromCam(Eigen::Vector3d(-half, 0, 1));
  EXPECT_NEAR(right.x(), 639.5, 1e-9);
  EXPECT_NEAR(left.x(), -0.5, 1e-9);
  EXPECT_TRUE(camera.InImage(right, 0.0));
  EXPECT_FALSE(camera.InImage(right + Eigen::Vector2d(1e-6, 0), 0.0));
  EXPECT_FALSE(camera.InImage(right, 0.5));
  EXPECT_TRUE(camera.InImage({0.0, 0.0}, 0.5));
  EXPECT_TRUE(camera.InImage({639.0, 479.0}, 0.5));
  // The camera at (0, -5000, 1000) looking along +y: the target is the
  // principal point, world +x is image right and world +z image up.
  EXPECT_LT((camera.center_in_world() - Eigen::Vector3d(0, -5000, 1000)).norm(), 1e-9);
  Eigen::Vector2d pixel;
  ASSERT_TRUE(camera.Project({0, 0, 1000}, &pixel));
  EXPECT_LT((pixel - Eigen::Vector2d(319.5, 239.5)).norm(), 1e-9);
  ASSERT_TRUE(camera.Project({100, 0, 1000}, &pixel));
  EXPECT_NEAR(pixel.x(), 319.5 + camera.fx() * 100 / 5000, 1e-9);
  ASSERT_TRUE(camera.Project({0, 0, 1100}, &pixel));
  EXPECT_NEAR(pixel.y(), 239.5 - camera.fx() * 100 / 5000, 1e-9);
  EXPECT_FALSE(camera.Project({0, -5000.5, 1000}, &pixel));  // behind kMinDepth
  // The centre pixel's ray is the viewing direction.
  EXPECT_LT((camera.RayInWorld({319.5, 239.5}) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
}

TEST(Camera, LookAtIsARotationAndRejectsDegenerateInput) {
  Rng rng(15);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d eye(rng.Uniform(-3000, 3000), rng.Uniform(-3000, 3000),
                              rng.Uniform(0, 2000));
    const Eigen::Vector3d target(rng.Uniform(-500, 500), rng.Uniform(-500, 500),
                                 rng.Uniform(0, 2000));
    const Eigen::Isometry3d cam_from_world = LookAt(eye, target);
    const Eigen::Matrix3d R = cam_from_world.linear();
    EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    const Eigen::Vector3d target_in_cam = cam_from_world * target;
    EXPECT_NEAR(target_in_cam.x(), 0.0, 1e-9);
    EXPECT_NEAR(target_in_cam.y(), 0.0, 1e-9);
    EXPECT_NEAR(target_in_cam.z(), (target - eye).norm(), 1e-9);
    // World up projects upwards (negative camera y).
    EXPECT_LT((R * Eigen::Vector3d::UnitZ()).y(), 0.0);
  }
  EXPECT_THROW(LookAt({1, 2, 3}, {1, 2, 3}), InputError);
  EXPECT_THROW(LookAt({0, 0, 0}, {0, 0, 10}), InputError);  // up parallel to the view
  EXPECT_THROW(LookAt({0, 0, 0}, {0, 10, 0}, Eigen::Vector3d::Zero()), InputError);
}

TEST(Camera, BadConstructionThrowsInputError) {
  Eigen::Matrix3d K;
  K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  const Eigen::VectorXd none;
  EXPECT_NO_THROW(Camera(640, 480, K, none));
  EXPECT_THROW(Camera(0, 480, K, none), InputError);
  EXPECT_THROW(Camera(640, -1, K, none), InputError);
  Eigen::Matrix3d bad = K;
  bad(0, 0) = 0;
  EXPECT_THROW(Camera(640, 480, bad, none), InputError);
  bad = K;
  bad(1, 1) = -500;
  EXPECT_THROW(Camera(640, 480, bad, none), InputError);
  bad = K;
  bad(0, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Camera(640, 480, bad, none), InputError);
  bad = K;
  bad(0, 1) = 1.0;  // skew
  EXPECT_THROW(Camera(640, 480, bad, none), InputError);
  bad = K;
  bad(2, 2) = 2.0;
  EXPECT_THROW(Camera(640, 480, bad, none), InputError);
  for (int n : {1, 2, 3, 6, 7, 9, 12, 14}) {
    EXPECT_THROW(Camera(640, 480, K, Eigen::VectorXd::Zero(n)), InputError) << n << " coefficients";
  }
  for (int n : {4, 5, 8}) EXPECT_NO_THROW(Camera(640, 480, K, Eigen::VectorXd::Zero(n)));
  Eigen::VectorXd inf = Eigen::VectorXd::Zero(5);
  inf[2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Camera(640, 480, K, inf), InputError);
  Eigen::Isometry3d not_rigid = Eigen::Isometry3d::Identity();
  not_rigid.linear() *= 2.0;
  EXPECT_THROW(Camera(640, 480, K, none, not_rigid), InputError);
  Eigen::Isometry3d mirror = Eigen::Isometry3d::Identity();
  mirror.linear()(0, 0) = -1.0;
  EXPECT_THROW(Camera(640, 480, K, none, mirror), InputError);
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Camera(640, 480, K, none, nan_pose), InputError);
  Camera camera(640, 480, K, none);
  EXPECT_THROW(camera.set_cam_from_world(not_rigid), InputError);
  EXPECT_THROW(Camera::FromFieldOfView(640, 480, 0.0), InputError);
  EXPECT_THROW(Camera::FromFieldOfView(640, 480, kPi), InputError);
  EXPECT_THROW(Camera::FromFieldOfView(640, 480, std::numeric_limits<double>::quiet_NaN()),
               InputError);
  EXPECT_THROW(Camera::FromFieldOfView(0, 480, 1.0), InputError);
  try {
    Camera(640, 480, K, Eigen::VectorXd::Zero(6));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("0, 4, 5 or 8"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 6"), std::string::npos) << e.what();
  }
}

TEST(Camera, ZeroCoefficientsGiveNoDistortionAndPadding) {
  Eigen::Matrix3d K;
  K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  const Camera zero(640, 480, K, Eigen::VectorXd::Zero(5));
  EXPECT_FALSE(zero.has_distortion());
  EXPECT_EQ(zero.num_distortion_coefficients(), 5);
  Eigen::VectorXd d(4);
  d << 0.1, 0.01, 0.001, 0.002;
  const Camera four(640, 480, K, d);
  EXPECT_TRUE(four.has_distortion());
  ASSERT_EQ(four.distortion().size(), 8);
  EXPECT_EQ(four.distortion().head(4), d);
  EXPECT_TRUE(four.distortion().tail(4).isZero());
}

TEST(Camera, SetCamFromWorldMovesTheCentre) {
  Camera camera = Camera::FromFieldOfView(640, 480, 1.0);
  Rng rng(16);
  const Eigen::Isometry3d pose = RandomPose(rng);
  camera.set_cam_from_world(pose);
  EXPECT_LT((pose * camera.center_in_world()).norm(), 1e-9);
  EXPECT_TRUE(camera.cam_from_world().isApprox(pose));
}

}  // namespace
}  // namespace conetrack::camera
