// Pinhole camera with OpenCV's lens distortion model.
//
// Conventions (as OpenCV's calibrateCamera and projectPoints):
//   x_in_cam = cam_from_world * x_in_world     (mm; +z forward, +x right, +y down)
//   (a, b)   = (x / z, y / z)                  normalised coordinates
//   (a', b') = distortion of (a, b) with coefficients (k1, k2, p1, p2[, k3[, k4, k5, k6]])
//   u = fx a' + cx,  v = fy b' + cy           pixels; (0, 0) is the centre of the
//                                              top-left pixel, u right, v down.
// Distortion: r^2 = a^2 + b^2,
//   a' = a (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6)
//        + 2 p1 a b + p2 (r^2 + 2 a^2),
//   b' = b (same radial factor) + p1 (r^2 + 2 b^2) + 2 p2 a b.
// Thin-prism and tilt coefficients (12 or 14 values) are not supported.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace conetrack::camera {

class Camera {
 public:
  Camera() = default;
  // `distortion` has 0, 4, 5 or 8 coefficients. Throws InputError on a
  // non-positive size or focal length or an unsupported coefficient count,
  // non-finite values, a camera matrix not of the form [fx 0 cx; 0 fy cy;
  // 0 0 1] (OpenCV's projectPoints ignores skew, so it is refused), or a
  // cam_from_world whose linear part is not a rotation.
  Camera(int width, int height, const Eigen::Matrix3d& camera_matrix,
         const Eigen::VectorXd& distortion,
         const Eigen::Isometry3d& cam_from_world = Eigen::Isometry3d::Identity());

  // The documented default for uncalibrated archival video: no distortion,
  // principal point at the image centre ((w - 1) / 2, (h - 1) / 2), square
  // pixels, fx = fy = (w / 2) / tan(horizontal_fov / 2). 50 degrees is the
  // horizontal field of view of a 38 mm-equivalent lens, a typical camcorder
  // setting; an error of 10 degrees scales depth by about 20%. Throws
  // InputError unless 0 < horizontal_fov_rad < pi and the size is positive.
  static Camera FromFieldOfView(int width, int height, double horizontal_fov_rad,
                                const Eigen::Isometry3d& cam_from_world = Eigen::Isometry3d::Identity());

  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Matrix3d& camera_matrix() const { return K_; }
  double fx() const { return K_(0, 0); }
  double fy() const { return K_(1, 1); }
  double cx() const { return K_(0, 2); }
  double cy() const { return K_(1, 2); }
  const Eigen::VectorXd& distortion() const { return distortion_; }  // size 8 internally, zero-padded
  int num_distortion_coefficients() const { return num_coefficients_; }  // as given: 0, 4, 5 or 8
  bool has_distortion() const { return has_distortion_; }
  const Eigen::Isometry3d& cam_from_world() const { return cam_from_world_; }
  void set_cam_from_world(const Eigen::Isometry3d& cam_from_world);  // validated as above
  Eigen::Vector3d center_in_world() const { return world_from_cam_.translation(); }  // mm

  // Pixel of a point in the camera frame; z must be > 0 (not checked).
  // Inline without distortion (the particle loop projects a few points per
  // cone): the same operations as with it, Distort being the identity.
  Eigen::Vector2d ProjectFromCam(const Eigen::Vector3d& x_in_cam) const {
    const double inv_z = 1.0 / x_in_cam.z();
    const Eigen::Vector2d normalized(x_in_cam.x() * inv_z, x_in_cam.y() * inv_z);
    return PixelOfDistorted(has_distortion_ ? Distort(normalized) : normalized);
  }
  // The same, and its Jacobian d pixel / d x_in_cam (px / mm) when the
  // pointer is non-null: diag(fx, fy) * DistortJacobian(a, b) *
  // [1/z 0 -x/z^2; 0 1/z -y/z^2].
  Eigen::Vector2d ProjectFromCam(const Eigen::Vector3d& x_in_cam,
                                 Eigen::Matrix<double, 2, 3>* d_pixel_d_x_in_cam) const;
  // Pixel of a world point; false (pixel untouched) if it is not in front of
  // the camera (z <= kMinDepth).
  bool Project(const Eigen::Vector3d& x_in_world, Eigen::Vector2d* pixel) const;
  // Normalised (a, b) -> distorted (a', b').
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const;
  // d (a', b') / d (a, b), analytic (identity without distortion).
  Eigen::Matrix2d DistortJacobian(const Eigen::Vector2d& normalized) const;
  // Pixel -> undistorted normalised coordinates (iterative inverse of Distort):
  // the fixed-point iteration of cv::undistortPoints,
  //   x <- (x0 - tangential(x)) / radial(x),
  // run to a residual |Distort(x) - x0| < 1e-12 (about 1e-9 px), finished by
  // Newton steps on Distort(x) = x0 where the fixed point has not converged
  // in 100 iterations (strong distortion: it diverges where k1 r^2 > 1, for
  // example). Where Distort is not invertible (far outside the calibrated
  // field) the result is the best estimate found.
  Eigen::Vector2d UndistortPixel(const Eigen::Vector2d& pixel) const;
  // Unit direction, in the world, of the ray from the centre through `pixel`.
  Eigen::Vector3d RayInWorld(const Eigen::Vector2d& pixel) const;
  // True if `pixel` lies on the image, i.e. in [-0.5, width - 0.5] x
  // [-0.5, height - 0.5] shrunk by `margin` px on every side (pixel (0, 0)
  // covers [-0.5, 0.5]^2). margin = 0.5 keeps bilinear interpolation in range.
  bool InImage(const Eigen::Vector2d& pixel, double margin = 0.0) const;

  static constexpr double kMinDepth = 1.0;  // mm

 private:
  // K (a', b', 1) for distorted normalised coordinates (a', b').
  Eigen::Vector2d PixelOfDistorted(const Eigen::Vector2d& distorted) const {
    return {K_(0, 0) * distorted.x() + K_(0, 2), K_(1, 1) * distorted.y() + K_(1, 2)};
  }

  int width_ = 0;
  int height_ = 0;
  Eigen::Matrix3d K_ = Eigen::Matrix3d::Identity();
  Eigen::VectorXd distortion_ = Eigen::VectorXd::Zero(8);
  int num_coefficients_ = 0;
  bool has_distortion_ = false;
  Eigen::Isometry3d cam_from_world_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d world_from_cam_ = Eigen::Isometry3d::Identity();
};

// A camera at `eye` (world, mm) looking at `target`, with `up` (world) pointing
// up in the image; for placing synthetic cameras. Returns cam_from_world.
// Throws InputError if eye == target or `up` is zero or parallel to the
// viewing direction.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

}  // namespace conetrack::camera
