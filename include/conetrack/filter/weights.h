// Importance weights in the log domain.
//
// The filter keeps unnormalised log-weights l_i = log w_i (likelihoods of
// images are products over thousands of pixels, so w_i = exp(l_i) under- and
// overflows). Normalisation uses log-sum-exp:
//   log W = log sum_j exp(l_j) = m + log sum_j exp(l_j - m),  m = max_j l_j,
//   log w~_i = l_i - log W,   sum_i w~_i = 1,
// which is exact for any common offset of the l_i (e.g. all near -1e4).
//
// Effective sample size (Kong, Liu & Wong, JASA 1994; Doucet, de Freitas &
// Gordon 2001, ch. 1):   ESS = 1 / sum_i w~_i^2,  1 <= ESS <= N,
// N for uniform weights and 1 when one particle carries all the weight.
//
// Degenerate weights. Entries that are NaN or +inf are not weights (a cue that
// failed, an overflow); they are treated as -inf, i.e. as particles of zero
// weight, and counted in `num_invalid`. If no finite entry remains (every
// entry -inf, NaN or +inf, or N = 0) the particle set carries no information:
// the normalised weights are uniform, log(1/N), log_evidence is -inf and
// `degenerate` is true, so that the tracker can flag the frame (and the
// re-initialiser can act). No function here ever returns a NaN.
#pragma once

#include <Eigen/Core>

namespace conetrack::filter {

struct NormalizedWeights {
  // log w~_i: finite or -inf, logsumexp = 0 (uniform log(1/N) when degenerate).
  Eigen::VectorXd log_normalized;
  // log sum_i exp(l_i) over the valid entries: the LOG SUM, not the log mean.
  // When the input is log(w~_{t-1}^(i)) + log p(y_t | x_t^(i)) (normalised
  // previous weights plus log-likelihoods), this is the standard estimate of
  // the incremental evidence log p(y_t | y_{1:t-1}) (Doucet et al. 2001,
  // ch. 1); after resampling, when the previous weights are log(1/N), it is
  // the log mean of the likelihoods. -inf when degenerate.
  double log_evidence = 0.0;
  // True when no finite log-weight remained (see above).
  bool degenerate = false;
  // Number of NaN or +inf entries that were treated as -inf.
  int num_invalid = 0;
};

NormalizedWeights NormalizeLogWeights(const Eigen::VectorXd& log_weights);

// exp(log_normalized): linear normalised weights, summing to 1 (uniform when
// degenerate); empty for an empty input.
Eigen::VectorXd NormalizedLinearWeights(const Eigen::VectorXd& log_weights);

// 1 / sum_i w~_i^2 for the weights normalised as above: in [1, N] for N > 0
// (N when degenerate, since the recovered weights are uniform: check
// NormalizeLogWeights(...).degenerate to tell the two apart); 0 for N = 0.
double EffectiveSampleSize(const Eigen::VectorXd& log_weights);

// The exponent beta of an annealing layer (Deutscher, Blake & Reid, CVPR
// 2000, Sec. 3): the largest beta in (0, 1] with
//   EffectiveSampleSize(log_prior + beta * ll) >= target,
// found by 40 steps of bisection on [0, 1] (the ESS falls as beta sharpens
// the weights), and at least 1e-12; 1 if beta = 1 already keeps the target.
// The answer is, bit for bit, that of the plain bisection calling
// EffectiveSampleSize at every step: each step's comparison is first made
// from a fast estimate of the ESS (one vectorised exp per particle, no
// normalisation pass) whose error is bounded (weights.cc), and left to
// EffectiveSampleSize only where the estimate is too close to the target to
// decide, which happens in the last few steps only. InternalError if the
// sizes differ.
double AnnealingBeta(const Eigen::VectorXd& log_prior, const Eigen::VectorXd& ll, double target);

}  // namespace conetrack::filter
