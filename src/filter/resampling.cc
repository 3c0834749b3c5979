#include "conetrack/filter/resampling.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <utility>

#include "conetrack/core/error.h"
#include "conetrack/filter/weights.h"

namespace conetrack::filter {
namespace {

constexpr std::array<std::pair<std::string_view, ResamplingScheme>, 4> kSchemes = {{
    {"systematic", ResamplingScheme::kSystematic},
    {"stratified", ResamplingScheme::kStratified},
    {"multinomial", ResamplingScheme::kMultinomial},
    {"residual", ResamplingScheme::kResidual},
}};

// For k = 0..m-1 appends to `out` the smallest i with position(k) * total < W_i,
// where W_i are the running sums of w (not necessarily normalised), total =
// W_{n-1}, and position(k) is non-decreasing in [0, 1]. Particles of zero
// weight are never chosen: a position that rounding puts at or beyond the total
// goes to the last particle of positive weight. O(n + m).
template <class Position>
void InverseCdfWalk(const Eigen::VectorXd& w, int m, Position position, std::vector<int>* out) {
  const int n = static_cast<int>(w.size());
  double total = 0.0;
  int last_positive = -1;
  for (int i = 0; i < n; ++i) {
    total += w[i];
    if (w[i] > 0) last_positive = i;
  }
  CONETRACK_CHECK(last_positive >= 0 && std::isfinite(total), "resampling weights sum to {}",
                  total);
  int i = 0;
  double cumulative = w[0];
  for (int k = 0; k < m; ++k) {
    const double p = position(k) * total;
    while (cumulative <= p && i < last_positive) cumulative += w[++i];
    out->push_back(i);
  }
}

// Linear normalised weights (uniform when degenerate) after checking n, m.
Eigen::VectorXd Prepare(const Eigen::VectorXd& log_weights, int n_out) {
  CONETRACK_CHECK(n_out >= 0, "resampling to {} particles", n_out);
  CONETRACK_CHECK(n_out == 0 || log_weights.size() > 0, "resampling {} particles from an empty set",
                  n_out);
  return NormalizedLinearWeights(log_weights);
}

void Systematic(const Eigen::VectorXd& w, int m, Rng& rng, std::vector<int>* out) {
  if (m == 0) return;
  const double u = rng.Uniform();
  InverseCdfWalk(
      w, m, [u, m](int k) { return (k + u) / m; }, out);
}

}  // namespace

std::string_view ResamplingSchemeName(ResamplingScheme scheme) {
  for (const auto& [name, s] : kSchemes)
    if (s == scheme) return name;
  CONETRACK_CHECK(false, "unknown ResamplingScheme {}", static_cast<int>(scheme));
  return {};
}

ResamplingScheme ParseResamplingScheme(std::string_view name) {
  for (const auto& [n, s] : kSchemes)
    if (n == name) return s;
  throw InputError(fmt::format(
      "unknown resampling scheme '{}' (valid: systematic, stratified, multinomial, residual)",
      name));
}

std::vector<int> Resample(ResamplingScheme scheme, const Eigen::VectorXd& log_weights, int n_out,
                          Rng& rng) {
  switch (scheme) {
    case ResamplingScheme::kSystematic:
      return SystematicResample(log_weights, n_out, rng);
    case ResamplingScheme::kStratified:
      return StratifiedResample(log_weights, n_out, rng);
    case ResamplingScheme::kMultinomial:
      return MultinomialResample(log_weights, n_out, rng);
    case ResamplingScheme::kResidual:
      return ResidualResample(log_weights, n_out, rng);
  }
  CONETRACK_CHECK(false, "unknown ResamplingScheme {}", static_cast<int>(scheme));
  return {};
}

std::vector<int> SystematicResample(const Eigen::VectorXd& log_weights, int n_out, Rng& rng) {
  const Eigen::VectorXd w = Prepare(log_weights, n_out);
  std::vector<int> out;
  out.reserve(n_out);
  Systematic(w, n_out, rng, &out);
  return out;
}

std::vector<int> StratifiedResample(const Eigen::VectorXd& log_weights, int n_out, Rng& rng) {
  const Eigen::VectorXd w = Prepare(log_weights, n_out);
  std::vector<int> out;
  out.reserve(n_out);
  if (n_out == 0) return out;
  // Positions are requested in order k = 0, 1, ..., so drawing inside the
  // functor consumes the stream in a fixed order.
  InverseCdfWalk(
      w, n_out, [&rng, n_out](int k) { return (k + rng.Uniform()) / n_out; }, &out);
  return out;
}

std::vector<int> MultinomialResample(const Eigen::VectorXd& log_weights, int n_out, Rng& rng) {
  const Eigen::VectorXd w = Prepare(log_weights, n_out);
  std::vector<int> out;
  out.reserve(n_out);
  if (n_out == 0) return out;
  // Sorted uniforms U_(k) = S_k / S_{m+1}, S_k = E_1 + ... + E_k, E_j ~ Exp(1)
  // (Devroye 1986, ch. V). 1 - U is in (0, 1], so each E_j is finite and >= 0.
  std::vector<double> partial(n_out + 1);
  double s = 0.0;
  for (int k = 0; k <= n_out; ++k) {
    s += -std::log1p(-rng.Uniform());
    partial[k] = s;
  }
  const double total = partial[n_out];
  CONETRACK_CHECK(total > 0, "exponential spacings sum to {}", total);
  InverseCdfWalk(
      w, n_out, [&](int k) { return partial[k] / total; }, &out);
  return out;
}

std::vector<int> ResidualResample(const Eigen::VectorXd& log_weights, int n_out, Rng& rng) {
  const Eigen::VectorXd w = Prepare(log_weights, n_out);
  const int n = static_cast<int>(w.size());
  std::vector<int> out;
  out.reserve(n_out);
  if (n_out == 0) return out;
  std::vector<int> counts(n);
  Eigen::VectorXd residual(n);
  int deterministic = 0;
  for (int i = 0; i < n; ++i) {
    const double expected = n_out * w[i];
    counts[i] = static_cast<int>(std::floor(expected));
    residual[i] = expected - counts[i];
    deterministic += counts[i];
  }
  // sum_i floor(M w_i) <= M w.sum() = M (1 + O(eps)), and it is an integer.
  CONETRACK_CHECK(deterministic <= n_out, "residual resampling: {} deterministic copies of {}",
                  deterministic, n_out);
  const int remaining = n_out - deterministic;
  if (remaining > 0) {
    std::vector<int> extra;
    extra.reserve(remaining);
    // The residuals sum to `remaining` >= 1 up to rounding, so some is positive.
    Systematic(residual, remaining, rng, &extra);
    for (int i : extra) ++counts[i];
  }
  for (int i = 0; i < n; ++i) out.insert(out.end(), counts[i], i);
  return out;
}

std::vector<int> SystematicResample(const Eigen::VectorXd& log_weights, Rng& rng) {
  return SystematicResample(log_weights, static_cast<int>(log_weights.size()), rng);
}
std::vector<int> StratifiedResample(const Eigen::VectorXd& log_weights, Rng& rng) {
  return StratifiedResample(log_weights, static_cast<int>(log_weights.size()), rng);
}
std::vector<int> MultinomialResample(const Eigen::VectorXd& log_weights, Rng& rng) {
  return MultinomialResample(log_weights, static_cast<int>(log_weights.size()), rng);
}
std::vector<int> ResidualResample(const Eigen::VectorXd& log_weights, Rng& rng) {
  return ResidualResample(log_weights, static_cast<int>(log_weights.size()), rng);
}

std::vector<int> CopyCounts(const std::vector<int>& indices, int n) {
  std::vector<int> counts(n, 0);
  for (int i : indices) {
    CONETRACK_CHECK(i >= 0 && i < n, "CopyCounts: index {} of {} particles", i, n);
    ++counts[i];
  }
  return counts;
}

void ResamplingPolicy::VisitFields(OptionVisitor& v) {
  v.Text(
      "scheme", "How to resample: systematic, stratified, multinomial or residual",
      [this] { return std::string(ResamplingSchemeName(scheme)); },
      [this](const std::string& name) { scheme = ParseResamplingScheme(name); });
  v.Number("ess_threshold", &ess_threshold,
           Range::Closed(0, 1).Note("a fraction of the particle count"),
           "Resample when ESS < ess_threshold N; 1 = every frame, 0 = never",
           "resampling.ess_threshold");
}

void ResamplingPolicy::Check() const { CheckFieldsOf(*this); }

bool ShouldResample(const ResamplingPolicy& policy, double ess, int n) {
  if (n <= 0 || policy.ess_threshold <= 0.0) return false;
  if (policy.ess_threshold >= 1.0) return true;
  return ess < policy.ess_threshold * n;
}

}  // namespace conetrack::filter
