// How well a motion prior predicts held-out motion capture, h frames ahead of
// two known frames (`conetrack evaluate-prior`). Sidenbladh, Black & Sigal
// (ECCV 2002, Sec. 5) compare priors this way, by prediction from mocap.
//
// For a trial with true poses q_0 .. q_{T-1} and a start frame t (t = 1,
// 1 + S, ... while t + H < T, H the largest horizon), the particle starts at
// x_t = InitMoving(q_{t-1}, q_t) (one latent per start) and N samples
// x^(k)_{t+h} ~ p(x_{t+h} | x_t) are drawn by h applications of Propagate.
// The error of sample k at horizon h is the MPJPE of its 15 joints against
// those of q_{t+h}:
//   e_k(t, h)    = (1/15) sum_j || J_j(ToPose(x^(k)_{t+h})) - J_j(q_{t+h}) ||
//   e_k^rr(t, h) the same with each skeleton's pelvis subtracted;
// summed over starts per horizon as
//   mean       = (1/N) sum_k e_k(t, h),
//   best of N  = min_k e_k(t, h),
//   held still = MPJPE(q_t, q_{t+h}) (no motion at all).
// Divided by the number of starts these are the per-trial means; the overall
// means divide the sums over all trials by all their starts. Best of N is
// what a particle filter with N particles could reach at best; the mean is
// the spread of the prior.
//
// Randomness: the start's latent from Rng(seed, {kPredictionInitStream,
// trial, start}), sample k's propagation from Rng(seed,
// {kPredictionSampleStream, trial, start, k}); samples run in parallel
// (OpenMP) and are reduced in a fixed order, so the numbers are
// bit-identical for a seed whatever the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/core/options.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/prior/motion_trial.h"

namespace conetrack::prior {

inline constexpr uint64_t kPredictionInitStream = 61;
inline constexpr uint64_t kPredictionSampleStream = 62;

struct PredictionOptions {
  int samples = 100;                 // N per start, >= 1
  std::vector<int> horizons{1, 10};  // h in frames: >= 1, strictly increasing
  int stride = 10;                   // S, frames between start frames, >= 1
  uint64_t seed = 1;
  // The fields' table (core/options.h); horizons is text, "1,10" (sorted
  // when set; InputError for a horizon < 1 or given twice).
  void VisitFields(OptionVisitor& v);
  // InputError naming the field otherwise.
  void Check() const;
};

// Sums over starts at one horizon (MPJPE, mm), absolute and root-relative.
struct PredictionSums {
  double mean = 0, best = 0, still = 0;
  double mean_rr = 0, best_rr = 0, still_rr = 0;
  void Add(const PredictionSums& o);
};

struct TrialPrediction {
  std::string name;
  std::string type;  // the trial's motion_type
  int frames = 0;
  int starts = 0;
  std::vector<PredictionSums> sums;  // per horizon of the options
};

struct PredictionEvaluation {
  std::vector<TrialPrediction> trials;
  std::vector<PredictionSums> overall;  // the trials' sums added
  int overall_starts = 0;
};

// The errors of one trial (index `trial_index` in the streams) of poses of
// `model`. InputError naming the trial when it has fewer than H + 2 frames;
// an error of the prior is rethrown as an InputError naming trial and start.
TrialPrediction EvaluateTrialPrediction(const MotionPrior& prior,
                                        const std::shared_ptr<const body::BodyModel>& model,
                                        const MotionTrial& trial, int trial_index,
                                        const PredictionOptions& options);

// Every trial in order (trial i is stream index i); `on_trial` (may be
// empty) is called after each. Calls options.Check().
PredictionEvaluation EvaluatePrediction(const MotionPrior& prior,
                                        const std::shared_ptr<const body::BodyModel>& model,
                                        const std::vector<MotionTrial>& trials,
                                        const PredictionOptions& options,
                                        const std::function<void(int)>& on_trial = {});

}  // namespace conetrack::prior
