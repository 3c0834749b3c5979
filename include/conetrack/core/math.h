// Small numeric helpers.
#pragma once

#include <Eigen/Core>

namespace conetrack {

// log(sum exp(x_i)), stable for large |x_i|. Returns -inf for an empty vector
// or one whose entries are all -inf; NaN if any entry is NaN.
double LogSumExp(const Eigen::Ref<const Eigen::VectorXd>& x);

constexpr double kPi = 3.14159265358979323846;
constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace conetrack
