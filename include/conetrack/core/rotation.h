// Small rotation helpers on SO(3).
//
// Exp/Log follow the usual closed forms (Rodrigues; e.g. Sola, Deray &
// Atchuthan, "A micro Lie theory for state estimation in robotics", 2018,
// Eqs. (143) and (145)), with Taylor expansions near the identity and a
// dedicated branch near angle pi where the closed-form Log is ill-conditioned.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string_view>

namespace conetrack {

// [w]_x, the skew-symmetric matrix with Hat(w) * v = w.cross(v).
Eigen::Matrix3d Hat(const Eigen::Vector3d& w);

// Rotation matrix of the rotation vector w (axis * angle, radians).
Eigen::Matrix3d SO3Exp(const Eigen::Vector3d& w);

// Rotation vector of R, with angle in [0, pi].
Eigen::Vector3d SO3Log(const Eigen::Matrix3d& R);

// Rotation about a unit axis by angle (radians).
Eigen::Matrix3d AxisAngle(const Eigen::Vector3d& axis, double angle);

// Euler angles applied about the fixed sequence `order` of intrinsic axes, e.g.
// order "ZXY" gives R = Rz(a0) * Rx(a1) * Ry(a2) (the BVH convention: the
// listed channel order, column vectors). Radians.
Eigen::Matrix3d EulerToMatrix(const Eigen::Vector3d& angles, std::string_view order);

// Inverse of EulerToMatrix for a proper order of three distinct axes. Returns
// one of the two solutions, with the middle angle in [-pi/2, pi/2].
Eigen::Vector3d MatrixToEuler(const Eigen::Matrix3d& R, std::string_view order);

// Mean of rotations in the chordal (Frobenius) sense, weighted: the projection
// of sum w_i R_i onto SO(3) (Hartley et al., "Rotation averaging", IJCV 2013,
// Sec. 5.1). Weights need not be normalised; they must be >= 0 with a positive sum.
Eigen::Matrix3d ChordalMean(const Eigen::Matrix3d* rotations, const double* weights, int n);

}  // namespace conetrack
