// Resampling: draw M indices a_1..a_M from {0..N-1} so that the number of
// copies N_i = #{k : a_k = i} is unbiased, E[N_i] = M w~_i, where w~ are the
// normalised weights of `log_weights` (weights.h; degenerate weights are
// recovered to uniform as documented there). After resampling every copy has
// weight 1/M (ParticleSet::Select). Schemes (Douc, Cappe & Moulines,
// "Comparison of resampling schemes for particle filtering", ISPA 2005;
// Kitagawa, "Monte Carlo filter and smoother for non-Gaussian nonlinear state
// space models", JCGS 1996), with W_i = sum_{j<=i} w~_j the cumulative weights
// and a_k the smallest i with u_k < W_i:
//
//  kSystematic  u_k = (k + U) / M, one U ~ U[0,1) for all k (Kitagawa 1996,
//               "deterministic"; Carpenter, Clifford & Fearnhead 1999).
//               N_i is floor(M w~_i) or ceil(M w~_i). Lowest variance in
//               practice, O(N + M); the default.
//  kStratified  u_k = (k + U_k) / M, independent U_k ~ U[0,1) (Kitagawa
//               1996). Var(N_i) <= multinomial's (Douc et al. 2005),
//               but N_i is NOT confined to {floor, ceil}: a particle spanning
//               two strata can get 0 or 2 copies with M w~_i = 1. O(N + M).
//  kMultinomial a_k i.i.d. from w~ (Gordon, Salmond & Smith 1993). The M
//               sorted uniforms are generated directly as normalised partial
//               sums of M + 1 exponential variates (Devroye, "Non-Uniform
//               Random Variate Generation", 1986, ch. V, uniform spacings), so one merge
//               pass suffices: O(N + M), no sort and no alias table.
//               (N_0..N_{N-1}) ~ Multinomial(M, w~), Var(N_i) = M w~_i (1 - w~_i).
//  kResidual    N_i = floor(M w~_i) + R_i, with the R = M - sum_i floor(M w~_i)
//               remaining copies drawn from the residual weights
//               r_i ∝ M w~_i - floor(M w~_i) by SYSTEMATIC resampling
//               ("residual-systematic"; Douc et al. 2005 analyse a
//               multinomial remainder). Since R r_i < 1, R_i is 0 or 1, so N_i
//               is floor(M w~_i) or ceil(M w~_i) as for systematic. O(N + M).
//
// Every function returns the indices in non-decreasing order (each scheme is a
// monotone walk through W), and is deterministic: the same log-weights and the
// same Rng state give the same indices. Cost does not depend on the weights.
// N = 0 with M > 0 throws InternalError; M = 0 returns no indices.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/core/random.h"

namespace conetrack::filter {

enum class ResamplingScheme { kSystematic, kStratified, kMultinomial, kResidual };

// "systematic", "stratified", "multinomial", "residual".
std::string_view ResamplingSchemeName(ResamplingScheme scheme);
// Inverse of ResamplingSchemeName; throws InputError listing the valid names.
ResamplingScheme ParseResamplingScheme(std::string_view name);

// M = n_out indices by `scheme`.
std::vector<int> Resample(ResamplingScheme scheme, const Eigen::VectorXd& log_weights, int n_out,
                          Rng& rng);

// One function per scheme; without n_out, M = N = log_weights.size().
std::vector<int> SystematicResample(const Eigen::VectorXd& log_weights, Rng& rng);
std::vector<int> SystematicResample(const Eigen::VectorXd& log_weights, int n_out, Rng& rng);
std::vector<int> StratifiedResample(const Eigen::VectorXd& log_weights, Rng& rng);
std::vector<int> StratifiedResample(const Eigen::VectorXd& log_weights, int n_out, Rng& rng);
std::vector<int> MultinomialResample(const Eigen::VectorXd& log_weights, Rng& rng);
std::vector<int> MultinomialResample(const Eigen::VectorXd& log_weights, int n_out, Rng& rng);
std::vector<int> ResidualResample(const Eigen::VectorXd& log_weights, Rng& rng);
std::vector<int> ResidualResample(const Eigen::VectorXd& log_weights, int n_out, Rng& rng);

// Copies per particle: counts[i] = #{k : indices[k] = i}, size n.
std::vector<int> CopyCounts(const std::vector<int>& indices, int n);

// When to resample: adaptively, when the effective sample size falls below a
// fraction of N (Liu & Chen, JASA 1998; Doucet et al. 2001, ch. 1).
struct ResamplingPolicy {
  // How to resample.
  ResamplingScheme scheme = ResamplingScheme::kSystematic;
  // Resample when ESS < ess_threshold * N. In [0, 1]: 1 resamples every frame
  // (plain SIR, as Sidenbladh et al. 2000), 0 never; 0.5 is the usual choice.
  double ess_threshold = 0.5;

  // The fields' table (core/options.h): scheme, ess_threshold.
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field unless ess_threshold is in [0, 1].
  void Check() const;
};

// True when the policy asks for resampling at this effective sample size for
// n particles: always when ess_threshold >= 1, never when it is 0 or n = 0,
// otherwise when ess < ess_threshold * n.
bool ShouldResample(const ResamplingPolicy& policy, double ess, int n);

}  // namespace conetrack::filter
