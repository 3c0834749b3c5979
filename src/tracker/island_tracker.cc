#include "conetrack/tracker/island_tracker.h"

#include <cmath>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/timing.h"
#include "conetrack/tracker/estimates.h"

namespace conetrack::tracker {
namespace {

// The island whose MAP particle has the highest normalised weight (the first
// of equals): the mixture's MAP particle, every island weighing 1/K.
int MapIsland(const std::vector<StepResult>& islands) {
  int best = 0;
  for (size_t k = 1; k < islands.size(); ++k)
    if (islands[k].map_log_weight > islands[best].map_log_weight) best = static_cast<int>(k);
  return best;
}

// The mixture's mean joints, per-joint spread and ESS (header comment).
void CombineJoints(const std::vector<StepResult>& islands, PoseEstimate* out) {
  const double k = static_cast<double>(islands.size());
  out->mean_joints.setZero();
  for (const StepResult& r : islands) out->mean_joints += r.estimate.mean_joints / k;
  double inverse_ess = 0.0;
  for (int j = 0; j < body::kNumJoints; ++j) {
    double second_moment = 0.0;
    for (const StepResult& r : islands) {
      const double spread = r.estimate.joint_spread[j];
      second_moment += (spread * spread +
                        (r.estimate.mean_joints.col(j) - out->mean_joints.col(j)).squaredNorm()) /
                       k;
    }
    out->joint_spread[j] = std::sqrt(second_moment);
  }
  for (const StepResult& r : islands) inverse_ess += 1.0 / r.estimate.ess;
  out->ess = k * k / inverse_ess;
}

Eigen::VectorXd MeanOfMeanPoses(const body::BodyModel& model,
                                const std::vector<StepResult>& islands) {
  const int k = static_cast<int>(islands.size());
  Eigen::MatrixXd means(model.NumDofs(), k);
  for (int i = 0; i < k; ++i) means.col(i) = islands[i].estimate.mean_pose;
  return WeightedMeanPose(model, means, Eigen::VectorXd::Constant(k, -std::log(k)));
}

void CombineCounters(const std::vector<StepResult>& islands, StepResult* out) {
  const double k = static_cast<double>(islands.size());
  out->annealing_betas.assign(islands[0].annealing_betas.size(), 0.0);
  out->final_beta = 0.0;
  for (const StepResult& r : islands) {
    out->resampled = out->resampled || r.resampled;
    out->degenerate = out->degenerate || r.degenerate;
    out->estimate.degenerate = out->estimate.degenerate || r.estimate.degenerate;
    out->mean_samples += r.mean_samples / k;
    out->final_beta += r.final_beta / k;
    out->evaluations += r.evaluations;
    out->computed_evaluations += r.computed_evaluations;
    out->features_ms += r.features_ms;
    out->particles_ms += r.particles_ms;
    out->roi |= r.roi;  // an empty rectangle takes the other
    out->injected += r.injected;
    out->reinit_events.insert(out->reinit_events.end(), r.reinit_events.begin(),
                              r.reinit_events.end());
    for (size_t m = 0; m < out->annealing_betas.size() && m < r.annealing_betas.size(); ++m)
      out->annealing_betas[m] += r.annealing_betas[m] / k;
  }
}

}  // namespace

uint64_t IslandSeed(uint64_t seed, int island) {
  if (island == 0) return seed;
  // SplitMix64 (Steele, Lea & Flood, OOPSLA 2014): the island's own seed.
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(island);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

StepResult CombineIslandResults(const body::BodyModel& model, const camera::Camera& camera,
                                const std::vector<StepResult>& islands, int particles_per_island) {
  CONETRACK_CHECK(!islands.empty(), "no islands to combine");
  if (islands.size() == 1) return islands[0];
  StepResult out;
  out.frame = islands[0].frame;
  const int map = MapIsland(islands);
  out.estimate.map_pose = islands[map].estimate.map_pose;
  out.estimate.map_index = map * particles_per_island + islands[map].estimate.map_index;
  out.map_log_likelihood = islands[map].map_log_likelihood;
  out.reinit_judgements = islands[map].reinit_judgements;
  out.map_log_weight = islands[map].map_log_weight - std::log(static_cast<double>(islands.size()));
  out.estimate.mean_pose = MeanOfMeanPoses(model, islands);
  CombineJoints(islands, &out.estimate);
  Eigen::VectorXd evidence(islands.size());
  for (size_t k = 0; k < islands.size(); ++k) evidence[k] = islands[k].log_evidence;
  out.log_evidence = LogSumExp(evidence) - std::log(static_cast<double>(islands.size()));
  CombineCounters(islands, &out);
  for (int j = 0; j < body::kNumJoints; ++j) {
    Eigen::Vector2d px = Eigen::Vector2d::Zero();
    if (camera.Project(out.estimate.mean_joints.col(j), &px)) out.mean_joints_px.col(j) = px;
  }
  return out;
}

IslandTracker::IslandTracker(std::shared_ptr<const body::BodyModel> model,
                             const camera::Camera& camera, const TrackerOptions& options)
    : options_(options) {
  options_.Check();
  for (int k = 0; k < options_.islands; ++k) {
    TrackerOptions island = options_;
    island.seed = IslandSeed(options_.seed, k);
    islands_.push_back(std::make_unique<Tracker>(model, camera, island));
  }
}

void IslandTracker::Initialize(const body::BodyPose& pose) {
  for (auto& t : islands_) t->Initialize(pose);
  gathered_ = false;
}

void IslandTracker::Initialize(const body::BodyPose& previous, const body::BodyPose& pose) {
  for (auto& t : islands_) t->Initialize(previous, pose);
  gathered_ = false;
}

StepResult IslandTracker::Step(const cv::Mat& frame) {
  const cv::Mat grey = ToGrey(frame);
  // The islands read the same likelihood: the same options but the ROI.
  std::optional<image::FeatureOptions> needs = islands_[0]->BeginStep(frame);
  for (int k = 1; k < NumIslands(); ++k) {
    const std::optional<image::FeatureOptions> island_needs = islands_[k]->BeginStep(frame);
    if (needs) needs->roi |= island_needs->roi;
  }
  Timer timer;
  const image::FrameFeatures features =
      StepFeatures(grey, needs, islands_[0]->NeedsPreviousLevels(),
                   likelihood().NeedsPreviousFrame(), &previous_levels_);
  const double features_ms = 1e3 * timer.Seconds();
  std::vector<StepResult> results;
  results.reserve(islands_.size());
  for (auto& t : islands_) results.push_back(t->FinishStep(features));
  gathered_ = false;
  StepResult combined = CombineIslandResults(model(), camera(), results, options_.num_particles);
  combined.features_ms = features_ms;
  return combined;
}

const camera::ProjectedBody& IslandTracker::projected(int i) const {
  const int n = options_.num_particles;
  CONETRACK_CHECK(i >= 0 && i < NumParticles(), "particle {} of {}", i, NumParticles());
  return islands_[i / n]->projected(i % n);
}

const filter::ParticleSet& IslandTracker::particles() const {
  const filter::ParticleSet& first = islands_[0]->particles();
  const int k = NumIslands();
  if (k == 1) return first;
  if (gathered_) return particles_;
  const int n = first.size();
  particles_.Resize(first.latent_dim(), first.num_dofs(), n * k);
  for (int i = 0; i < k; ++i) {
    const filter::ParticleSet& p = islands_[i]->particles();
    particles_.latent.middleCols(i * n, n) = p.latent;
    particles_.poses.middleCols(i * n, n) = p.poses;
    particles_.log_weights.segment(i * n, n) =
        p.log_weights.array() - std::log(static_cast<double>(k));
  }
  gathered_ = true;
  return particles_;
}

}  // namespace conetrack::tracker
