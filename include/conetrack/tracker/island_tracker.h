// IslandTracker: K independent particle filters ("islands", Verge, Dubarry,
// Del Moral & Moulines, "On parallel implementation of sequential Monte
// Carlo methods: the island particle model", Statistics and Computing 2015)
// on the same video, each a Tracker of N particles with its own random
// streams, whose estimates are averaged with equal weights.
//
// Why. In a monocular view the likelihood leaves the limbs' depth and roll
// nearly free and has several modes there, while the annealing layers make
// one filter's particle set collapse onto one of them (ESS 1-7 of 1,000 after
// the final weighting on the synthetic walk): a filter's estimate is then
// close to one draw from the posterior's modes, and it changes from seed to
// seed. The average of K independent filters is the Monte Carlo mean over K
// such draws, nearer the posterior mean that the mean-squared joint error
// rewards; one filter of K N particles collapses all the same. (README,
// "Tracking accuracy": on the walk, five islands of 1,000 particles against
// one filter of 1,000.) The islands do not interact, and they are weighed
// equally, not by their evidence estimates as in the island model: an
// island's evidence says how well its search fitted what the image shows,
// not which depth mode is right, and exponentiated with a likelihood this
// sharp it would hand nearly all the weight to one island, i.e. one draw.
//
// Island k uses the seed IslandSeed(seed, k); island 0's is the seed itself,
// so that K = 1 is exactly the Tracker. Islands step one after another, each
// parallel over its particles (tracker.h), so results stay bit-identical for
// any number of threads. The islands share each frame's features, computed
// once over the union of the ROIs they ask for (Tracker::BeginStep): inside
// an island's own ROI they are the values it would compute itself, bit for
// bit, so island k is still the Tracker of its seed, at one feature
// computation a frame instead of K.
//
// The combined StepResult, for islands k = 1..K with estimates e_k:
//   mean_joints   (1/K) sum_k e_k.mean_joints (the mixture's mean, exactly);
//   joint_spread  sqrt((1/K) sum_k (s_k^2 + |m_k - m|^2)) per joint (the
//                 mixture's spread, exactly);
//   mean_pose     WeightedMeanPose of the K mean poses with equal
//                 weights (the mixture's mean for every DOF but the global
//                 rotation, which is the chordal mean of the islands' means);
//   map_pose      that of the island whose MAP particle has the highest
//                 normalised weight (the mixture's MAP particle), map_index
//                 k N + its index, map_log_likelihood that island's;
//   ess           the mixture's: K^2 / sum_k 1 / ess_k;
//   log_evidence  log((1/K) sum_k exp(log_evidence_k));
//   degenerate, resampled: any island's; evaluations, computed_evaluations,
//   particles_ms: sums; mean_samples, annealing_betas, final_beta: means; roi: the
//   union; features_ms: the shared computation's (IslandTracker::Step; 0 from
//   CombineIslandResults itself, which sums the islands').
#pragma once

#include <memory>
#include <vector>

#include "conetrack/tracker/tracker.h"

namespace conetrack::tracker {

// Seed of island k: `seed` for k = 0, else a SplitMix64 step of seed and k.
uint64_t IslandSeed(uint64_t seed, int island);

// Combines the islands' step results as described above.
StepResult CombineIslandResults(const body::BodyModel& model, const camera::Camera& camera,
                                const std::vector<StepResult>& islands, int particles_per_island);

class IslandTracker {
 public:
  // options.islands Trackers of options.num_particles each. Throws InputError
  // as Tracker does.
  IslandTracker(std::shared_ptr<const body::BodyModel> model, const camera::Camera& camera,
                const TrackerOptions& options);

  void Initialize(const body::BodyPose& pose);
  void Initialize(const body::BodyPose& previous, const body::BodyPose& pose);
  StepResult Step(const cv::Mat& frame);

  int NumIslands() const { return static_cast<int>(islands_.size()); }
  const Tracker& island(int k) const { return *islands_[k]; }
  // Every island's particles after the last Step, island after island, with
  // log-weights log(w~ / K) (the mixture's): K N columns. Gathered at the
  // first call after a Step, not at every Step (most runs never ask).
  const filter::ParticleSet& particles() const;
  int NumParticles() const { return NumIslands() * options_.num_particles; }
  const TrackerOptions& options() const { return options_; }
  const body::BodyModel& model() const { return island(0).model(); }
  const std::shared_ptr<const body::BodyModel>& shared_model() const {
    return island(0).shared_model();
  }
  const camera::Camera& camera() const { return island(0).camera(); }
  const likelihood::Likelihood& likelihood() const { return island(0).likelihood(); }
  // Tracker::reinit_chains of the islands (the same for all).
  const std::vector<body::LimbChain>* reinit_chains() const { return island(0).reinit_chains(); }
  // The projected body of particle i (of particles()) at the last Step.
  const camera::ProjectedBody& projected(int i) const;

 private:
  TrackerOptions options_;
  std::vector<std::unique_ptr<Tracker>> islands_;
  mutable filter::ParticleSet particles_;  // the islands' gathered (K > 1)
  mutable bool gathered_ = false;          // particles_ is of the last Step
  std::vector<cv::Mat> previous_levels_;  // the grey pyramid of the frame before
};

}  // namespace conetrack::tracker
