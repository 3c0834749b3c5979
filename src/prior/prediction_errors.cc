#include "conetrack/prior/prediction_errors.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/random.h"

namespace conetrack::prior {
namespace {

// MPJPE (mm) of two skeletons, absolute and root-relative.
struct JointError {
  double abs_mm = 0.0;
  double rr_mm = 0.0;
};

JointError Mpjpe(const body::Joints3d& a, const body::Joints3d& b) {
  JointError e;
  for (int j = 0; j < body::kNumJoints; ++j) {
    e.abs_mm += (a.col(j) - b.col(j)).norm();
    e.rr_mm += ((a.col(j) - a.col(0)) - (b.col(j) - b.col(0))).norm();
  }
  e.abs_mm /= body::kNumJoints;
  e.rr_mm /= body::kNumJoints;
  return e;
}

// errors[k * num_h + i] (sample k at horizon i) reduced over the samples,
// with the held-still error of the start t.
PredictionSums Reduce(const std::vector<JointError>& errors, int n, int num_h, int i,
                      const JointError& still) {
  PredictionSums s;
  double best = std::numeric_limits<double>::infinity();
  double best_rr = best;
  for (int k = 0; k < n; ++k) {
    const JointError& e = errors[static_cast<size_t>(k) * num_h + i];
    s.mean += e.abs_mm;
    s.mean_rr += e.rr_mm;
    best = std::min(best, e.abs_mm);
    best_rr = std::min(best_rr, e.rr_mm);
  }
  s.mean /= n;
  s.mean_rr /= n;
  s.best = best;
  s.best_rr = best_rr;
  s.still = still.abs_mm;
  s.still_rr = still.rr_mm;
  return s;
}

}  // namespace

namespace {

// "1,10" -> {1, 10}, sorted; InputError for a horizon that is not a whole
// number >= 1 or is given twice.
std::vector<int> ParseHorizons(const std::string& text) {
  std::vector<int> horizons;
  for (size_t at = 0; at <= text.size();) {
    const size_t end = std::min(text.find(',', at), text.size());
    const std::string piece = text.substr(at, end - at);
    const double h = ParseNumber(piece, "a horizon");
    if (!(h >= 1 && h == std::floor(h) && h <= std::numeric_limits<int>::max()))
      throw InputError(fmt::format("a horizon must be a whole number >= 1 frame (got {})", piece));
    horizons.push_back(static_cast<int>(h));
    at = end + 1;
  }
  std::sort(horizons.begin(), horizons.end());
  if (std::adjacent_find(horizons.begin(), horizons.end()) != horizons.end())
    throw InputError("a horizon is given twice");
  return horizons;
}

}  // namespace

void PredictionOptions::VisitFields(OptionVisitor& v) {
  v.Integer("samples", &samples, Range::AtLeast(1), "N, samples per start");
  v.Text(
      "horizons", "Horizons h in frames (>= 1), comma-separated",
      [this] { return fmt::format("{}", fmt::join(horizons, ",")); },
      [this](const std::string& text) { horizons = ParseHorizons(text); });
  v.Integer("stride", &stride, Range::AtLeast(1), "S, frames between start frames");
  v.Seed("seed", &seed, "Random seed");
}

void PredictionOptions::Check() const {
  CheckFieldsOf(*this, "prior prediction");
  if (horizons.empty()) throw InputError("prior prediction: horizons is empty");
  for (size_t i = 0; i < horizons.size(); ++i)
    if (horizons[i] < 1 || (i > 0 && horizons[i] <= horizons[i - 1]))
      throw InputError(fmt::format(
          "prior prediction: horizons must be >= 1 frame and strictly increasing (got {})",
          fmt::join(horizons, ",")));
}

void PredictionSums::Add(const PredictionSums& o) {
  mean += o.mean;
  best += o.best;
  still += o.still;
  mean_rr += o.mean_rr;
  best_rr += o.best_rr;
  still_rr += o.still_rr;
}

TrialPrediction EvaluateTrialPrediction(const MotionPrior& prior,
                                        const std::shared_ptr<const body::BodyModel>& model,
                                        const MotionTrial& trial, int trial_index,
                                        const PredictionOptions& options) {
  const int h_max = options.horizons.back();
  const int num_h = static_cast<int>(options.horizons.size());
  TrialPrediction result{trial.name, trial.motion_type, trial.NumFrames(), 0, {}};
  result.sums.resize(num_h);
  if (trial.NumFrames() < h_max + 2)
    throw InputError(trial.name, 0,
                     fmt::format("{} frames at {:g} Hz is too short for horizons up to {} (a "
                                 "start t >= 1 needs t + {} < frames, i.e. at least {} frames)",
                                 trial.NumFrames(), trial.fps, h_max, h_max, h_max + 2));
  std::vector<body::BodyPose> poses;
  std::vector<body::Joints3d> joints;
  for (const Eigen::VectorXd& q : trial.poses) {
    poses.emplace_back(model, q);
    joints.push_back(body::JointPositions(poses.back()));
  }
  const int n = options.samples;
  std::vector<JointError> errors(static_cast<size_t>(n) * num_h);
  std::vector<std::string> failures(n);
  const auto trial_id = static_cast<uint64_t>(trial_index);
  int start_index = 0;
  for (int t = 1; t + h_max < trial.NumFrames(); t += options.stride, ++start_index) {
    const auto start_id = static_cast<uint64_t>(start_index);
    Rng init_rng(options.seed, {kPredictionInitStream, trial_id, start_id});
    const Eigen::VectorXd start = prior.InitMoving(poses[t - 1], poses[t], init_rng);
#pragma omp parallel for schedule(static)
    for (int k = 0; k < n; ++k) {
      try {
        Rng rng(options.seed,
                {kPredictionSampleStream, trial_id, start_id, static_cast<uint64_t>(k)});
        Eigen::VectorXd latent = start;
        int next = 0;
        for (int step = 1; step <= h_max; ++step) {
          latent = prior.Propagate(latent, rng);
          if (step == options.horizons[next])
            errors[static_cast<size_t>(k) * num_h + next++] =
                Mpjpe(body::JointPositions(prior.ToPose(latent)), joints[t + step]);
        }
      } catch (const Error& e) {
        failures[k] = e.what();
      }
    }
    for (const std::string& f : failures)
      if (!f.empty()) throw InputError(fmt::format("{}, start frame {}: {}", trial.name, t, f));
    for (int i = 0; i < num_h; ++i)
      result.sums[i].Add(
          Reduce(errors, n, num_h, i, Mpjpe(joints[t], joints[t + options.horizons[i]])));
  }
  result.starts = start_index;
  return result;
}

PredictionEvaluation EvaluatePrediction(const MotionPrior& prior,
                                        const std::shared_ptr<const body::BodyModel>& model,
                                        const std::vector<MotionTrial>& trials,
                                        const PredictionOptions& options,
                                        const std::function<void(int)>& on_trial) {
  options.Check();
  PredictionEvaluation evaluation;
  evaluation.overall.resize(options.horizons.size());
  for (size_t i = 0; i < trials.size(); ++i) {
    evaluation.trials.push_back(
        EvaluateTrialPrediction(prior, model, trials[i], static_cast<int>(i), options));
    for (size_t h = 0; h < evaluation.overall.size(); ++h)
      evaluation.overall[h].Add(evaluation.trials.back().sums[h]);
    evaluation.overall_starts += evaluation.trials.back().starts;
    if (on_trial) on_trial(static_cast<int>(i));
  }
  return evaluation;
}

}  // namespace conetrack::prior
