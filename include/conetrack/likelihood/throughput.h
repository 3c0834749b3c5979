// The likelihood's throughput as the tracker's particle loop sees it: for
// every pose, forward kinematics, camera::ProjectBody and
// Likelihood::Evaluate, in parallel with the tracker's schedule, repeated
// until min_time_s has passed (at least once); and Evaluate alone on the
// projections of the last pass. `conetrack bench` reports it (evaluations
// per second, samples per evaluation, ns per sample).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "conetrack/body/body_model.h"
#include "conetrack/camera/camera.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/likelihood/likelihood.h"

namespace conetrack::likelihood {

struct Throughput {
  int64_t evaluations = 0;
  int64_t samples = 0;    // CueScore::num_samples summed
  double seconds = 0.0;   // wall time
  double checksum = 0.0;  // sum of the log-ratios (keeps the work from being optimised away)
};

struct ThroughputResult {
  Throughput full;             // FK + projection + likelihood
  Throughput likelihood_only;  // Evaluate alone
};

// `poses` NumDofs x N of `model`; `previous` the flow cue's previous body
// (or null).
ThroughputResult MeasureThroughput(const Likelihood& likelihood, const camera::Camera& camera,
                                   const body::BodyModel& model, const Eigen::MatrixXd& poses,
                                   const image::FrameFeatures& features,
                                   const camera::ProjectedBody* previous, double min_time_s);

}  // namespace conetrack::likelihood
