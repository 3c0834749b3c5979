// Learned foreground/background statistics of filter responses: per cue and
// scale, histograms of the responses on people (p_on) and off them (p_off),
// and the log ratio log p_on(f) - log p_off(f) each image sample scores
// (Sidenbladh & Black, "Learning the statistics of people in images and
// video", IJCV 54(1/2), 2003, Sec. 3-6: Figs. 5, 7 and 9 are these
// distributions; Eq. 2 the product of their ratios over the body's pixels).
//
// Bins. Derivative responses of natural images are heavy-tailed (most near
// 0, a few very large; Sidenbladh & Black Sec. 3; Konishi et al., PAMI 2003),
// so the bin edges are uniform in the compressive coordinate
//   u(f) = asinh(f / c)
// (linear for |f| << c, logarithmic for |f| >> c): fine bins where the mass
// is, wide bins in the tails. Responses beyond the last edge fall in the
// last bin, below the first in the first (clamped).
//
// Smoothing. Each bin's count gets a pseudo-count alpha (a Dirichlet prior:
// no bin has probability 0, so no log ratio is infinite), then the counts are
// convolved with a Gaussian of `kernel_bins` bins (in u, i.e. wider in f in
// the tails, where the samples are sparse), and normalised to densities over
// f: p(bin b) = smoothed_b / (sum smoothed * width_b), so that sum_b p_b
// width_b = 1 and the plots show densities.
//
// Lookup in the particle loop. LogRatio below finds the bin by binary search
// (training, evaluation, tests). The cues use RatioTable: the log ratio
// sampled at a fine uniform step in f (linear interpolation between bin
// centres, constant beyond the first and last centre), so a sample costs one
// multiply, one conversion and one load.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "conetrack/core/options.h"

namespace conetrack::likelihood {

struct BinOptions {
  // Response range [min_response, max_response] (the cue's units); a signed
  // response has min_response = -max_response, an absolute one 0.
  double min_response = 0.0;
  double max_response = 100.0;
  // c of u(f) = asinh(f / c), > 0 (the width of the linear core).
  double linear_scale = 2.0;
  int num_bins = 64;  // in [2, 4096]
  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  // Throws InputError naming the field (and min_response < max_response).
  void Check() const;
};

// num_bins + 1 increasing edges, uniform in asinh(f / c) from min to max.
std::vector<double> MakeBinEdges(const BinOptions& options);

struct SmoothingOptions {
  double pseudo_count = 1.0;  // alpha, >= 0, added to every bin
  double kernel_bins = 1.0;   // Gaussian sigma in bins, >= 0 (0 = none)
  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  void Check() const;
};

// One cue at one scale.
struct CueHistogram {
  std::string cue;     // "edge", "ridge" or "flow"
  double scale = 0.0;  // sigma (px) of the filter; for flow the pyramid level (0, 1, ...)
  std::vector<double> bin_edges;  // B + 1, increasing
  Eigen::VectorXd count_on, count_off;  // raw sample counts per bin (B)
  Eigen::VectorXd p_on, p_off;          // smoothed densities per unit response (B)
  Eigen::VectorXd log_ratio;            // log p_on - log p_off (B)

  int num_bins() const { return static_cast<int>(bin_edges.size()) - 1; }
  // The bin of a response (clamped to [0, B-1]); NaN goes to bin 0.
  int BinOf(double response) const;
  // log_ratio[BinOf(response)].
  double LogRatio(double response) const;
  // The log ratio interpolated linearly between bin centres, constant
  // beyond the first and the last centre: what RatioTable tabulates, and
  // what the 2D limb scores (limb2d.h) use, so that they agree with the cues.
  double InterpolatedLogRatio(double response) const;
  // InternalError unless the sizes agree, edges increase and the values are
  // finite; InputError text is the caller's (io names the file).
  void CheckConsistent() const;
};

// Histograms of `on` and `off` over `edges`, smoothed, normalised, ratio.
CueHistogram LearnHistogram(std::string cue, double scale, std::vector<double> edges,
                            const std::vector<float>& on, const std::vector<float>& off,
                            const SmoothingOptions& smoothing);

// A trained model: the histograms of every cue and scale, and how they were
// trained.
struct LikelihoodModel {
  std::vector<CueHistogram> histograms;
  // JSON text: the training command's inputs (image ranges, sequences,
  // options, counts, date, git revision). Free-form for readers.
  std::string manifest_json = "{}";

  // The histogram of `cue` at `scale` (exact match to 1e-9), or null.
  const CueHistogram* Find(std::string_view cue, double scale) const;
  // The scales `cue` was trained at, increasing.
  std::vector<double> Scales(std::string_view cue) const;
};

// The log ratio of a histogram tabulated at a uniform step over its range,
// for the particle loop (header comment).
class RatioTable {
 public:
  RatioTable() = default;
  // `step` > 0, in response units; at most 1 << 16 entries.
  RatioTable(const CueHistogram& histogram, double step);
  float At(float response) const {
    float i = (response - min_) * inv_step_;
    i = i >= 0.0f ? (i < max_index_ ? i : max_index_) : 0.0f;  // NaN -> 0
    return values_[static_cast<int>(i + 0.5f)];
  }
  const std::vector<float>& values() const { return values_; }
  float min_response() const { return min_; }
  float inv_step() const { return inv_step_; }

 private:
  float min_ = 0, inv_step_ = 1, max_index_ = 0;
  std::vector<float> values_ = {0.0f};
};

}  // namespace conetrack::likelihood
