#include "conetrack/filter/weights.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conetrack::filter {

NormalizedWeights NormalizeLogWeights(const Eigen::VectorXd& log_weights) {
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  const Eigen::Index n = log_weights.size();
  NormalizedWeights out;
  out.log_normalized.resize(n);
  // Pass 1: replace NaN and +inf by -inf, find the largest finite entry.
  double max = kNegInf;
  for (Eigen::Index i = 0; i < n; ++i) {
    double l = log_weights[i];
    if (std::isnan(l) || l == std::numeric_limits<double>::infinity()) {
      l = kNegInf;
      ++out.num_invalid;
    }
    out.log_normalized[i] = l;
    if (l > max) max = l;
  }
  if (max == kNegInf) {  // nothing finite (or n = 0)
    out.degenerate = true;
    out.log_evidence = kNegInf;
    if (n > 0) out.log_normalized.setConstant(-std::log(static_cast<double>(n)));
    return out;
  }
  // Pass 2: log-sum-exp about the maximum; the sum is >= 1 (the maximum's term).
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) sum += std::exp(out.log_normalized[i] - max);
  // log w~_i = (l_i - max) - log(sum): subtracting the offset first keeps the
  // precision of l_i - max (exact near the maximum), whereas l_i - log W would
  // lose it to the magnitude of l_i (an ulp of 1e4 is 2e-12). -inf stays -inf.
  const double log_sum_shifted = std::log(sum);
  out.log_evidence = max + log_sum_shifted;
  out.log_normalized.array() = (out.log_normalized.array() - max) - log_sum_shifted;
  return out;
}

Eigen::VectorXd NormalizedLinearWeights(const Eigen::VectorXd& log_weights) {
  return NormalizeLogWeights(log_weights).log_normalized.array().exp();
}

double EffectiveSampleSize(const Eigen::VectorXd& log_weights) {
  if (log_weights.size() == 0) return 0.0;
  const Eigen::VectorXd w = NormalizedLinearWeights(log_weights);
  // sum w^2 >= max(w)^2 > 0 and sum w = 1 up to rounding: 1 / sum w^2 is finite.
  const double ess = 1.0 / w.squaredNorm();
  // Rounding can put 1 / sum w^2 a few ulps outside [1, N].
  return std::clamp(ess, 1.0, static_cast<double>(log_weights.size()));
}

}  // namespace conetrack::filter
