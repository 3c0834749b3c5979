// Samples of a motion prior from one start: what the prior believes, as in
// the figure of samples from the example-based prior in Sidenbladh, Black &
// Sigal (ECCV 2002, Fig. 3), drawn by `conetrack sample-prior`.
//
// Sample k: x_0 = InitMoving(previous, start) (or Init(start) without a
// previous pose), then x_f ~ p(x_f | x_{f-1}), f = 1..N, all from
// Rng(seed, {kPriorSampleStream, k}), so the samples are identical for a seed
// whatever the thread count.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "conetrack/body/body_pose.h"
#include "conetrack/core/options.h"
#include "conetrack/prior/motion_prior.h"

namespace conetrack::prior {

inline constexpr uint64_t kPriorSampleStream = 63;

struct PriorSamplesOptions {
  int frames = 1;                      // N, frames propagated after the start (>= 1)
  int samples = 10;                    // K, independent samples (>= 1)
  uint64_t seed = 1;                   // of every sample's stream
  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  // InputError naming the field unless frames >= 1 and samples >= 1.
  void Check() const;
};

// poses[k][f]: sample k at frame f = 0 (ToPose of the start latent) .. N.
// `previous` (one frame before `start`) gives the velocity (InitMoving);
// without it the start is at rest (Init). Calls options.Check(); an error of
// the prior in any sample is rethrown as an InputError.
std::vector<std::vector<body::BodyPose>> DrawPriorSamples(
    const MotionPrior& prior, const std::optional<body::BodyPose>& previous,
    const body::BodyPose& start, const PriorSamplesOptions& options);

}  // namespace conetrack::prior
