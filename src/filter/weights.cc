#include "conetrack/filter/weights.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "conetrack/core/error.h"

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

namespace {

constexpr int kBisectionSteps = 40;
constexpr double kSmallestBeta = 1e-12;

// A bound on the relative error of both the fast ESS estimate below and
// EffectiveSampleSize, as estimates of the ESS of the exact real numbers
// lp_i + beta ll_i (beta <= 1), for n particles and M = max_i (|lp_i| +
// |ll_i|). Each exponent carries an absolute error of a few eps (|lp_i| +
// |ll_i| + max) (the rounding of beta ll_i, of the sum, of the shift by the
// maximum and, in EffectiveSampleSize, of the normalisation), exp a few
// ulps, each sum of n positive terms a relative n eps; the ESS, a ratio of
// such sums, at most a small multiple of the total. The bound taken is
// orders of magnitude above that: a wrong decision would need an error over
// 1e-9 of the ESS.
double EssErrorBound(Eigen::Index n, double m) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  return 1e-9 + 64.0 * eps * (static_cast<double>(n) + m);
}

// sum(e)^2 / sum(e^2) with e_i = exp(a_i - max a), a = lp + beta ll, clamped
// to [1, n] like EffectiveSampleSize: one exp per particle (Eigen's
// vectorised one) instead of EffectiveSampleSize's two and its
// normalisation. For finite inputs only.
double FastEss(const Eigen::VectorXd& log_prior, const Eigen::VectorXd& ll, double beta,
               Eigen::ArrayXd* scratch) {
  Eigen::ArrayXd& a = *scratch;
  a = log_prior.array() + beta * ll.array();
  a = (a - a.maxCoeff()).exp();
  const double s1 = a.sum(), s2 = a.square().sum();  // s1 >= s2 > 0 (the maximum's term is 1)
  return std::clamp(s1 * s1 / s2, 1.0, static_cast<double>(a.size()));
}

}  // namespace

double AnnealingBeta(const Eigen::VectorXd& log_prior, const Eigen::VectorXd& ll, double target) {
  CONETRACK_CHECK(log_prior.size() == ll.size(), "{} log-weights but {} log-likelihoods",
                  log_prior.size(), ll.size());
  // EffectiveSampleSize(log_prior + beta ll) >= target, the answer of the
  // exact function: from the fast estimate where it is further than both
  // errors from the target, else from the exact function. Non-finite
  // entries (NormalizeLogWeights' special cases) always take the exact one.
  const bool finite = log_prior.allFinite() && ll.allFinite();
  const double bound =
      finite ? EssErrorBound(ll.size(), (log_prior.cwiseAbs() + ll.cwiseAbs()).maxCoeff()) : 0.0;
  Eigen::ArrayXd scratch;
  const auto keeps_target = [&](double beta, const auto& exact) {
    if (finite && ll.size() > 0) {
      const double fast = FastEss(log_prior, ll, beta, &scratch);
      // Both within bound x ess of the ESS: |fast - exact| <= 2 bound ess
      // <= 2 bound fast / (1 - bound), and clamping to [1, n] shrinks the
      // difference; 4 bound fast covers it (fast >= 1, bound < 0.1 where
      // this can decide anything).
      const double margin = 4.0 * bound * fast;
      if (fast - margin >= target) return true;
      if (fast + margin < target) return false;
    }
    return EffectiveSampleSize(exact()) >= target;
  };
  // The plain bisection's expressions (log_prior + ll, log_prior + mid * ll)
  // for the exact function, so that it sees the same doubles.
  if (keeps_target(1.0, [&] { return Eigen::VectorXd(log_prior + ll); })) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int step = 0; step < kBisectionSteps; ++step) {
    const double mid = 0.5 * (lo + hi);
    (keeps_target(mid, [&] { return Eigen::VectorXd(log_prior + mid * ll); }) ? lo : hi) = mid;
  }
  return std::max(lo, kSmallestBeta);
}

}  // namespace conetrack::filter
