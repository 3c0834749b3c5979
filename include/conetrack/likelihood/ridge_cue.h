// RidgeCue: the second-derivative ridge response along the axes of the
// projected limbs, learned statistics (Sidenbladh & Black, IJCV 2003,
// Sec. 5.2; Sidenbladh's thesis, Ch. 5: "ridges only respond at certain
// scales").
//
// Samples. For every part of CueContext::parts in front of the camera with
// two occluding boundaries, n points on the 3D axis from the proximal to the
// distal centre at the fractions s_k = (k + 1/2) / n (n from the projected
// axis length as the edge cue's from a chord, edge_cue.h), each projected
// exactly. A point is left out when another part hides it (OcclusionTest:
// the axis point lies inside the part, so the line of sight to it is tested
// against the other parts only). The limb's image width at the point is the
// distance between its two boundary chords there (along the axis's image
// normal), and the point is scored at the ridge scale of the features
// nearest to width / 2 in log scale (limb2d.h MatchedRidgeScale): one ridge
// scale per point, so num_samples counts points.
//
// Response. f_r = |f_nn| - |f_tt| (image/gaussian_derivatives.h
// RidgeResponse) with theta the projected axis's orientation, from the
// bilinearly interpolated (f_xx, f_xy, f_yy) of FrameFeatures::hessians at
// the matched scale. A point outside the features' region scores the log
// ratio of f_r = 0.
//
// Model. The learned histogram of "ridge" at the matched scale
// (histogram_model.h; the model must hold every ridge scale of the frame,
// else InternalError at Score: the tracker checks this at construction,
// Likelihood). Score = sum over points of log p_on(f_r) - log p_off(f_r).
//
// Implementation. Without distortion the pixel of the axis point at
// fraction f is (a + f b) / (c + f d) per coordinate (one division). An axis
// (n <= 256 points) goes in three passes: every point's pixel and depth,
// then which are hidden, for the whole axis at once (OcclusionTest::
// HiddenAlong, the same answers as HiddenBy point by point; only when a
// candidate's box meets the axis's chord), then the responses of the points
// kept (with AVX2 four points of one scale at a time, the taps gathered,
// RidgeAt's double operations lane by lane), scored in the order of the
// points.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/likelihood/cue.h"
#include "conetrack/likelihood/histogram_model.h"

namespace conetrack::likelihood {

struct RidgeCueOptions {
  double sample_spacing_px = 4.0;  // > 0
  int min_samples_per_axis = 2;    // 1 <= min <= max <= 256
  int max_samples_per_axis = 24;
  bool occlusion = true;
  double occlusion_tolerance_mm = 1.0;  // >= 0
  // Step of the lookup tables (RatioTable), response units, > 0.
  double table_step = 0.05;
  // The fields' table (core/options.h).
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

class RidgeCue final : public Cue {
 public:
  static constexpr int kMaxScales = 64;
  // InputError when `model` is null, has no "ridge" histogram or more than
  // kMaxScales of them, or options.Check() fails.
  RidgeCue(const RidgeCueOptions& options, std::shared_ptr<const LikelihoodModel> model);
  std::string_view Name() const override { return "ridge"; }
  CueScore Score(const CueContext& context) const override;
  bool NeedsSecondOrder() const override { return false; }  // reads FrameFeatures::hessians
  // Sets options->ridge_sigmas = Scales().
  void AddFeatureNeeds(image::FeatureOptions* options) const override;
  // The ridge scales the model was trained at (what the features must hold).
  const std::vector<double>& Scales() const { return scales_; }
  // The responses the cue would score, per ridge scale of the frame (for
  // training on synthetic sequences and for checks); a point outside the
  // features' region gives 0, the response it scores.
  std::vector<std::vector<float>> Responses(const CueContext& context) const;

 private:
  RidgeCueOptions options_;
  std::shared_ptr<const LikelihoodModel> model_;
  std::vector<double> scales_;
  std::vector<RatioTable> tables_;  // per scale of scales_
  // The widths (px) where the matched scale steps from i to i + 1:
  // 2 sqrt(s_i s_{i+1}) (MatchedRidgeScale's rule as thresholds).
  std::vector<double> width_thresholds_;
  // Calls visit(scale index, f_r) for every scored point, in the order of
  // the parts and along each axis (Score and Responses).
  template <typename Visit>
  void ForEachPoint(const CueContext& context, Visit&& visit) const;
  // The same with a given occlusion test (null: no occlusion).
  template <typename Visit>
  void ForEachPointWith(const CueContext& context, const OcclusionTest* occlusion,
                        Visit&& visit) const;
};

}  // namespace conetrack::likelihood
