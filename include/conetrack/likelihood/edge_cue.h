// EdgeCue: image gradients across the occluding boundaries of the projected
// limbs (Sidenbladh & Black, "Learning the statistics of people in images and
// video", IJCV 54(1/2), 2003, Sec. 3.1 and 5; Sidenbladh, Black & Fleet,
// ECCV 2000, Sec. 4).
//
// Samples. For every part of CueContext::parts in front of the camera with two occluding
// boundaries (camera/cone_projection.h), each boundary, a straight 3D
// generator from the proximal to the distal rim, gets
//   n = clamp(round(chord length in px / sample_spacing_px), min, max)
// points at the generator fractions s_k = (k + 1/2) / n, k = 0..n-1 (never the
// rims themselves, which lie inside the neighbouring part at a joint). Each
// point is projected exactly (through the lens distortion, if any). A point is
// left out when another part hides it: the segment from the camera centre to
// the 3D point enters the solid of another part by more than
// occlusion_tolerance_mm (the test of camera::IsOccluded, restricted to the
// parts whose image box contains the point and whose nearest depth is in front
// of the part's farthest). The points of hidden parts are therefore not
// scored, and a limb in front of the torso is scored along both its sides.
//
// Responses. At each kept point x with the boundary's outward image normal
// (cos theta, sin theta) (the chord's normal; exact without distortion), and
// for every scale sigma of the frame's features, the steered scale-normalised
// first derivative across the boundary
//   f_e(x, sigma) = cos theta sigma L_x(x) + sin theta sigma L_y(x)
// (image/gaussian_derivatives.h) is read from the bilinearly interpolated
// basis. The sign is dropped (a limb can be darker or brighter than what is
// behind it), e = min(|f_e|, max_response). A point outside the features'
// region (the image, or the ROI around the predicted body) has e = 0: nothing
// in the image supports a limb there.
//
// Model (PARAMETRIC PLACEHOLDER). The learned on/off-edge histograms of
// Sidenbladh & Black replace this through the same Cue interface (the learned
// likelihood issue). Until then the responses are scored with two exponential
// densities of |f_e| (half-Laplacians; the heavy-tailed Laplacian is the
// classic model of the statistics of natural-image derivatives, Sidenbladh &
// Black 2003, Sec. 3, and Konishi et al. 2003):
//   p_off(e) = exp(-e / b_off) / b_off,   p_on(e) = exp(-e / b_on) / b_on,
// with b_on > b_off (edges on a limb boundary are stronger than gradients in
// general), so per sample
//   log p_on(e) / p_off(e) = log(b_off / b_on) + e (1 / b_off - 1 / b_on),
// negative for weak responses, zero at e* = log(b_on / b_off) / (1/b_off - 1/b_on)
// and increasing in e; clipping e at max_response bounds the reward of any
// one sample (robustness to strong background clutter). The score is the sum
// over samples and scales.
//
// Model (LEARNED). Given a LikelihoodModel (histogram_model.h), each
// clipped response e at scale sigma scores the learned log ratio of the
// "edge" histogram at sigma (the model must hold every edge scale of the
// frame; InternalError at Score otherwise, which Likelihood checks before),
// through a RatioTable, instead of the placeholder's linear function; the
// sampling, the occlusion handling and the clipping are the same. The
// histograms are of |f_e| for the reason above, which the training confirms
// from the data (the signed responses on limb boundaries are symmetric about
// 0 when the normal points out of the limb: train_likelihood.cc reports
// their skewness).
//
// Implementation (the particle loop's inner loop, ~1000 samples per
// particle). Per boundary, without distortion a point's pixel is
// (a + s_k b) / (c + s_k d) per coordinate (one division, in a loop the
// compiler vectorises); the occlusion test (occlusion.h) is built once per
// body for the scored parts (CueContext::parts), and a boundary is only
// tested against the candidates nearer than its deeper end whose image box
// meets its chord's, most often none; where some are, the image-box test and
// then the interval test of the points in the box run candidate by candidate
// over the boundary's points, four at a time (OcclusionTest::HiddenAlong),
// the exact test only where those cannot decide (the points hidden dropped
// without a branch on the answer). The bilinear taps and weights of the
// points kept are computed in one pass (four points at a time with AVX2,
// the same operations lane by lane), then the responses are read in float
// (for the default three scales: one masked 8-wide load and fused
// multiply-add per bilinear tap with AVX2 and FMA, SSE otherwise) and summed
// in float per boundary, in double over boundaries: the score equals the
// point-by-point double definition above to float rounding, with exactly the
// same points.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/likelihood/cue.h"
#include "conetrack/likelihood/histogram_model.h"

namespace conetrack::likelihood {

struct EdgeModelOptions {
  // Mean |f_e| on the background, b_off (grey levels of an 8-bit image, with
  // the default sigma^1 normalisation). > 0.
  double background_scale = 4.0;
  // Mean |f_e| on a limb boundary, b_on. > background_scale.
  double boundary_scale = 20.0;
  // Responses above are clipped. > 0.
  double max_response = 60.0;
  // The fields' table (core/options.h).
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

struct EdgeCueOptions {
  // Target spacing of the points along a boundary (px). > 0.
  double sample_spacing_px = 4.0;
  // Bounds of the number of points per boundary; 1 <= min <= max <= 256.
  int min_samples_per_boundary = 2;
  int max_samples_per_boundary = 24;
  // Leave out points hidden by other parts (false scores every point: a
  // baseline for experiments, not for tracking).
  bool occlusion = true;
  // Depth tolerance of the occlusion test (mm), >= 0.
  double occlusion_tolerance_mm = 1.0;
  EdgeModelOptions model;
  // Step of the learned model's lookup tables (RatioTable), grey levels, > 0.
  double table_step = 0.05;
  // The fields' table (core/options.h).
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field.
  void Check() const;
};

class EdgeCue final : public Cue {
 public:
  explicit EdgeCue(const EdgeCueOptions& options);  // calls options.Check(); placeholder model
  // The learned model (header comment); InputError when it has no "edge"
  // histogram.
  EdgeCue(const EdgeCueOptions& options, std::shared_ptr<const LikelihoodModel> learned);
  std::string_view Name() const override { return "edge"; }
  CueScore Score(const CueContext& context) const override;
  bool NeedsSecondOrder() const override { return false; }
  // A learned model fixes the features' sigmas to its edge scales.
  void AddFeatureNeeds(image::FeatureOptions* options) const override {
    if (learned_ != nullptr) options->sigmas = scales_;
  }

  // log p_on(e) / p_off(e) for one response e >= 0 at scale index `scale`
  // of scales() (clipped first); the placeholder's ignores the scale.
  double SampleLogRatio(double response, int scale = 0) const;
  bool learned() const { return learned_ != nullptr; }
  // The learned model's edge scales (empty for the placeholder).
  const std::vector<double>& scales() const { return scales_; }
  const EdgeCueOptions& options() const { return options_; }

 private:
  // Score with the occlusion test of the context's body.
  CueScore ScoreWith(const CueContext& context, const OcclusionTest& occlusion) const;

  EdgeCueOptions options_;
  double log_ratio_at_zero_;  // log(b_off / b_on)
  double log_ratio_slope_;    // 1 / b_off - 1 / b_on
  std::shared_ptr<const LikelihoodModel> learned_;  // null: the placeholder
  std::vector<double> scales_;                      // learned edge scales
  // RatioTables of scales_ concatenated, each padded with its last value to
  // table_stride_ entries from response 0 (the particle loop's layout).
  std::vector<float> table_values_;
  int table_stride_ = 0;
  double table_max_response_ = 0;  // (table_stride_ - 1) * table_step
};

}  // namespace conetrack::likelihood
