#include "conetrack/core/math.h"

#include <cmath>
#include <limits>

namespace conetrack {

double LogSumExp(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() == 0) return -std::numeric_limits<double>::infinity();
  if (x.hasNaN()) return std::numeric_limits<double>::quiet_NaN();
  const double m = x.maxCoeff();
  if (!std::isfinite(m)) return m;  // all -inf, or some +inf
  return m + std::log((x.array() - m).exp().sum());
}

}  // namespace conetrack
