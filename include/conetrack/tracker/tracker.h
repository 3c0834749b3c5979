// The tracker: the composition of the camera, the image features, the
// likelihood, the motion prior and the particle filter (filter/
// particle_filter.h, which defines the step, its stages and its randomness).
// No file I/O.
//
// Step(frame t):
//   1. predict    the filter's propagate and project stages: the motion
//                 prior's Propagate (PriorDynamics) and every cone projected
//                 (BodyPool, camera::ProjectBody);
//   2. features   FrameFeatures of frame t once, in the ROI = union of the
//                 particles' part boxes grown by roi_margin_px (the region
//                 around the predicted body; pixels outside it can score no
//                 particle);
//   3. update     the filter's weight (partitioned annealing layers in the
//                 order root, right leg, left leg, right arm, left arm, neck;
//                 each weighs the likelihood of its own parts,
//                 CueContext::parts), extension stages (AddStage), estimate
//                 (ComputeEstimate: mean pose, MAP particle, joint spread,
//                 ESS) and resample stages.
// Why partitions: a limb's edges depend on its own DOFs and the root's, so a
// limb is selected without the noise of the other limbs (MacCormick & Isard,
// ECCV 2000). The edge likelihood's peak is a few pixels wide in a 25-D
// space, and one propagation step, moving all DOFs at once, seldom lands in
// it: plain SIR collapses onto one particle a frame and drifts.
//
// The previous frame (a cue that reads it, likelihood::Cue::
// NeedsPreviousFrame: the flow cue): only then the tracker keeps the grey
// pyramid of frame t - 1 (FrameFeatures::previous_levels) and the filter the
// projected body of each particle's ancestor at the end of frame t - 1. The
// first frame after Initialize has no previous frame: the flow cue scores 0
// there.
//
// Initialize draws the prior's initial state from Rng(seed,
// {kResamplingStream, 0}). Results are bit-identical for any number of
// threads (filter/particle_filter.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/camera/camera.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/filter/particle_filter.h"
#include "conetrack/filter/particle_set.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/likelihood/likelihood.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/reinit/reinitializer.h"
#include "conetrack/tracker/body_pool.h"
#include "conetrack/tracker/estimates.h"
#include "conetrack/tracker/ground_contact.h"

namespace conetrack::tracker {

// The motion prior a tracker uses unless told otherwise: the constant-
// velocity prior with its root at constant velocity and its joints a random
// walk (ConstantVelocityOptions::joint_velocity_damping = 0), velocity noise
// 0.3 times the prior's defaults. On the synthetic walk (tests/tracker,
// seeds 11-14) the prior's own defaults let the selected particles' limb
// velocities, mostly noise, carry them off the limbs within a second; these
// keep them on (see the tracking issue's closing note for the figures).
prior::MotionPriorOptions DefaultTrackingPrior();

// The filter's options (particles, seed, resampling, annealing) and the
// tracker's own.
struct TrackerOptions : filter::ParticleFilterOptions {
  prior::MotionPriorOptions prior = DefaultTrackingPrior();
  likelihood::LikelihoodOptions likelihood;
  // Scales of the Gaussian-derivative features (px). A learned edge model
  // replaces them with its own edge scales (EdgeCue::AddFeatureNeeds).
  std::vector<double> feature_sigmas = {1.0, 2.0, 4.0};
  // Growth of the features' ROI around the particles' boxes (px), >= 0.
  double roi_margin_px = 24.0;
  // Independent filters ("islands") of num_particles each, in [1, 64]: read
  // by IslandTracker (island_tracker.h); a Tracker is one island.
  int islands = 1;
  // Failure detection and re-initialisation of lost limb chains
  // (reinit/reinitializer.h); off by default.
  reinit::ReinitOptions reinit;
  // The ground-contact factor (ground_contact.h); off by default.
  GroundContactOptions ground;
  // The fields' table (core/options.h): the filter's, then islands,
  // feature_sigmas, roi_margin_px, the prior's and the likelihood's, all at
  // the top level of a configuration file.
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field.
  void Check() const;
};

struct StepResult {
  int64_t frame = 0;                  // frames stepped before this one
  PoseEstimate estimate;              // from the weighted set, before resampling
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
  int injected = 0;                   // particles replaced by extension stages
  // The re-initialiser's searches of this frame (reinit auto) and its
  // detector's judgement of every chain (reinit auto or detect; the chains
  // of body::LimbChains(model), torso first; of the MAP island's tracker).
  std::vector<reinit::ReinitEvent> reinit_events;
  std::vector<reinit::ChainJudgement> reinit_judgements;
  // The filter's stages and their wall times (filter::StepRecord::stage_ms).
  std::vector<std::pair<std::string, double>> stage_ms;
};

class Tracker {
 public:
  // Throws InputError on bad options (options.Check()) or a prior that
  // cannot be built for `model`.
  Tracker(std::shared_ptr<const body::BodyModel> model, const camera::Camera& camera,
          const TrackerOptions& options);
  ~Tracker();
  // The filter refers to the tracker's prior and bodies.
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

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
  bool NeedsPreviousLevels() const { return filter_.has_previous(); }

  // Adds a stage at the filter's extension point (filter/particle_filter.h):
  // it runs on every later step, after the weighting and before the estimate.
  void AddStage(std::unique_ptr<filter::ExtensionStage> stage) {
    filter_.AddStage(std::move(stage));
  }

  // The poses whose chains seed the re-initialiser's swarm (no effect when
  // reinit is off): full poses of the tracker's model.
  void SetReinitDatabase(std::vector<Eigen::VectorXd> poses) {
    if (reinitializer_ != nullptr) reinitializer_->SetDatabase(std::move(poses));
  }
  // The chains the re-initialiser watches (StepResult::reinit_judgements'
  // order), or null when it has no stage (reinit off, or no likelihood).
  const std::vector<body::LimbChain>* reinit_chains() const {
    return reinitializer_ != nullptr ? &reinitializer_->chains() : nullptr;
  }
  const filter::ParticleFilter& filter() const { return filter_; }
  const filter::ParticleSet& particles() const { return filter_.particles(); }
  const body::BodyModel& model() const { return *model_; }
  const std::shared_ptr<const body::BodyModel>& shared_model() const { return model_; }
  const camera::Camera& camera() const { return camera_; }
  const TrackerOptions& options() const { return options_; }
  const prior::MotionPrior& motion_prior() const { return *prior_; }
  const likelihood::Likelihood& likelihood() const { return likelihood_; }
  int NumPartitions() const { return filter_.NumPartitions(); }
  // Likelihood evaluations per particle on every frame after the first
  // (which has one): partition_passes x NumPartitions() + 1.
  int LayersPerFrame() const { return filter_.LayersPerFrame(); }
  // Log-likelihoods of the particles at the last Step (before resampling).
  const Eigen::VectorXd& log_likelihoods() const { return filter_.log_likelihoods(); }
  // The projected body of particle i at the last Step (before resampling).
  const camera::ProjectedBody& projected(int i) const;
  // The previous body particle i of projected(i) was weighed with at the last
  // Step (its ancestor's projection at the end of the frame before), or null
  // when the likelihood reads no previous frame or there was none (the first
  // frame).
  const camera::ProjectedBody* previous_body(int i) const;

  static constexpr uint64_t kResamplingStream = filter::ParticleFilter::kResamplingStream;

 private:
  class ReinitView;
  void AddReinitStage();
  cv::Rect FeatureRoi() const;
  void SetFloor(const body::BodyPose& start);
  // The likelihood of `parts` of `body`, and as its untempered factor the
  // ground contact's when they include a part that moves the feet
  // (ground_parts_).
  filter::ParticleScore Score(const camera::ProjectedBody& body,
                              const camera::ProjectedBody* previous, uint64_t parts,
                              const image::FrameFeatures& features) const;
  filter::Weigher Weigher(const image::FrameFeatures& features) const;
  void Estimate(const filter::ParticleSet& weighted, StepResult* result) const;

  std::shared_ptr<const body::BodyModel> model_;
  camera::Camera camera_;
  TrackerOptions options_;
  std::unique_ptr<prior::MotionPrior> prior_;
  likelihood::Likelihood likelihood_;
  PriorDynamics dynamics_;
  BodyPool bodies_;
  filter::ParticleFilter filter_;
  std::vector<cv::Mat> previous_levels_;  // the grey pyramid of frame t - 1
  bool begun_ = false;  // between BeginStep and FinishStep
  StepResult pending_;  // what BeginStep measured: frame, ROI, time
  // The re-initialiser's view of the step (the features being weighed with)
  // and the stage, which the filter owns; null when reinit is off.
  std::unique_ptr<ReinitView> reinit_view_;
  reinit::Reinitializer* reinitializer_ = nullptr;
  const image::FrameFeatures* step_features_ = nullptr;  // during FinishStep
  // The ground-contact factor's floor (mm; set by Initialize) and the parts
  // whose DOFs move the feet (the root's and the legs' partitions).
  double floor_mm_ = 0.0;
  uint64_t ground_parts_ = 0;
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
