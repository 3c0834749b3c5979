// ParticleFilter: one sampling-importance-resampling step per frame
// (Sidenbladh, Black & Fleet, ECCV 2000, Sec. 5; Isard & Blake's
// Condensation, IJCV 1998), with partitioned annealing layers, over a
// ParticleSet and a pool of per-particle payloads. It knows nothing of bodies
// or images: the motion model (Dynamics), the payload computed from a pose
// (PayloadPool: the tracker's projected bodies) and the weighting function
// (Weigher: the tracker's likelihood) are its parameters.
//
// A step is a short list of named stages, run in this order:
//   Predict():
//     propagate  x_t^(i) ~ p(x_t | x_{t-1}^(i)) (Dynamics::Propagate); not on
//                the first frame after Initialize, whose estimate is the
//                initial state;
//     project    payload^(i) = PayloadPool::Project(pose^(i)) into its slot;
//   (the caller computes the frame's features from the payloads: the ROI)
//   Update(weigh, estimate):
//     weight     the partitioned annealing layers, then the final score
//                l^(i) = log p(I_t | pose^(i)) of every particle (Weigher);
//     [extension stages, AddStage: e.g. the re-initialisation of a lost
//                limb, which may replace particles through Inject];
//     estimate   log w^(i) = log w~_{t-1}^(i) + log g^(i) + beta_f l^(i),
//                normalised by log-sum-exp (log g: the weigher's untempered
//                factor, ParticleScore::log_factor, 0 unless it gives one); beta_f = 1, or with
//                final_survival > 0 the largest beta_f in (0, 1] that keeps ESS >= final_survival N
//                (AnnealingBeta). The cues' samples are summed as if
//                independent, which they are not (Roth, Sigal & Black,
//                "Gibbs likelihoods for Bayesian tracking", CVPR 2004), so
//                the full product leaves a few particles carrying the
//                estimate; beta_f is the temperature that keeps the set's
//                spread. Then the caller's estimator reads the weighted set;
//     resample   when ShouldResample says so, with the configured scheme,
//                leaving uniform weights.
// With partition_passes = 0 this is the plain SIR step. Otherwise, from the
// second frame, for pass k = 0..P-1 and each partition (a set of pose DOFs
// and the payload parts they move; the tracker's order is root, right leg,
// left leg, right arm, left arm, neck):
//   a. (k > 0) diffuse the partition's DOFs (Dynamics::Diffuse) with scale
//      annealing_diffusion * annealing_decay^(k-1) and reproject
//      (PayloadPool::Reproject, which may redo only what moved);
//   b. weigh by the partition's parts alone, tempered: log w~ + log g + beta l, with
//      beta in (0, 1] the largest that keeps ESS >= annealing_survival N
//      (the survival rate of Deutscher, Blake & Reid, "Articulated body
//      motion capture by annealed particle filtering", CVPR 2000);
//   c. resample (uniform weights after).
// This is partitioned sampling (MacCormick & Isard, "Partitioned sampling,
// articulated objects, and interface-quality hand tracking", ECCV 2000):
// a limb is selected without the noise of the other limbs.
//
// Copies. Particles resampled from the same one are identical until the next
// diffusion, so a layer scores one of each set of copies and gives the
// others its score (StepRecord::computed_evaluations): the same numbers,
// since a score depends on the payload only.
//
// Payload pool, copy on write. One slot per particle and, per particle, the
// index of its slot: a resampling copies indices, not payloads, so copies of
// a particle share a slot; a slot is copied (PayloadPool::Copy) only when one
// of the particles sharing it is about to be diffused or replaced, into the
// slots no particle refers to any more. The payloads and so every score are
// those of copying each payload at every resampling, bit for bit.
//
// Ancestry (keep_previous: a weigher that reads the previous frame, e.g. the
// flow cue). The pool of frame t - 1 is kept as it was at its last weighting
// (PayloadPool::KeepAsPrevious, an O(1) exchange) and each particle knows the
// slot of its ancestor there: the particle after t - 1's final weighting and
// resampling from which it was propagated, followed through every resampling
// of frame t. On the first frame there is no previous frame (previous slot
// -1).
//
// Extension point. An ExtensionStage runs between weight and estimate; it may
// call Inject to replace particles by new states. An injected particle gets a
// slot of its own (copied out of a shared one first, so the copies it leaves
// keep their payload), is projected and scored with the full weigher like
// every other, keeps the prior log-weight log w~_{t-1} of the particle it
// replaces, takes as its ancestor at t - 1 that of the particle the
// injection names, and is normalised with the others in the estimate stage.
// Replacing particles this way is a heuristic restart, not an importance-
// corrected mixture proposal: the estimate stage does not divide by a
// proposal density.
//
// Randomness (ARCHITECTURE.md, convention 10): particle i's propagation on
// frame t draws from Rng(seed, {t, i, 0}), its diffusion in layer m (1, 2,
// ...) from Rng(seed, {t, i, m}), the resampling of frame t from Rng(seed,
// {t, kResamplingStream}) and of layer m from Rng(seed, {t,
// kResamplingStream, m}). The particle loops run in parallel (OpenMP,
// dynamic chunks, scratch per thread: `thread` in the callbacks is
// omp_get_thread_num() < MaxThreads()); each particle's arithmetic does not
// depend on the thread and every reduction is sequential in particle order,
// so results are bit-identical for any number of threads.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/core/random.h"
#include "conetrack/filter/particle_set.h"
#include "conetrack/filter/resampling.h"

namespace conetrack::filter {

struct ParticleFilterOptions {
  // Number of particles N, in [1, 1e6].
  int num_particles = 1000;
  // Seed of every random stream.
  uint64_t seed = 1;
  ResamplingPolicy resampling;
  // Passes over the partitions per frame, in [0, 10]; 0 = plain SIR.
  int partition_passes = 2;
  // Target ESS / N of the intermediate layers, in (0, 1).
  double annealing_survival = 0.5;
  // Diffusion scale of the first pass over the partitions (times the
  // dynamics' one-frame spread), > 0, and its factor per further pass, in (0, 1].
  double annealing_diffusion = 0.5;
  double annealing_decay = 0.5;
  // Target ESS / N of the final weighting, in [0, 1); 0 = the plain weight,
  // beta_f = 1.
  double final_survival = 0.0;
  // The fields' table (core/options.h): particles, seed, partition_passes,
  // annealing {survival, diffusion, decay, final_survival}, resampling.
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field.
  void Check() const;
};

// The motion model as the filter sees it: a latent state per particle and
// the pose it maps to. Thread-safe; all randomness from rng.
class Dynamics {
 public:
  virtual ~Dynamics() = default;
  virtual int LatentDim() const = 0;
  virtual int PoseDim() const = 0;
  // pose = the pose of `latent`.
  virtual void ToPose(const Eigen::Ref<const Eigen::VectorXd>& latent,
                      Eigen::Ref<Eigen::VectorXd> pose) const = 0;
  // latent <- a draw of p(x_t | x_{t-1} = latent).
  virtual void Propagate(Eigen::Ref<Eigen::VectorXd> latent, Rng& rng) const = 0;
  // latent <- latent moved by noise of scale dof_scales[k] (times the
  // one-frame spread) on pose DOF k; 0 leaves a DOF alone.
  virtual void Diffuse(Eigen::Ref<Eigen::VectorXd> latent, const Eigen::VectorXd& dof_scales,
                       Rng& rng) const = 0;
};

// The per-particle payloads: the current frame's slots and the previous
// frame's, N of each. Project and Reproject are called concurrently for
// different slots.
class PayloadPool {
 public:
  virtual ~PayloadPool() = default;
  // Slot `slot` <- the payload of `pose`, with the scratch of `thread`.
  virtual void Project(const Eigen::Ref<const Eigen::VectorXd>& pose, int slot, int thread) = 0;
  // Slot `slot` holds the payload of `before`: make it that of `after`,
  // exactly as Project(after) would.
  virtual void Reproject(const Eigen::Ref<const Eigen::VectorXd>& before,
                         const Eigen::Ref<const Eigen::VectorXd>& after, int slot, int thread) = 0;
  // Slot `to` <- slot `from`.
  virtual void Copy(int from, int to) = 0;
  // The current slots become the previous frame's; the previous storage is
  // reused for the current frame (its contents are then overwritten).
  virtual void KeepAsPrevious() = 0;
};

// A set of pose DOFs moved together and the payload parts they move.
struct Partition {
  Eigen::VectorXd dofs;  // 1 for the partition's DOFs, else 0
  uint64_t parts = 0;    // bit p: part p has a DOF of the partition
};

struct ParticleScore {
  double log_likelihood = 0.0;  // log p(I | pose) up to a constant
  int num_samples = 0;          // image samples read
  // log g(pose) of a factor of the target that is not tempered: a prior on
  // the pose (the tracker's ground contact), which the annealing's beta must
  // not weaken along with the likelihood. A weighting uses
  // log w + log_factor + beta log_likelihood (beta chosen for that sum).
  double log_factor = 0.0;
};

// The weighting function: the score of the payload in `slot` for the parts
// `parts` (bit p: part p), with the previous frame's payload of the
// particle's ancestor in `previous_slot` (-1 when there is none). Called
// concurrently; must be thread-safe and deterministic. An empty Weigher means
// no likelihood: every score 0, no layers.
using Weigher = std::function<ParticleScore(int slot, int previous_slot, uint64_t parts)>;

// Reads the weighted set in the estimate stage (before resampling).
using Estimator = std::function<void(const ParticleSet& weighted)>;

// A new state for particle `index` (Inject).
struct Injection {
  int index = -1;          // the particle replaced
  Eigen::VectorXd latent;  // its new latent state
  int ancestor = -1;       // whose ancestor at t - 1 it takes; -1: index's own
};

struct StepRecord {
  int64_t frame = 0;          // frames stepped before this one
  double ess = 0.0;           // of the final weights
  double log_evidence = 0.0;  // NormalizedWeights::log_evidence of the final weighting
  bool degenerate = false;    // no finite log-likelihood: weights reset to uniform
  bool resampled = false;
  double mean_samples = 0.0;            // image samples per evaluation, mean over the particles
  int evaluations = 0;                  // weigher calls this frame, copies included
  int computed_evaluations = 0;         // of them computed; the others are copies' (same score)
  int injected = 0;                     // particles replaced by extension stages
  std::vector<double> annealing_betas;  // beta of each intermediate layer
  double final_beta = 1.0;
  // Wall time of each stage in the order run: propagate, project, weight,
  // the extension stages by name, estimate, resample (ms).
  std::vector<std::pair<std::string, double>> stage_ms;
  double StageMs(std::string_view name) const;  // 0 if it did not run
};

class ParticleFilter;

class ExtensionStage {
 public:
  virtual ~ExtensionStage() = default;
  virtual std::string_view Name() const = 0;
  // Runs after the weight stage: filter.particles() holds the frame's states
  // with their prior log-weights, filter.log_likelihoods() their scores. May
  // call filter.Inject.
  virtual void Run(ParticleFilter& filter) = 0;
};

class ParticleFilter {
 public:
  // The dynamics and the pool must outlive the filter; the pool holds N =
  // options.num_particles slots of each frame. keep_previous: keep the
  // previous frame's payloads and the ancestry (header comment). Throws
  // InputError on bad options.
  ParticleFilter(const ParticleFilterOptions& options, const Dynamics& dynamics, PayloadPool& pool,
                 std::vector<Partition> partitions, bool keep_previous);

  // Every particle at `latent`, uniform weights; the next step is frame 0.
  void Initialize(const Eigen::VectorXd& latent);
  // The propagate and project stages. InternalError before Initialize or
  // twice without Update.
  void Predict();
  // The weight, extension, estimate and resample stages; `estimate` may be
  // empty. InternalError without Predict.
  StepRecord Update(const Weigher& weigh, const Estimator& estimate);

  // Appends an extension stage (run in the order added).
  void AddStage(std::unique_ptr<ExtensionStage> stage);
  // Replaces particles (from an extension stage only: InternalError
  // elsewhere), as the header comment says. The indices must be distinct.
  void Inject(const std::vector<Injection>& injections);

  const ParticleFilterOptions& options() const { return options_; }
  const ParticleSet& particles() const { return particles_; }
  int size() const { return particles_.size(); }
  // Scores of the last Update (before resampling).
  const Eigen::VectorXd& log_likelihoods() const { return log_likelihoods_; }
  // Their untempered factors (ParticleScore::log_factor); all 0 unless the
  // weigher gives any.
  const Eigen::VectorXd& log_factors() const { return log_factors_; }
  // Particle i's slot in the pool, and its ancestor's in the previous
  // frame's pool (-1 when none): as of the last weighting.
  int slot(int i) const;
  int previous_slot(int i) const;
  bool has_previous() const { return has_previous_; }
  int64_t frame() const { return frame_; }
  int NumPartitions() const { return static_cast<int>(partitions_.size()); }
  // Weigher calls per particle on every frame after the first (which has
  // one): partition_passes x NumPartitions() + 1.
  int LayersPerFrame() const { return options_.partition_passes * NumPartitions() + 1; }
  // Threads of the particle loops (the `thread` of the pool's calls is below).
  int MaxThreads() const { return max_threads_; }

  static constexpr uint64_t kResamplingStream = 0xFFFFFFFFull;

 private:
  void Propagate();
  void ProjectAll();
  void Weight(const Weigher& weigh, StepRecord* record);
  int Weigh(const Weigher& weigh, uint64_t parts);
  void PartitionedLayers(const Weigher& weigh, StepRecord* record);
  void DiffuseAndReproject(const Partition& partition, double scale, int layer);
  double ResampleLayer(int layer);  // returns beta
  void UnshareSlots();
  int FreeSlotFor(int i, std::vector<int>* references);
  void EstimateStage(const Estimator& estimate, StepRecord* record);
  void ResampleStage(StepRecord* record);
  int PreviousSlotOf(int i) const;

  ParticleFilterOptions options_;
  const Dynamics& dynamics_;
  PayloadPool& pool_;
  std::vector<Partition> partitions_;
  std::vector<std::unique_ptr<ExtensionStage>> stages_;
  int max_threads_ = 1;
  ParticleSet particles_;
  Eigen::VectorXd log_likelihoods_;
  Eigen::VectorXd log_factors_;
  bool has_factors_ = false;  // some log_factors_ entry is not 0 this frame
  // log_weights + log_factors_ (exactly log_weights when there are none).
  Eigen::VectorXd FactoredLogWeights() const;
  Eigen::VectorXi num_samples_;
  // slot_[i]: particle i's slot; UnshareSlots' scratch.
  std::vector<int> slot_, slot_scratch_, sharing_, copy_from_;
  std::vector<char> slot_used_;
  std::vector<Eigen::VectorXd> pose_before_;  // per thread
  // same_as_[i] <= i: the first particle of which particle i is an exact copy
  // (resampled from the same particle since the last diffusion), or i.
  std::vector<int> same_as_, same_as_scratch_, first_copy_;
  // The previous frame: its slots in the order of its last weighting, and
  // previous_index_[i] the particle of that order that is i's ancestor.
  bool keep_previous_ = false;
  bool has_previous_ = false;
  std::vector<int> previous_slot_, previous_index_, previous_index_scratch_;
  std::vector<int> selected_;       // the last step's final selection (identity if none)
  const Weigher* weigh_ = nullptr;  // during the extension stages (Inject)
  StepRecord* record_ = nullptr;    // likewise
  int64_t frame_ = 0;
  bool initialized_ = false;
  bool predicted_ = false;
};

}  // namespace conetrack::filter
