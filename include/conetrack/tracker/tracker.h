// The tracker: one sampling-importance-resampling step of the particle
// filter per video frame (Sidenbladh, Black & Fleet, ECCV 2000, Sec. 5;
// Isard & Blake's Condensation, IJCV 1998), composing the motion prior, the
// image features, the likelihood and the filter. No file I/O.
//
// Step(frame t), with particles {x^(i), w^(i)} from frame t - 1:
//   1. propagate  x_t^(i) ~ p(x_t | x_{t-1}^(i))  (MotionPrior::Propagate); on
//      the first frame after Initialize the particles stay at the initial
//      state, so frame 0's estimate is the initial pose;
//   2. project    pose^(i) = ToPose(x_t^(i)), forward kinematics, every cone
//      projected (camera::ProjectBody);
//   3. features   FrameFeatures of frame t once, in the ROI = union of the
//      particles' part boxes grown by roi_margin_px (the region around the
//      predicted body; pixels outside it can score no particle);
//   4. weight     log w_t^(i) = log w~_{t-1}^(i) + beta_f log p(I_t | pose^(i))
//      (likelihood::Likelihood), normalised by log-sum-exp; beta_f = 1, or
//      with final_survival > 0 the largest beta_f in (0, 1] that keeps ESS
//      >= final_survival N, as an annealing layer's (b. below). The cues'
//      samples are summed as if independent, which they are not (Roth, Sigal
//      & Black, "Gibbs likelihoods for Bayesian tracking", CVPR 2004), so
//      the full product leaves a few particles carrying the estimate;
//      beta_f is the temperature that keeps the set's spread, chosen per
//      frame and whatever the likelihood's scale;
//   5. estimate   mean pose, MAP particle, joint spread, ESS
//      (filter::ComputeEstimate) from the weighted set;
//   6. resample   when filter::ShouldResample says so, with the configured
//      scheme, leaving uniform weights.
// With partition_passes = 0 this is Sidenbladh, Black & Fleet's plain SIR
// step. Otherwise partitioned annealing layers run between steps 3 and 4
// (from the second frame): for pass k = 0..P-1 and for each partition of the
// body in the order root (global translation and rotation), right leg, left
// leg, right arm, left arm, neck,
//   a. (k > 0) move the partition's DOFs by MotionPrior::Diffuse with scale
//      annealing_diffusion * annealing_decay^(k-1) times the prior's
//      one-frame spread, and project again the parts whose DOFs (or an
//      ancestor's) changed (camera::ReprojectParts; the others keep their
//      projection, which is bit for bit what projecting them again gives);
//   b. weigh by the likelihood of the partition's parts alone
//      (CueContext::parts), tempered: log w~ + beta log p_partition, with
//      beta in (0, 1] the largest that keeps ESS >= annealing_survival N
//      (bisection; the survival rate of Deutscher, Blake & Reid, "Articulated
//      body motion capture by annealed particle filtering", CVPR 2000);
//   c. resample (the particles then have uniform weights).
// Particles resampled from the same one are identical until the next
// diffusion (pass 0 has none, nor has the final weighting after the last
// layer's resampling), so a layer scores one of each set of copies and gives
// the others its score (StepResult::computed_evaluations): the same numbers,
// since a score depends on the projected pose only.
// This is partitioned sampling (MacCormick & Isard, "Partitioned sampling,
// articulated objects, and interface-quality hand tracking", ECCV 2000),
// which the kinematic tree allows because a limb's edges depend on its own
// DOFs and the root's: a limb is selected without the noise of the other
// limbs. The edge likelihood's peak is a few pixels wide in a 25-D space, and
// one propagation step, moving all DOFs at once, seldom lands in it: plain
// SIR collapses onto one particle a frame and drifts. Each layer costs one
// (partial) likelihood evaluation per particle: LayersPerFrame() in all.
// Degenerate weights (no finite log-likelihood) keep the particles with
// uniform weights and flag the frame (filter/weights.h).
//
// The previous frame (a cue that reads it, likelihood::Cue::
// NeedsPreviousFrame: the flow cue). Only then the tracker keeps the grey
// pyramid of frame t - 1 (FrameFeatures::previous_levels) and, for each
// particle, the projected body of its ancestor at the end of frame t - 1:
// the particle after t - 1's final weighting and resampling from which it
// was propagated, followed through every resampling of frame t (the
// partitioned layers' and the final one), so that a layer's copies of a
// particle share its previous body. The bodies of frame t - 1 are kept as
// they are (an O(1) exchange of buffers) with an index per particle into
// them; nothing grows over the frames.
//
// Storage of the projected bodies (a few kB each): a pool with one slot per
// particle and, per particle, the index of its slot. A resampling copies the
// indices, not the bodies, so copies of a particle share a slot; a slot is
// copied only when one of the particles sharing it is about to be diffused
// (copy on write, before the parallel diffusion, into the slots no particle
// refers to any more). The bodies and so every score are those of copying
// each body at every resampling, bit for bit; what is saved is the copying
// (pass 0's layers copy nothing, a diffusion layer only its duplicates). The first frame after
// Initialize has no previous frame: the flow cue scores 0 there.
//
// Randomness (ARCHITECTURE.md, convention 10): particle i's propagation on
// frame t draws from Rng(seed, {t, i, 0}), its diffusion in layer m (1, 2,
// ...) from Rng(seed, {t, i, m}), the resampling of frame t from Rng(seed,
// {t, kResamplingStream}) and of layer m from Rng(seed, {t,
// kResamplingStream, m}). Propagation, projection, diffusion and weighting
// run in parallel over the particles (OpenMP, dynamic chunks of particles,
// one set of scratch buffers per thread); each particle's arithmetic does not
// depend on the thread and every reduction is sequential in particle order,
// so results are bit-identical for any number of threads.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/camera/camera.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/filter/estimates.h"
#include "conetrack/filter/particle_set.h"
#include "conetrack/filter/resampling.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/likelihood/likelihood.h"
#include "conetrack/prior/motion_prior.h"

namespace conetrack::tracker {

// The motion prior a tracker uses unless told otherwise: the constant-
// velocity prior with its root at constant velocity and its joints a random
// walk (ConstantVelocityOptions::joint_velocity_damping = 0), velocity noise
// 0.3 times the prior's defaults. On the synthetic walk (tests/tracker,
// seeds 11-14) the prior's own defaults let the selected particles' limb
// velocities, mostly noise, carry them off the limbs within a second; these
// keep them on (see the tracking issue's closing note for the figures).
prior::MotionPriorOptions DefaultTrackingPrior();

struct TrackerOptions {
  // Number of particles N, in [1, 1e6].
  int num_particles = 1000;
  // Seed of every random stream.
  uint64_t seed = 1;
  prior::MotionPriorOptions prior = DefaultTrackingPrior();
  likelihood::LikelihoodOptions likelihood;
  filter::ResamplingPolicy resampling;
  // Scales of the Gaussian-derivative features (px). A learned edge model
  // replaces them with its own edge scales (EdgeCue::AddFeatureNeeds).
  std::vector<double> feature_sigmas = {1.0, 2.0, 4.0};
  // Growth of the features' ROI around the particles' boxes (px), >= 0.
  double roi_margin_px = 24.0;
  // Passes over the partitions per frame, in [0, 10]; 0 = plain SIR.
  int partition_passes = 2;
  // Target ESS / N of the intermediate layers, in (0, 1).
  double annealing_survival = 0.5;
  // Diffusion scale of the first pass over the partitions (times the
  // prior's one-frame spread), > 0, and its factor per further pass, in (0, 1].
  double annealing_diffusion = 0.5;
  double annealing_decay = 0.5;
  // Target ESS / N of the final weighting (step 4), in [0, 1); 0 = the
  // plain weight, beta_f = 1.
  double final_survival = 0.0;
  // Independent filters ("islands") of num_particles each, in [1, 64]: read
  // by IslandTracker (island_tracker.h); a Tracker is one island.
  int islands = 1;
  // Throws InputError naming the field.
  void Check() const;
};

struct StepResult {
  int64_t frame = 0;                  // frames stepped before this one
  filter::PoseEstimate estimate;      // from the weighted set, before resampling
  Eigen::Matrix<double, 2, body::kNumJoints> mean_joints_px =
      Eigen::Matrix<double, 2, body::kNumJoints>::Zero();  // projections of estimate.mean_joints
  double map_log_likelihood = 0.0;    // log-likelihood of the MAP particle
  double map_log_weight = 0.0;        // its normalised log-weight (IslandTracker)
  double log_evidence = 0.0;          // NormalizedWeights::log_evidence
  bool resampled = false;
  bool degenerate = false;            // no finite log-likelihood: weights reset to uniform
  double mean_samples = 0.0;          // image samples per likelihood evaluation, mean
  int evaluations = 0;                // likelihood evaluations this frame (N x layers)
  int computed_evaluations = 0;       // of them computed; the others are of copies of a
                                      // particle computed in the same layer (same score)
  std::vector<double> annealing_betas;  // beta_m of the intermediate layers
  double final_beta = 1.0;              // beta_f of the final weighting (step 4)
  cv::Rect roi;                       // where the features were computed
  double features_ms = 0.0;           // wall time of the feature computation
  double particles_ms = 0.0;          // wall time of propagation, projection and likelihood
};

class Tracker {
 public:
  // Throws InputError on bad options (options.Check()) or a prior that
  // cannot be built for `model`.
  Tracker(std::shared_ptr<const body::BodyModel> model, const camera::Camera& camera,
          const TrackerOptions& options);

  // Every particle at prior.Init(pose), uniform weights. Throws InputError
  // when the pose is of another model or outside its limits.
  void Initialize(const body::BodyPose& pose);
  // Every particle at prior.InitMoving(previous, pose): a start from two
  // known frames, so that a prior with a velocity starts moving (the
  // constant-velocity prior otherwise starts at rest and lags a walker).
  void Initialize(const body::BodyPose& previous, const body::BodyPose& pose);

  // One step on the next frame (CV_8UC1 grey or CV_8UC3 BGR of the camera's
  // image size; InputError otherwise). Initialize first (InternalError if not).
  StepResult Step(const cv::Mat& frame);

  // Step in its two halves, so that the trackers of one frame can share its
  // features (IslandTracker). BeginStep checks the frame's size (InputError;
  // its type is the caller's to check, as ToGrey does), propagates and
  // projects the particles, and returns the features they need: the ROI
  // their projections cover plus roi_margin_px, the cues' scales and
  // derivatives; std::nullopt when the likelihood has no cue (nothing to
  // compute). FinishStep weighs the particles with `features` and resamples.
  // The features' ROI must contain the one asked for: a larger ROI holds the
  // same values inside it, bit for bit, because the filters read the image
  // around the ROI and not its border (image/gaussian_derivatives.h), so the
  // result is Step's. When NeedsPreviousLevels() (between the two calls),
  // features.previous_levels must be the levels of the frame before.
  // InternalError when the calls are out of order or the features do not fit.
  std::optional<image::FeatureOptions> BeginStep(const cv::Mat& frame);
  StepResult FinishStep(const image::FrameFeatures& features);
  // Whether the likelihood reads the frame before this one (the flow cue
  // after the first frame): valid between BeginStep and FinishStep.
  bool NeedsPreviousLevels() const { return has_previous_; }

  const filter::ParticleSet& particles() const { return particles_; }
  const body::BodyModel& model() const { return *model_; }
  const std::shared_ptr<const body::BodyModel>& shared_model() const { return model_; }
  const camera::Camera& camera() const { return camera_; }
  const TrackerOptions& options() const { return options_; }
  const prior::MotionPrior& motion_prior() const { return *prior_; }
  const likelihood::Likelihood& likelihood() const { return likelihood_; }
  int NumPartitions() const { return static_cast<int>(partitions_.size()); }
  // Likelihood evaluations per particle on every frame after the first
  // (which has one): partition_passes x NumPartitions() + 1.
  int LayersPerFrame() const { return options_.partition_passes * NumPartitions() + 1; }
  // Log-likelihoods of the particles at the last Step (before resampling).
  const Eigen::VectorXd& log_likelihoods() const { return log_likelihoods_; }
  // The projected body of particle i at the last Step (before resampling).
  const camera::ProjectedBody& projected(int i) const;
  // The previous body particle i of projected(i) was weighed with at the last
  // Step (its ancestor's projection at the end of the frame before), or null
  // when the likelihood reads no previous frame or there was none (the first
  // frame).
  const camera::ProjectedBody* previous_body(int i) const;

  static constexpr uint64_t kResamplingStream = 0xFFFFFFFFull;

  // A set of DOFs moved together and the parts they move.
  struct Partition {
    Eigen::VectorXd dofs;  // 1 for the partition's DOFs, else 0
    uint64_t parts = 0;    // bit p: part p has a DOF of the partition
  };

 private:
  void InitializeFrom(const Eigen::VectorXd& latent);
  // Forward kinematics and projection of particle i into its slot (which it
  // must not share), with the calling thread's buffers.
  void ProjectParticle(int i);
  // Gives every particle a slot of its own: the first particle (in index
  // order) of those sharing a slot keeps it, the others get copies of it in
  // the unreferenced slots, in increasing order (copied in parallel).
  void UnshareSlots();
  void PropagateAndProject(bool propagate);
  cv::Rect FeatureRoi() const;
  // Scores the particles (those that are copies of an earlier one get its
  // score); returns how many were computed.
  int Weigh(const image::FrameFeatures& features, uint64_t parts);
  void DiffuseAndProject(const Partition& partition, double scale, int layer);
  double ResampleByPartition(int layer);  // returns beta
  double FinalBeta() const;               // beta_f of step 4 (header comment)
  void PartitionedLayers(const image::FrameFeatures& features, StepResult* result);

  std::shared_ptr<const body::BodyModel> model_;
  camera::Camera camera_;
  TrackerOptions options_;
  std::unique_ptr<prior::MotionPrior> prior_;
  likelihood::Likelihood likelihood_;
  filter::ParticleSet particles_;
  // The pool of projected bodies and particle i's slot in it (header
  // comment). UnshareSlots' scratch: the particles that shared a slot with
  // an earlier one, and that slot.
  std::vector<camera::ProjectedBody> bodies_;
  std::vector<int> slot_, slot_scratch_, sharing_, copy_from_;
  std::vector<char> slot_used_;
  std::vector<std::vector<Eigen::Isometry3d>> world_from_part_;  // per thread
  std::vector<Eigen::VectorXd> pose_before_;                     // per thread, DiffuseAndProject
  std::vector<Partition> partitions_;
  Eigen::VectorXd log_likelihoods_;
  Eigen::VectorXi num_samples_;
  // same_as_[i] <= i: the first particle of which particle i is an exact copy
  // (resampled from the same particle since the last diffusion), or i.
  std::vector<int> same_as_, same_as_scratch_, first_copy_;
  // The previous frame, when likelihood_.NeedsPreviousFrame() (header
  // comment): the pool of frame t - 1 with its slots in the order of its
  // last weighting, previous_index_[i] the particle of that order that is
  // particle i's ancestor, and the grey pyramid of frame t - 1.
  bool keep_previous_ = false;
  bool has_previous_ = false;  // previous_bodies_ and previous_levels_ are of frame t - 1
  std::vector<camera::ProjectedBody> previous_bodies_;
  std::vector<int> previous_slot_;
  std::vector<int> previous_index_, previous_index_scratch_;
  std::vector<int> selected_;  // the last Step's final selection (identity if none)
  std::vector<cv::Mat> previous_levels_;
  int64_t frame_ = 0;
  bool initialized_ = false;
  bool begun_ = false;  // between BeginStep and FinishStep
  StepResult pending_;  // what BeginStep measured: frame, ROI, time
};

// The grey image the features use: frame itself if CV_8UC1, else converted
// from BGR. InputError for other types.
cv::Mat ToGrey(const cv::Mat& frame);

// A step's features of `grey` as Tracker::BeginStep asked for them (none when
// it asked for none), with the levels of the frame before moved in from
// *previous_levels when `with_previous` (Tracker::NeedsPreviousLevels), and
// this frame's levels left in *previous_levels when `keep` (the likelihood
// reads the previous frame), for the next step.
image::FrameFeatures StepFeatures(const cv::Mat& grey,
                                  const std::optional<image::FeatureOptions>& needs,
                                  bool with_previous, bool keep,
                                  std::vector<cv::Mat>* previous_levels);

}  // namespace conetrack::tracker
