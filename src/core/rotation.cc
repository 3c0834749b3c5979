#include "conetrack/core/rotation.h"

#include <Eigen/SVD>
#include <cmath>

#include "conetrack/core/error.h"

namespace conetrack {
namespace {

Eigen::Matrix3d AxisRotation(char axis, double angle) {
  switch (axis) {
    case 'X': case 'x': return AxisAngle(Eigen::Vector3d::UnitX(), angle);
    case 'Y': case 'y': return AxisAngle(Eigen::Vector3d::UnitY(), angle);
    case 'Z': case 'z': return AxisAngle(Eigen::Vector3d::UnitZ(), angle);
    default: CONETRACK_CHECK(false, "unknown rotation axis '{}'", axis);
  }
  return Eigen::Matrix3d::Identity();
}

int AxisIndex(char axis) {
  switch (axis) {
    case 'X': case 'x': return 0;
    case 'Y': case 'y': return 1;
    case 'Z': case 'z': return 2;
  }
  CONETRACK_CHECK(false, "unknown rotation axis '{}'", axis);
  return -1;
}

}  // namespace

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

Eigen::Matrix3d SO3Exp(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const Eigen::Matrix3d W = Hat(w);
  double a, b;  // sin(t)/t and (1 - cos(t))/t^2
  if (theta2 < 1e-10) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

Eigen::Vector3d SO3Log(const Eigen::Matrix3d& R) {
  const double cos_theta = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  const Eigen::Vector3d v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  if (cos_theta > 1.0 - 1e-8) return 0.5 * (1.0 + (1.0 - cos_theta) / 3.0) * v;  // near identity
  const double theta = std::acos(cos_theta);
  if (cos_theta > -0.99) return theta / (2.0 * std::sin(theta)) * v;
  // Near pi: the axis is the column of R + I of largest norm (R = 2aa^T - I at pi),
  // its sign fixed by the antisymmetric part.
  const Eigen::Matrix3d S = (R + R.transpose()) / 2.0 - cos_theta * Eigen::Matrix3d::Identity();
  int k;
  S.diagonal().maxCoeff(&k);
  Eigen::Vector3d axis = S.col(k) / std::sqrt(std::max(S(k, k), 1e-300));
  axis.normalize();
  if (axis.dot(v) < 0) axis = -axis;
  // Refine the angle with the full atan2 for accuracy.
  const double sin_theta = 0.5 * v.dot(axis);
  return std::atan2(sin_theta, cos_theta) * axis;
}

Eigen::Matrix3d AxisAngle(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Eigen::Matrix3d EulerToMatrix(const Eigen::Vector3d& angles, std::string_view order) {
  CONETRACK_CHECK(order.size() == 3, "Euler order must have 3 axes, got '{}'", order);
  return AxisRotation(order[0], angles[0]) * AxisRotation(order[1], angles[1]) *
         AxisRotation(order[2], angles[2]);
}

Eigen::Vector3d MatrixToEuler(const Eigen::Matrix3d& R, std::string_view order) {
  CONETRACK_CHECK(order.size() == 3, "Euler order must have 3 axes, got '{}'", order);
  const int i = AxisIndex(order[0]), j = AxisIndex(order[1]), k = AxisIndex(order[2]);
  CONETRACK_CHECK(i != j && j != k && i != k, "Euler order '{}' needs three distinct axes", order);
  // Tait-Bryan R = R_i(a) R_j(b) R_k(c); parity s = +1 for cyclic (i, j, k).
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double sb = std::clamp(s * R(i, k), -1.0, 1.0);
  const double b = std::asin(sb);
  double a, c;
  if (std::abs(sb) < 1.0 - 1e-12) {
    a = std::atan2(-s * R(j, k), R(k, k));
    c = std::atan2(-s * R(i, j), R(i, i));
  } else {  // gimbal lock: only a +- c is determined; put it all in a
    c = 0.0;
    a = std::atan2(s * R(k, j), R(j, j));
  }
  return {a, b, c};
}

Eigen::Matrix3d ChordalMean(const Eigen::Matrix3d* rotations, const double* weights, int n) {
  CONETRACK_CHECK(n > 0, "ChordalMean of no rotations");
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    sum += weights[i] * rotations[i];
    total += weights[i];
  }
  CONETRACK_CHECK(total > 0, "ChordalMean weights sum to {}", total);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

}  // namespace conetrack
