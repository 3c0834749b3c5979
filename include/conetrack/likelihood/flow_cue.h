// FlowCue: the motion-compensated temporal difference on the body's pixels,
// learned statistics (Sidenbladh & Black, IJCV 2003, Sec. 5.3; Sidenbladh,
// Black & Fleet, ECCV 2000, Sec. 4: "image flow" as brightness constancy
// between the limb's pixels at t and where the same surface points were at
// t - 1).
//
// Samples. For every part of CueContext::parts in front of the camera with
// boundaries, a grid of surface points on the side of the cone facing the
// camera: n_axial points along the axis (fractions (k + 1/2) / n, n from the
// projected axis length and sample_spacing_px, within [min, max]) times
// `lateral` points across, at lateral fractions a_j = (2 j + 1) / lateral - 1
// of the radius (the surface point r(s) (a e_side + sqrt(1 - a^2) e_view)
// from the axis point, e_view the unit direction from the axis point to the
// camera made orthogonal to the axis, e_side = axis x e_view). Points hidden
// by another part at t are left out (OcclusionTest). Each point x_in_world is
// carried to the particle's previous pose of the same part:
//   x'_in_world = world_from_part_{t-1} * part_from_world_t * x_in_world
// (ProjectedBody::world_from_part of CueContext::previous), and both are
// projected: x at t, x' at t - 1.
//
// Response at pyramid level l (FrameFeatures::levels and previous_levels):
//   d_l = I_t,l(x / 2^l) - I_{t-1},l(x' / 2^l),
// bilinear; a point whose x or x' falls outside the image at some level
// (outside [0, cols_l - 1] x [0, rows_l - 1] of level l) or is not in front
// of the camera is left out at every level, so num_samples is the number of
// kept points times the number of levels. With
// no previous body or no previous levels (the first frame) the score is 0
// with 0 samples: there is no motion to compensate.
//
// Model. The learned "flow" histogram of each level (scale = level). Score =
// sum over points and levels of log p_on(d) - log p_off(d).
//
// Implementation (the particle loop: ~300 points x 2 levels per particle).
// The points of one axial position are affine in (a_j, sqrt(1 - a_j^2)), so
// their camera coordinates at t and (through cam_from_world *
// world_from_part_{t-1} * part_from_world_t, one isometry per part) at t - 1
// are a few multiply-adds per point from three vectors per axial position
// (with AVX2 those of four axial positions at once, lane by lane the scalar
// code's operations, and their points four at a time);
// without distortion the pinhole projection is inline. A part's points go
// in runs of whole axial positions, at most OcclusionTest::kMaxRun (256)
// points each, in three passes: the points at t (camera, pixel, world), then
// which are hidden, for the whole run at once (OcclusionTest::HiddenAlong:
// the test shared by the cues, the same answers as HiddenBy point by point),
// then the points at t - 1 and the differences, level by level over the
// points kept (with AVX2 four points at a time, the taps gathered, the same
// float operations lane by lane), scored in the order of the points.
// A point is inside every level iff its level-0 pixels are inside
// [0, min_l 2^l (cols_l - 1)] x [0, min_l 2^l (rows_l - 1)], one test for all
// levels; intensities are interpolated with float weights. No allocation per
// Score call.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/likelihood/cue.h"
#include "conetrack/likelihood/histogram_model.h"

namespace conetrack::likelihood {

struct FlowCueOptions {
  static constexpr int kMaxLateral = 16;  // bound of `lateral` (the cue's fixed-size arrays)
  double sample_spacing_px = 10.0;  // along the axis, > 0
  int min_samples_per_axis = 2;    // 1 <= min <= max <= 64
  int max_samples_per_axis = 16;
  int lateral = 2;                 // points across, in [1, kMaxLateral]
  bool occlusion = true;
  double occlusion_tolerance_mm = 1.0;  // >= 0
  double table_step = 0.1;              // RatioTable step (grey levels), > 0
  // The fields' table (core/options.h).
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

class FlowCue final : public Cue {
 public:
  // InputError when `model` is null, has no "flow" histogram, or its flow
  // histograms are not of the levels 0, 1, ..., L - 1 (L <= kMaxLevels);
  // calls options.Check().
  FlowCue(const FlowCueOptions& options, std::shared_ptr<const LikelihoodModel> model);
  std::string_view Name() const override { return "flow"; }
  CueScore Score(const CueContext& context) const override;
  bool NeedsSecondOrder() const override { return false; }
  // Sets FeatureOptions::pyramid_levels to at least NumLevels().
  void AddFeatureNeeds(image::FeatureOptions* options) const override;
  // The cue reads CueContext::previous and FrameFeatures::previous_levels.
  bool NeedsPreviousFrame() const override { return true; }
  // At most this many levels (image::FeatureOptions allows 8).
  static constexpr int kMaxLevels = 8;
  // Pyramid levels the model was trained at: 0 .. NumLevels() - 1.
  int NumLevels() const { return static_cast<int>(tables_.size()); }
  // The differences the cue would score, per level (training, checks).
  std::vector<std::vector<float>> Responses(const CueContext& context) const;

 private:
  FlowCueOptions options_;
  std::shared_ptr<const LikelihoodModel> model_;
  std::vector<RatioTable> tables_;  // per level
};

}  // namespace conetrack::likelihood
