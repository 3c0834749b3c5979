#include "conetrack/camera/camera.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"

namespace conetrack::camera {
namespace {

// Numerator and denominator of OpenCV's rational radial factor at r^2:
// (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6), with the
// coefficients in distortion order (k1, k2, p1, p2, k3, k4, k5, k6).
struct RationalRadial {
  double num;
  double den;
};
inline RationalRadial RadialFactor(const double* d, double r2) {
  const double r4 = r2 * r2;
  const double r6 = r4 * r2;
  return {1.0 + d[0] * r2 + d[1] * r4 + d[4] * r6, 1.0 + d[5] * r2 + d[6] * r4 + d[7] * r6};
}

// Fixed-point iterations of UndistortPixel before it falls back to Newton.
constexpr int kMaxFixedPointIterations = 100;
constexpr int kMaxNewtonIterations = 20;
// Convergence threshold on the reprojection residual, in normalised units
// (1e-12 is ~1e-9 px for focal lengths up to 1000 px).
constexpr double kUndistortTolerance = 1e-12;

bool AllFinite(const Eigen::Isometry3d& t) { return t.matrix().allFinite(); }

void CheckRigid(const Eigen::Isometry3d& cam_from_world) {
  if (!AllFinite(cam_from_world)) {
    throw InputError("camera: cam_from_world has non-finite entries");
  }
  const Eigen::Matrix3d R = cam_from_world.linear();
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > 1e-6 || R.determinant() < 0.0) {
    throw InputError(fmt::format(
        "camera: cam_from_world must be a rotation and a translation (|R^T R - I| = {:.3g}, "
        "det R = {:.6f})",
        orthogonality, R.determinant()));
  }
}

}  // namespace

Camera::Camera(int width, int height, const Eigen::Matrix3d& camera_matrix,
               const Eigen::VectorXd& distortion, const Eigen::Isometry3d& cam_from_world) {
  if (width <= 0 || height <= 0) {
    throw InputError(
        fmt::format("camera: image size must be positive (got {} x {})", width, height));
  }
  if (!camera_matrix.allFinite()) {
    throw InputError("camera: camera matrix has non-finite entries");
  }
  const Eigen::Matrix3d& K = camera_matrix;
  if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0)) {
    throw InputError(
        fmt::format("camera: focal lengths must be > 0 (got fx = {}, fy = {})", K(0, 0), K(1, 1)));
  }
  if (K(0, 1) != 0.0 || K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    throw InputError(fmt::format(
        "camera: camera matrix must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew); got "
        "[{} {} {}; {} {} {}; {} {} {}]",
        K(0, 0), K(0, 1), K(0, 2), K(1, 0), K(1, 1), K(1, 2), K(2, 0), K(2, 1), K(2, 2)));
  }
  const int n = static_cast<int>(distortion.size());
  if (n != 0 && n != 4 && n != 5 && n != 8) {
    throw InputError(fmt::format(
        "camera: distortion must have 0, 4, 5 or 8 coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6]]), "
        "got {}",
        n));
  }
  if (!distortion.allFinite()) {
    throw InputError("camera: distortion coefficients must be finite");
  }
  CheckRigid(cam_from_world);

  width_ = width;
  height_ = height;
  K_ = camera_matrix;
  distortion_ = Eigen::VectorXd::Zero(8);
  distortion_.head(n) = distortion;
  num_coefficients_ = n;
  has_distortion_ = (distortion_.array() != 0.0).any();
  cam_from_world_ = cam_from_world;
  world_from_cam_ = cam_from_world.inverse(Eigen::Isometry);
}

Camera Camera::FromFieldOfView(int width, int height, double horizontal_fov_rad,
                               const Eigen::Isometry3d& cam_from_world) {
  if (!(horizontal_fov_rad > 0.0) || !(horizontal_fov_rad < kPi)) {
    throw InputError(
        fmt::format("camera: horizontal field of view must be in (0, pi) radians (got {})",
                    horizontal_fov_rad));
  }
  if (width <= 0 || height <= 0) {
    throw InputError(
        fmt::format("camera: image size must be positive (got {} x {})", width, height));
  }
  const double f = 0.5 * width / std::tan(0.5 * horizontal_fov_rad);
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  K(0, 0) = f;
  K(1, 1) = f;
  K(0, 2) = 0.5 * (width - 1);
  K(1, 2) = 0.5 * (height - 1);
  return Camera(width, height, K, Eigen::VectorXd(), cam_from_world);
}

void Camera::set_cam_from_world(const Eigen::Isometry3d& cam_from_world) {
  CheckRigid(cam_from_world);
  cam_from_world_ = cam_from_world;
  world_from_cam_ = cam_from_world.inverse(Eigen::Isometry);
}

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& normalized) const {
  if (!has_distortion_) return normalized;
  const double* d = distortion_.data();
  const double a = normalized.x();
  const double b = normalized.y();
  const double r2 = a * a + b * b;
  const RationalRadial rr = RadialFactor(d, r2);
  const double radial = rr.num / rr.den;
  return {a * radial + 2.0 * d[2] * a * b + d[3] * (r2 + 2.0 * a * a),
          b * radial + d[2] * (r2 + 2.0 * b * b) + 2.0 * d[3] * a * b};
}

Eigen::Matrix2d Camera::DistortJacobian(const Eigen::Vector2d& normalized) const {
  if (!has_distortion_) return Eigen::Matrix2d::Identity();
  const double* d = distortion_.data();
  const double a = normalized.x();
  const double b = normalized.y();
  const double r2 = a * a + b * b;
  const RationalRadial rr = RadialFactor(d, r2);
  const double r4 = r2 * r2;
  const double dnum = d[0] + 2.0 * d[1] * r2 + 3.0 * d[4] * r4;
  const double dden = d[5] + 2.0 * d[6] * r2 + 3.0 * d[7] * r4;
  const double radial = rr.num / rr.den;
  const double dradial = (dnum * rr.den - rr.num * dden) / (rr.den * rr.den);  // d radial / d r^2
  const double p1 = d[2];
  const double p2 = d[3];
  const double cross = 2.0 * a * b * dradial + 2.0 * p1 * a + 2.0 * p2 * b;
  Eigen::Matrix2d J;
  J << radial + 2.0 * a * a * dradial + 2.0 * p1 * b + 6.0 * p2 * a, cross,  //
      cross, radial + 2.0 * b * b * dradial + 6.0 * p1 * b + 2.0 * p2 * a;
  return J;
}

Eigen::Vector2d Camera::ProjectFromCam(const Eigen::Vector3d& x_in_cam,
                                       Eigen::Matrix<double, 2, 3>* d_pixel_d_x_in_cam) const {
  const double inv_z = 1.0 / x_in_cam.z();
  const Eigen::Vector2d normalized(x_in_cam.x() * inv_z, x_in_cam.y() * inv_z);
  const Eigen::Vector2d distorted = Distort(normalized);
  if (d_pixel_d_x_in_cam != nullptr) {
    Eigen::Matrix<double, 2, 3> d_normalized;
    d_normalized << inv_z, 0.0, -normalized.x() * inv_z,  //
        0.0, inv_z, -normalized.y() * inv_z;
    const Eigen::Matrix2d J = DistortJacobian(normalized);
    *d_pixel_d_x_in_cam = Eigen::Vector2d(K_(0, 0), K_(1, 1)).asDiagonal() * J * d_normalized;
  }
  return PixelOfDistorted(distorted);
}

bool Camera::Project(const Eigen::Vector3d& x_in_world, Eigen::Vector2d* pixel) const {
  const Eigen::Vector3d x_in_cam = cam_from_world_ * x_in_world;
  if (!(x_in_cam.z() > kMinDepth)) return false;
  *pixel = ProjectFromCam(x_in_cam);
  return true;
}

Eigen::Vector2d Camera::UndistortPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d target((pixel.x() - K_(0, 2)) / K_(0, 0),
                               (pixel.y() - K_(1, 2)) / K_(1, 1));
  if (!has_distortion_) return target;
  const double* d = distortion_.data();

  // Fixed-point iteration of cv::undistortPoints: x <- (x0 - tangential(x)) / radial(x).
  Eigen::Vector2d x = target;
  bool converged = false;
  for (int i = 0; i < kMaxFixedPointIterations; ++i) {
    const double r2 = x.squaredNorm();
    const double r4 = r2 * r2;
    const double r6 = r4 * r2;
    const double inv_radial =
        (1.0 + d[5] * r2 + d[6] * r4 + d[7] * r6) / (1.0 + d[0] * r2 + d[1] * r4 + d[4] * r6);
    if (!(inv_radial > 0.0)) break;  // outside the model's valid region
    const double dx = 2.0 * d[2] * x.x() * x.y() + d[3] * (r2 + 2.0 * x.x() * x.x());
    const double dy = d[2] * (r2 + 2.0 * x.y() * x.y()) + 2.0 * d[3] * x.x() * x.y();
    const Eigen::Vector2d next((target.x() - dx) * inv_radial, (target.y() - dy) * inv_radial);
    if (!next.allFinite()) break;
    x = next;
    if ((Distort(x) - target).squaredNorm() < kUndistortTolerance * kUndistortTolerance) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    // Strong distortion, where the fixed point converges slowly or not at
    // all: Newton's method on Distort(x) = x0 from the best estimate so far.
    if (!x.allFinite()) x = target;
    for (int i = 0; i < kMaxNewtonIterations; ++i) {
      const Eigen::Vector2d residual = Distort(x) - target;
      if (residual.squaredNorm() < kUndistortTolerance * kUndistortTolerance) break;
      const Eigen::Matrix2d J = DistortJacobian(x);
      if (!(std::abs(J.determinant()) > 1e-12)) break;
      x -= J.inverse() * residual;
    }
  }
  return x;
}

Eigen::Vector3d Camera::RayInWorld(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d ab = UndistortPixel(pixel);
  return (world_from_cam_.linear() * Eigen::Vector3d(ab.x(), ab.y(), 1.0)).normalized();
}

bool Camera::InImage(const Eigen::Vector2d& pixel, double margin) const {
  return pixel.x() >= -0.5 + margin && pixel.x() <= width_ - 0.5 - margin &&
         pixel.y() >= -0.5 + margin && pixel.y() <= height_ - 0.5 - margin;
}

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up) {
  if (!eye.allFinite() || !target.allFinite() || !up.allFinite()) {
    throw InputError("LookAt: eye, target and up must be finite");
  }
  const Eigen::Vector3d forward = target - eye;
  if (!(forward.norm() > 0.0)) {
    throw InputError("LookAt: eye and target coincide");
  }
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x_unnormalized = z.cross(up);
  if (!(x_unnormalized.norm() > 1e-9 * up.norm()) || !(up.norm() > 0.0)) {
    throw InputError("LookAt: `up` must be non-zero and not parallel to the viewing direction");
  }
  const Eigen::Vector3d x = x_unnormalized.normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  world_from_cam.linear().col(0) = x;
  world_from_cam.linear().col(1) = y;
  world_from_cam.linear().col(2) = z;
  world_from_cam.translation() = eye;
  return world_from_cam.inverse(Eigen::Isometry);
}

}  // namespace conetrack::camera
