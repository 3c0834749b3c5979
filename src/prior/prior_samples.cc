#include "conetrack/prior/prior_samples.h"

#include <fmt/format.h>

#include <string>

#include "conetrack/core/error.h"
#include "conetrack/core/random.h"

namespace conetrack::prior {

void PriorSamplesOptions::VisitFields(OptionVisitor& v) {
  v.Integer("frames", &frames, Range::AtLeast(1), "N, frames propagated after the start");
  v.Integer("samples", &samples, Range::AtLeast(1), "K, number of samples");
  v.Seed("seed", &seed, "Random seed");
}

void PriorSamplesOptions::Check() const { CheckFieldsOf(*this, "prior samples"); }

std::vector<std::vector<body::BodyPose>> DrawPriorSamples(
    const MotionPrior& prior, const std::optional<body::BodyPose>& previous,
    const body::BodyPose& start, const PriorSamplesOptions& options) {
  options.Check();
  const int n = options.frames;
  std::vector<std::vector<body::BodyPose>> poses(options.samples);
  std::vector<std::string> failures(options.samples);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < options.samples; ++k) {
    try {
      Rng rng(options.seed, {kPriorSampleStream, static_cast<uint64_t>(k)});
      Eigen::VectorXd latent =
          previous ? prior.InitMoving(*previous, start, rng) : prior.Init(start, rng);
      poses[k].reserve(n + 1);
      poses[k].push_back(prior.ToPose(latent));
      for (int f = 1; f <= n; ++f) {
        latent = prior.Propagate(latent, rng);
        poses[k].push_back(prior.ToPose(latent));
      }
    } catch (const Error& e) {
      failures[k] = e.what();
    }
  }
  for (const std::string& f : failures)
    if (!f.empty()) throw InputError(f);
  return poses;
}

}  // namespace conetrack::prior
