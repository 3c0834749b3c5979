// A limb placed in an image without a 3D body: the 2D counterpart of a
// projected cone, for training the learned likelihoods on labelled images
// (Sidenbladh & Black, IJCV 2003, Sec. 4: limb boundaries and axes from hand
// labelled joints) and for evaluating them (evaluate-likelihood: the true
// placement against shifted and rotated ones).
//
// Geometry. The axis runs from `proximal` to `distal` (px, the conventions of
// image/gaussian_derivatives.h); its orientation theta = atan2(dy, dx). The
// limb's width varies linearly from width_proximal to width_distal (px); its
// two boundaries are the axis offset by +-w(s)/2 along the normal
// (sin theta, -cos theta). Samples sit at the fractions s_k = (k + 1/2) / n,
// n = clamp(round(axis length / spacing), min, max), as the 3D cues do
// (edge_cue.h), so that the 2D and 3D scores are of the same kind.
//
// Scores. Each sample's responses are those of the cues: the edge response
// f_e (image/gaussian_derivatives.h EdgeResponse) at every edge scale of the
// features, with the line's orientation, on both boundaries; the ridge
// response f_r at the axis points, at the ridge scale matched to the limb's
// width (MatchedRidgeScale). A sample outside the features' region is left
// out (the 3D cues score such a point 0 response; here, with no body to
// account for, dropping it keeps an image border from scoring). The score is
// the sum over samples of the model's log ratios.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/likelihood/edge_cue.h"
#include "conetrack/likelihood/histogram_model.h"

namespace conetrack::likelihood {

struct Limb2d {
  Eigen::Vector2d proximal = Eigen::Vector2d::Zero();  // px
  Eigen::Vector2d distal = Eigen::Vector2d::Zero();    // px
  double width_proximal = 0.0;                         // px, > 0
  double width_distal = 0.0;                           // px, > 0
  double Length() const { return (distal - proximal).norm(); }
  double Theta() const;  // atan2 of distal - proximal
  // The limb moved by `shift` (px) and rotated by `angle` (radians) about
  // its midpoint.
  Limb2d Moved(const Eigen::Vector2d& shift, double angle) const;
};

struct LimbSampling {
  double spacing_px = 4.0;  // > 0
  int min_samples = 2;      // 1 <= min <= max <= 256
  int max_samples = 24;
  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  void Check() const;
};

// One sample point: where, and the orientation of its line.
struct LimbSample {
  Eigen::Vector2d x_px;
  double theta;
  double width_px;  // the limb's width at the sample
};

// The points of the two boundaries (first the one at +w/2 along the
// normal, then the other; each from proximal to distal).
std::vector<LimbSample> BoundarySamples(const Limb2d& limb, const LimbSampling& sampling);
// The points of the axis.
std::vector<LimbSample> AxisSamples(const Limb2d& limb, const LimbSampling& sampling);

// The index into `ridge_sigmas` nearest to width / 2 in log scale (for
// gamma_second = 2 the scale-normalised |L_xx| of a bar of width w peaks at
// sigma = w / 2, image/gaussian_derivatives.h), ties to the smaller; -1 if
// there are none.
int MatchedRidgeScale(const std::vector<double>& ridge_sigmas, double width_px);

// Edge responses f_e at the boundary samples: out[s] for edge scale s of
// `frame` (FrameFeatures::scales), signed; points outside the region are
// left out of every scale.
std::vector<std::vector<float>> EdgeResponses(const image::FrameFeatures& frame,
                                              const std::vector<LimbSample>& samples);
// Ridge responses f_r at the axis samples, each at its matched ridge scale:
// out[s] holds those of ridge scale s (FrameFeatures::ridge_sigmas).
std::vector<std::vector<float>> RidgeResponses(const image::FrameFeatures& frame,
                                               const std::vector<LimbSample>& samples);

struct LimbScore {
  double edge = 0.0;   // sum of the edge log ratios (|f_e|, per scale)
  double ridge = 0.0;  // sum of the ridge log ratios
  int edge_samples = 0, ridge_samples = 0;
};
// The learned model's score of a limb placement (header comment). The model
// must hold the edge histograms of the frame's edge scales and the ridge
// histograms of its ridge scales (InputError naming the missing one).
LimbScore ScoreLimb(const image::FrameFeatures& frame, const Limb2d& limb,
                    const LikelihoodModel& model, const LimbSampling& sampling);
// The placeholder edge model's score of the same samples (edge_cue.h
// EdgeCue::SampleLogRatio of |f_e| at every edge scale): the baseline the
// learned model must beat.
double PlaceholderEdgeScore(const image::FrameFeatures& frame, const Limb2d& limb,
                            const EdgeModelOptions& model, const LimbSampling& sampling);

}  // namespace conetrack::likelihood
