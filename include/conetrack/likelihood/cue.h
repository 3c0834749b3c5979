// The likelihood cue interface: one image cue's log likelihood ratio for one
// particle.
//
// Sidenbladh & Black (IJCV 2003, Sec. 3, Eq. 2) write the likelihood of an
// image given a pose as a product over the pixels x the body is projected to,
// of ratios of foreground to background probabilities of a filter response
// f(x):
//   p(I | pose) / p(I | background) = prod_x p_on(f(x)) / p_off(f(x)),
// so pixels no limb covers contribute a ratio of 1 and only the points a cue
// samples on the projected body need be looked at. A Cue returns the log of
// that product over its own samples; Likelihood (likelihood.h) adds the cues.
//
// Cues are stateless after construction and called concurrently from the
// particle loop: LogRatio must be thread-safe and deterministic.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "conetrack/camera/camera.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/image/gaussian_derivatives.h"

namespace conetrack::likelihood {

class OcclusionTest;

// What a cue may look at for one particle.
struct CueContext {
  const camera::Camera& camera;
  const camera::ProjectedBody& body;      // the particle's pose at t, projected
  const camera::ProjectedBody* previous;  // the same particle at t - 1 (flow), or null
  const image::FrameFeatures& frame;      // responses of frame t
  // Bit p set: score part p. A partitioned sampler (tracker.h) weighs the
  // particles by one limb's parts at a time; every part still occludes.
  uint64_t parts = ~uint64_t{0};
  // The occlusion test of `body` for `parts`, built once for all the cues by
  // Likelihood::Evaluate (occlusion.h WithOcclusionTest), or null: each cue then
  // builds its own. Either way the same answers.
  const OcclusionTest* occlusion = nullptr;
};

struct CueScore {
  // sum over the cue's samples of log p_on(f) - log p_off(f).
  double log_ratio = 0.0;
  // Number of filter responses scored (a point sampled at S scales counts S).
  int num_samples = 0;
};

class Cue {
 public:
  virtual ~Cue() = default;
  // The factory's name for the cue, e.g. "edge".
  virtual std::string_view Name() const = 0;
  // The score for one particle; thread-safe.
  virtual CueScore Score(const CueContext& context) const = 0;
  // log p(image | pose, fg) - log p(image | bg) over this cue's samples.
  double LogRatio(const CueContext& context) const { return Score(context).log_ratio; }
  // What FrameFeatures the cue reads: cues sharing a frame must agree.
  virtual bool NeedsSecondOrder() const = 0;
  // Adds what the cue reads to the options of the frame's features (e.g. the
  // ridge cue's ridge_sigmas, the flow cue's pyramid_levels, a learned edge
  // model's sigmas); the default sets second_order when NeedsSecondOrder().
  virtual void AddFeatureNeeds(image::FeatureOptions* options) const {
    options->second_order = options->second_order || NeedsSecondOrder();
  }
  // Whether the cue reads CueContext::previous and FrameFeatures::
  // previous_levels (the flow cue): the tracker then keeps them.
  virtual bool NeedsPreviousFrame() const { return false; }
};

// The names CreateCue knows, in a stable order.
std::vector<std::string> KnownCueNames();

}  // namespace conetrack::likelihood
