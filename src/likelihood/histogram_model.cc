#include "conetrack/likelihood/histogram_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "conetrack/core/error.h"

namespace conetrack::likelihood {

void BinOptions::VisitFields(OptionVisitor& v) {
  v.Number("min_response", &min_response, Range::Any(),
           "Least response of the bins (the cue's units; -max_response for a signed response, 0 "
           "for an absolute one)");
  v.Number("max_response", &max_response, Range::Any(),
           "Largest response of the bins (> min_response); larger ones fall in the last bin");
  v.Number("linear_scale", &linear_scale, Range::Above(0),
           "c of the bins' coordinate asinh(f / c): the width of its linear core");
  v.Integer("num_bins", &num_bins, Range::Closed(2, 4096), "Number of bins");
}

void BinOptions::Check() const {
  CheckFieldsOf(*this, "histogram bins");
  if (!(min_response < max_response))
    throw InputError(fmt::format("histogram bins: need finite min_response < max_response (got {} "
                                 "and {})",
                                 min_response, max_response));
}

std::vector<double> MakeBinEdges(const BinOptions& options) {
  options.Check();
  const double c = options.linear_scale;
  const double u0 = std::asinh(options.min_response / c);
  const double u1 = std::asinh(options.max_response / c);
  std::vector<double> edges(options.num_bins + 1);
  for (int i = 0; i <= options.num_bins; ++i)
    edges[i] = c * std::sinh(u0 + (u1 - u0) * i / options.num_bins);
  edges.front() = options.min_response;  // exact ends (sinh(asinh(x)) rounds)
  edges.back() = options.max_response;
  return edges;
}

void SmoothingOptions::VisitFields(OptionVisitor& v) {
  v.Number("pseudo_count", &pseudo_count, Range::AtLeast(0),
           "Pseudo-count alpha added to every bin (no bin has probability 0)");
  v.Number("kernel_bins", &kernel_bins, Range::AtLeast(0),
           "Sigma of the Gaussian smoothing the counts (bins; 0 = none)");
}

void SmoothingOptions::Check() const { CheckFieldsOf(*this, "histogram smoothing"); }

int CueHistogram::BinOf(double response) const {
  const int b = num_bins();
  if (!(response >= bin_edges[1])) return 0;  // also NaN
  if (response >= bin_edges[b - 1]) return b - 1;
  // First edge > response, minus one: the bin [edge_i, edge_{i+1}).
  const auto it = std::upper_bound(bin_edges.begin() + 1, bin_edges.end() - 1, response);
  return static_cast<int>(it - bin_edges.begin()) - 1;
}

double CueHistogram::LogRatio(double response) const { return log_ratio[BinOf(response)]; }

double CueHistogram::InterpolatedLogRatio(double response) const {
  const int b = num_bins();
  const auto centre = [&](int i) { return 0.5 * (bin_edges[i] + bin_edges[i + 1]); };
  if (!(response > centre(0))) return log_ratio[0];  // also NaN
  if (response >= centre(b - 1)) return log_ratio[b - 1];
  // The bin whose centre is the last <= response: BinOf, or the one before.
  int i = BinOf(response);
  if (centre(i) > response) --i;
  const double a = (response - centre(i)) / (centre(i + 1) - centre(i));
  return (1 - a) * log_ratio[i] + a * log_ratio[i + 1];
}

void CueHistogram::CheckConsistent() const {
  const int b = num_bins();
  CONETRACK_CHECK(b >= 1, "histogram {} at {}: needs at least 2 bin edges", cue, scale);
  for (int i = 0; i < b; ++i)
    CONETRACK_CHECK(std::isfinite(bin_edges[i]) && bin_edges[i] < bin_edges[i + 1],
                    "histogram {} at {}: bin edges must be finite and increasing (edge {})", cue,
                    scale, i);
  for (const Eigen::VectorXd* v : {&count_on, &count_off, &p_on, &p_off, &log_ratio}) {
    CONETRACK_CHECK(v->size() == b, "histogram {} at {}: {} values for {} bins", cue, scale,
                    v->size(), b);
    CONETRACK_CHECK(v->allFinite(), "histogram {} at {}: non-finite values", cue, scale);
  }
}

namespace {

// Counts of `samples` per bin of `histogram` (NaN and infinities are not
// counted: a bad filter response is no evidence).
Eigen::VectorXd Count(const CueHistogram& histogram, const std::vector<float>& samples) {
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(histogram.num_bins());
  for (float f : samples) {
    if (std::isfinite(f)) counts[histogram.BinOf(f)] += 1.0;
  }
  return counts;
}

// Pseudo-count, Gaussian smoothing over bins (truncated at 4 sigma,
// renormalised at the ends so no mass leaves the range), then densities per
// unit response (header comment).
Eigen::VectorXd SmoothedDensity(const Eigen::VectorXd& counts, const std::vector<double>& edges,
                                const SmoothingOptions& smoothing) {
  const int b = static_cast<int>(counts.size());
  const Eigen::VectorXd padded = counts.array() + smoothing.pseudo_count;
  Eigen::VectorXd smoothed = padded;
  if (smoothing.kernel_bins > 0) {
    const int radius = static_cast<int>(std::ceil(4 * smoothing.kernel_bins));
    for (int i = 0; i < b; ++i) {
      double sum = 0, weight_sum = 0;
      for (int j = std::max(0, i - radius); j <= std::min(b - 1, i + radius); ++j) {
        const double d = (j - i) / smoothing.kernel_bins;
        const double w = std::exp(-0.5 * d * d);
        sum += w * padded[j];
        weight_sum += w;
      }
      smoothed[i] = sum / weight_sum;
    }
  }
  const double total = smoothed.sum();
  Eigen::VectorXd density(b);
  for (int i = 0; i < b; ++i)
    density[i] = total > 0 ? smoothed[i] / (total * (edges[i + 1] - edges[i])) : 0.0;
  return density;
}

}  // namespace

CueHistogram LearnHistogram(std::string cue, double scale, std::vector<double> edges,
                            const std::vector<float>& on, const std::vector<float>& off,
                            const SmoothingOptions& smoothing) {
  smoothing.Check();
  CueHistogram h;
  h.cue = std::move(cue);
  h.scale = scale;
  h.bin_edges = std::move(edges);
  CONETRACK_CHECK(h.bin_edges.size() >= 3, "LearnHistogram: needs at least 2 bins");
  h.count_on = Count(h, on);
  h.count_off = Count(h, off);
  if (h.count_on.sum() == 0 || h.count_off.sum() == 0)
    throw InputError(fmt::format("cannot learn the {} histogram at scale {}: {} on and {} off "
                                 "samples (need some of each)",
                                 h.cue, scale, h.count_on.sum(), h.count_off.sum()));
  h.p_on = SmoothedDensity(h.count_on, h.bin_edges, smoothing);
  h.p_off = SmoothedDensity(h.count_off, h.bin_edges, smoothing);
  h.log_ratio = h.p_on.array().log() - h.p_off.array().log();
  if (!h.log_ratio.allFinite())
    throw InputError(fmt::format("the {} histogram at scale {}: some bins are empty both on and "
                                 "off after smoothing (use a pseudo-count > 0)",
                                 h.cue, scale));
  return h;
}

const CueHistogram* LikelihoodModel::Find(std::string_view cue, double scale) const {
  for (const CueHistogram& h : histograms) {
    if (h.cue == cue && std::abs(h.scale - scale) <= 1e-9) return &h;
  }
  return nullptr;
}

std::vector<double> LikelihoodModel::Scales(std::string_view cue) const {
  std::vector<double> scales;
  for (const CueHistogram& h : histograms) {
    if (h.cue == cue) scales.push_back(h.scale);
  }
  std::sort(scales.begin(), scales.end());
  return scales;
}

RatioTable::RatioTable(const CueHistogram& histogram, double step) {
  histogram.CheckConsistent();
  const double lo = histogram.bin_edges.front(), hi = histogram.bin_edges.back();
  CONETRACK_CHECK(std::isfinite(step) && step > 0, "RatioTable: step must be > 0 (got {})", step);
  const int n = static_cast<int>(std::ceil((hi - lo) / step)) + 1;
  CONETRACK_CHECK(n <= (1 << 16), "RatioTable: {} entries for the range [{}, {}] at step {}", n,
                  lo, hi, step);
  values_.resize(n);
  for (int k = 0; k < n; ++k) values_[k] = static_cast<float>(histogram.InterpolatedLogRatio(lo + k * step));
  min_ = static_cast<float>(lo);
  inv_step_ = static_cast<float>(1.0 / step);
  max_index_ = static_cast<float>(n - 1);
}

}  // namespace conetrack::likelihood
