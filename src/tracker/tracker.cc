#include "conetrack/tracker/tracker.h"

#include <fmt/format.h>
#include <omp.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
#include "conetrack/core/timing.h"
#include "conetrack/filter/weights.h"
#include "conetrack/prior/constant_velocity.h"

namespace conetrack::tracker {

prior::MotionPriorOptions DefaultTrackingPrior() {
  prior::MotionPriorOptions options;
  prior::ConstantVelocityOptions& cv = options.constant_velocity;
  cv.joint_velocity_damping = 0.0;
  for (prior::GroupSigmas* g : {&cv.global_translation, &cv.global_rotation, &cv.neck,
                                &cv.right_arm, &cv.left_arm, &cv.right_leg, &cv.left_leg, &cv.other})
    g->velocity *= 0.3;
  return options;
}

void TrackerOptions::Check() const {
  if (num_particles < 1 || num_particles > 1000000)
    throw InputError(
        fmt::format("particles must be in [1, 1000000] (got {})", num_particles));
  prior.Check();
  likelihood.Check();
  resampling.Check();
  image::FeatureOptions features;
  features.sigmas = feature_sigmas;
  features.Check();
  if (!(std::isfinite(roi_margin_px) && roi_margin_px >= 0))
    throw InputError(fmt::format("roi_margin_px must be >= 0 (got {})", roi_margin_px));
  if (partition_passes < 0 || partition_passes > 10)
    throw InputError(fmt::format("partition passes must be in [0, 10] (got {})", partition_passes));
  if (!(annealing_survival > 0 && annealing_survival < 1))
    throw InputError(
        fmt::format("annealing survival must be in (0, 1) (got {})", annealing_survival));
  if (!(std::isfinite(annealing_diffusion) && annealing_diffusion > 0))
    throw InputError(
        fmt::format("annealing diffusion must be > 0 (got {})", annealing_diffusion));
  if (!(annealing_decay > 0 && annealing_decay <= 1))
    throw InputError(fmt::format("annealing decay must be in (0, 1] (got {})", annealing_decay));
  if (!(final_survival >= 0 && final_survival < 1))
    throw InputError(fmt::format("final survival must be in [0, 1) (got {})", final_survival));
  if (islands < 1 || islands > 64)
    throw InputError(fmt::format("islands must be in [1, 64] (got {})", islands));
}

cv::Mat ToGrey(const cv::Mat& frame) {
  if (frame.type() == CV_8UC1) return frame;
  if (frame.type() == CV_8UC3) {
    cv::Mat grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    return grey;
  }
  throw InputError(
      fmt::format("frames must be 8-bit grey or BGR images (got OpenCV type {})", frame.type()));
}

image::FrameFeatures StepFeatures(const cv::Mat& grey,
                                  const std::optional<image::FeatureOptions>& needs,
                                  bool with_previous, bool keep,
                                  std::vector<cv::Mat>* previous_levels) {
  image::FrameFeatures features =
      needs ? image::ComputeFrameFeatures(grey, *needs) : image::FrameFeatures{};
  if (with_previous) features.previous_levels = std::move(*previous_levels);
  if (keep) *previous_levels = features.levels;  // shared, for the next frame
  return features;
}

namespace {
std::vector<Tracker::Partition> Partitions(const body::BodyModel& model);

// Particles per chunk of the particle loops' dynamic schedule: particles
// differ in cost (occlusion tests) and the machines' cores are shared, so a
// thread that finishes early takes more work instead of waiting at the
// barrier; each particle's result does not depend on the thread that computes
// it (tracker.h).
constexpr int kChunk = 16;
}  // namespace

Tracker::Tracker(std::shared_ptr<const body::BodyModel> model, const camera::Camera& camera,
                 const TrackerOptions& options)
    : model_(std::move(model)),
      camera_(camera),
      options_((options.Check(), options)),
      prior_(prior::MotionPrior::Create(options.prior, model_)),
      likelihood_(options.likelihood) {
  CONETRACK_CHECK(model_ != nullptr, "Tracker needs a body model");
  const int n = options_.num_particles;
  particles_.Resize(prior_->LatentDim(), model_->NumDofs(), n);
  bodies_.resize(n);
  slot_.resize(n);
  std::iota(slot_.begin(), slot_.end(), 0);
  slot_scratch_.resize(n);
  slot_used_.resize(n);
  world_from_part_.resize(std::max(1, omp_get_max_threads()));
  pose_before_.assign(world_from_part_.size(), Eigen::VectorXd::Zero(model_->NumDofs()));
  log_likelihoods_ = Eigen::VectorXd::Zero(n);
  partitions_ = Partitions(*model_);
  CONETRACK_CHECK(model_->NumParts() <= 64, "the tracker handles at most 64 parts");
  num_samples_ = Eigen::VectorXi::Zero(n);
  same_as_.resize(n);
  std::iota(same_as_.begin(), same_as_.end(), 0);
  same_as_scratch_.resize(n);
  keep_previous_ = likelihood_.NeedsPreviousFrame();
  if (keep_previous_) {
    previous_bodies_.resize(n);
    previous_slot_.resize(n);
    previous_index_.resize(n);
    previous_index_scratch_.resize(n);
    selected_.resize(n);
  }
}

void Tracker::Initialize(const body::BodyPose& pose) {
  Rng rng(options_.seed, {kResamplingStream, 0});
  InitializeFrom(prior_->Init(pose, rng));
}

void Tracker::Initialize(const body::BodyPose& previous, const body::BodyPose& pose) {
  Rng rng(options_.seed, {kResamplingStream, 0});
  InitializeFrom(prior_->InitMoving(previous, pose, rng));
}

const camera::ProjectedBody& Tracker::projected(int i) const {
  CONETRACK_CHECK(i >= 0 && i < particles_.size(), "particle {} of {}", i, particles_.size());
  return bodies_[slot_[i]];
}

const camera::ProjectedBody* Tracker::previous_body(int i) const {
  CONETRACK_CHECK(i >= 0 && i < particles_.size(), "particle {} of {}", i, particles_.size());
  return has_previous_ ? &previous_bodies_[previous_slot_[previous_index_[i]]] : nullptr;
}

void Tracker::InitializeFrom(const Eigen::VectorXd& latent) {
  const Eigen::VectorXd values = prior_->ToPose(latent).values();
  for (int i = 0; i < particles_.size(); ++i) {
    particles_.latent.col(i) = latent;
    particles_.poses.col(i) = values;
  }
  particles_.SetUniformWeights();
  has_previous_ = false;
  previous_levels_.clear();
  frame_ = 0;
  initialized_ = true;
}

void Tracker::ProjectParticle(int i) {
  std::vector<Eigen::Isometry3d>& world_from_part = world_from_part_[omp_get_thread_num()];
  body::ForwardKinematics(*model_, particles_.poses.col(i), &world_from_part);
  camera::ProjectBody(camera_, *model_, world_from_part, &bodies_[slot_[i]]);
}

void Tracker::UnshareSlots() {
  const int n = particles_.size();
  std::fill(slot_used_.begin(), slot_used_.end(), 0);
  copy_from_.clear();
  sharing_.clear();
  for (int i = 0; i < n; ++i) {
    if (slot_used_[slot_[i]]) {
      copy_from_.push_back(slot_[i]);
      sharing_.push_back(i);
    } else {
      slot_used_[slot_[i]] = 1;
    }
  }
  int free_slot = 0;
  for (const int i : sharing_) {
    while (slot_used_[free_slot]) ++free_slot;
    slot_used_[free_slot] = 1;
    slot_[i] = free_slot;
  }
  const int num_copies = static_cast<int>(sharing_.size());
  const int max_threads = static_cast<int>(world_from_part_.size());
#pragma omp parallel for schedule(static) num_threads(max_threads)
  for (int k = 0; k < num_copies; ++k) bodies_[slot_[sharing_[k]]] = bodies_[copy_from_[k]];
}

void Tracker::PropagateAndProject(bool propagate) {
  const int n = particles_.size();
  // Every particle drew its own noise (or, on the first frame, nothing is
  // known about which are copies): all are weighed. Each is projected
  // afresh (ProjectBody overwrites a body whole), so each takes a slot of
  // its own without copying.
  std::iota(same_as_.begin(), same_as_.end(), 0);
  std::iota(slot_.begin(), slot_.end(), 0);
  const int max_threads = static_cast<int>(world_from_part_.size());
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(max_threads)
  for (int i = 0; i < n; ++i) {
    if (propagate) {
      Rng rng(options_.seed, {static_cast<uint64_t>(frame_), static_cast<uint64_t>(i), 0});
      particles_.latent.col(i) = prior_->Propagate(particles_.latent.col(i), rng);
      particles_.poses.col(i) = prior_->ToPose(particles_.latent.col(i)).values();
    }
    ProjectParticle(i);
  }
}

cv::Rect Tracker::FeatureRoi() const {
  Eigen::AlignedBox2d box;
  for (int i = 0; i < particles_.size(); ++i) {
    for (const camera::ProjectedCone& part : bodies_[slot_[i]].parts) {
      if (part.in_front && !part.bbox.isEmpty()) box.extend(part.bbox);
    }
  }
  const cv::Rect whole(0, 0, camera_.width(), camera_.height());
  if (box.isEmpty()) return whole;
  const double m = options_.roi_margin_px;
  const double x0 = std::clamp(std::floor(box.min().x() - m), 0.0, double(camera_.width()));
  const double y0 = std::clamp(std::floor(box.min().y() - m), 0.0, double(camera_.height()));
  const double x1 = std::clamp(std::ceil(box.max().x() + m) + 1, 0.0, double(camera_.width()));
  const double y1 = std::clamp(std::ceil(box.max().y() + m) + 1, 0.0, double(camera_.height()));
  const cv::Rect roi(int(x0), int(y0), int(x1 - x0), int(y1 - y0));
  return roi.width > 0 && roi.height > 0 ? roi : whole;
}

int Tracker::Weigh(const image::FrameFeatures& features, uint64_t parts) {
  const int n = particles_.size();
  const int max_threads = static_cast<int>(world_from_part_.size());
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(max_threads)
  for (int i = 0; i < n; ++i) {
    if (same_as_[i] != i) continue;
    const camera::ProjectedBody* previous =
        has_previous_ ? &previous_bodies_[previous_slot_[previous_index_[i]]] : nullptr;
    const likelihood::CueContext context{camera_, bodies_[slot_[i]], previous, features, parts};
    const likelihood::CueScore score = likelihood_.Evaluate(context);
    log_likelihoods_[i] = score.log_ratio;
    num_samples_[i] = score.num_samples;
  }
  // A copy of particle same_as_[i] < i has its projection, so its score.
  int computed = 0;
  for (int i = 0; i < n; ++i) {
    const int j = same_as_[i];
    computed += j == i;
    log_likelihoods_[i] = log_likelihoods_[j];
    num_samples_[i] = num_samples_[j];
  }
  return computed;
}

namespace {

// The DOF masks of the partitions, in the order of tracker.h; empty ones
// (a model without arms, say) are left out.
std::vector<Tracker::Partition> Partitions(const body::BodyModel& model) {
  using prior::DofGroup;
  const std::vector<std::vector<DofGroup>> order = {
      {DofGroup::kGlobalTranslation, DofGroup::kGlobalRotation},
      {DofGroup::kRightLeg},
      {DofGroup::kLeftLeg},
      {DofGroup::kRightArm},
      {DofGroup::kLeftArm},
      {DofGroup::kNeck, DofGroup::kOther}};
  std::vector<Tracker::Partition> out;
  for (const auto& groups : order) {
    Tracker::Partition partition{Eigen::VectorXd::Zero(model.NumDofs()), 0};
    for (int k = 0; k < model.NumDofs(); ++k) {
      if (std::find(groups.begin(), groups.end(), prior::GroupOfDof(model, k)) == groups.end())
        continue;
      partition.dofs[k] = 1.0;
      partition.parts |= uint64_t{1} << model.dof(k).part;
    }
    if (partition.parts != 0) out.push_back(partition);
  }
  return out;
}

}  // namespace

namespace {

// Bit p: part p or one of its ancestors has a DOF whose value differs, bit
// for bit, between the two poses (so forward kinematics gives part p another
// world_from_part). Parents come before their children in a model.
uint64_t MovedParts(const body::BodyModel& model, const Eigen::Ref<const Eigen::VectorXd>& before,
                    const Eigen::Ref<const Eigen::VectorXd>& after) {
  uint64_t moved = 0;
  for (int k = 0; k < model.NumDofs(); ++k) {
    if (std::bit_cast<uint64_t>(before[k]) != std::bit_cast<uint64_t>(after[k]))
      moved |= uint64_t{1} << model.dof(k).part;
  }
  for (int p = 0; p < model.NumParts(); ++p) {
    const int parent = model.part(p).parent;
    if (parent >= 0 && ((moved >> parent) & 1)) moved |= uint64_t{1} << p;
  }
  return moved;
}

}  // namespace

void Tracker::DiffuseAndProject(const Partition& partition, double scale, int layer) {
  const int n = particles_.size();
  if (scale > 0) std::iota(same_as_.begin(), same_as_.end(), 0);  // each drew its own noise
  UnshareSlots();  // each particle's body is reprojected in its own slot
  const Eigen::VectorXd dof_scales = scale * partition.dofs;
  const int max_threads = static_cast<int>(world_from_part_.size());
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(max_threads)
  for (int i = 0; i < n; ++i) {
    if (!(scale > 0)) {
      ProjectParticle(i);
      continue;
    }
    // The particle's body is the projection of its pose before the diffusion
    // (PropagateAndProject, then resampled with it): only the parts the
    // diffusion moved are projected again (camera::ReprojectParts).
    const int thread = omp_get_thread_num();
    Eigen::VectorXd& before = pose_before_[thread];
    before = particles_.poses.col(i);
    Rng rng(options_.seed, {static_cast<uint64_t>(frame_), static_cast<uint64_t>(i),
                            static_cast<uint64_t>(layer)});
    particles_.latent.col(i) = prior_->Diffuse(particles_.latent.col(i), dof_scales, rng);
    particles_.poses.col(i) = prior_->ToPose(particles_.latent.col(i)).values();
    std::vector<Eigen::Isometry3d>& world_from_part = world_from_part_[thread];
    body::ForwardKinematics(*model_, particles_.poses.col(i), &world_from_part);
    camera::ReprojectParts(camera_, *model_, world_from_part,
                           MovedParts(*model_, before, particles_.poses.col(i)),
                           &bodies_[slot_[i]]);
  }
}

double Tracker::ResampleByPartition(int layer) {
  const int n = particles_.size();
  const double beta =
      filter::AnnealingBeta(particles_.log_weights, log_likelihoods_, options_.annealing_survival * n);
  const Eigen::VectorXd log_weights =
      filter::NormalizeLogWeights(particles_.log_weights + beta * log_likelihoods_).log_normalized;
  Rng rng(options_.seed,
          {static_cast<uint64_t>(frame_), kResamplingStream, static_cast<uint64_t>(layer)});
  const std::vector<int> indices = filter::Resample(options_.resampling.scheme, log_weights, n, rng);
  particles_.Select(indices);
  // The projections follow the selection: slots, not bodies (header comment).
  for (int i = 0; i < n; ++i) slot_scratch_[i] = slot_[indices[i]];
  slot_.swap(slot_scratch_);
  // Particles selected from the same particle (or from copies of one) are
  // copies of each other until the next diffusion: same_as_[i] is the first
  // of them.
  first_copy_.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    const int origin = same_as_[indices[i]];
    if (first_copy_[origin] < 0) first_copy_[origin] = i;
    same_as_scratch_[i] = first_copy_[origin];
  }
  same_as_.swap(same_as_scratch_);
  // The ancestors at t - 1 follow the selection too.
  if (has_previous_) {
    for (int i = 0; i < n; ++i) previous_index_scratch_[i] = previous_index_[indices[i]];
    previous_index_.swap(previous_index_scratch_);
  }
  return beta;
}

double Tracker::FinalBeta() const {
  if (!(options_.final_survival > 0)) return 1.0;
  return filter::AnnealingBeta(particles_.log_weights, log_likelihoods_,
                               options_.final_survival * particles_.size());
}

void Tracker::PartitionedLayers(const image::FrameFeatures& features, StepResult* result) {
  int layer = 0;
  for (int pass = 0; pass < options_.partition_passes; ++pass) {
    for (const Partition& partition : partitions_) {
      ++layer;
      if (pass > 0) {
        DiffuseAndProject(partition,
                          options_.annealing_diffusion * std::pow(options_.annealing_decay, pass - 1),
                          layer);
      }
      result->computed_evaluations += Weigh(features, partition.parts);
      result->evaluations += particles_.size();
      result->annealing_betas.push_back(ResampleByPartition(layer));
    }
  }
}

StepResult Tracker::Step(const cv::Mat& frame) {
  const cv::Mat grey = ToGrey(frame);
  const std::optional<image::FeatureOptions> needs = BeginStep(frame);
  Timer timer;
  const image::FrameFeatures features =
      StepFeatures(grey, needs, has_previous_, keep_previous_, &previous_levels_);
  const double features_ms = 1e3 * timer.Seconds();
  StepResult result = FinishStep(features);
  result.features_ms = features_ms;
  return result;
}

std::optional<image::FeatureOptions> Tracker::BeginStep(const cv::Mat& frame) {
  CONETRACK_CHECK(initialized_, "Tracker::Step before Initialize");
  CONETRACK_CHECK(!begun_, "Tracker::BeginStep twice without FinishStep");
  if (frame.cols != camera_.width() || frame.rows != camera_.height())
    throw InputError(fmt::format("frame {} is {} x {}, but the camera's image is {} x {}", frame_,
                                 frame.cols, frame.rows, camera_.width(), camera_.height()));

  // The bodies of frame t - 1 (the pool and its slots in the order of its
  // last weighting) become the previous bodies, particle i's ancestor's at
  // selected_[i] (the final resampling of t - 1); the pool takes the
  // storage of t - 2's, which the projection below overwrites.
  has_previous_ = keep_previous_ && frame_ > 0;
  if (has_previous_) {
    previous_bodies_.swap(bodies_);
    previous_slot_.swap(slot_);
    previous_index_.swap(selected_);
  }

  Timer timer;
  PropagateAndProject(/*propagate=*/frame_ > 0);
  begun_ = true;
  pending_ = StepResult{};
  pending_.frame = frame_;
  pending_.roi = FeatureRoi();
  pending_.particles_ms = 1e3 * timer.Seconds();
  if (likelihood_.num_cues() == 0) return std::nullopt;
  image::FeatureOptions needs;
  needs.sigmas = options_.feature_sigmas;
  needs.second_order = false;  // the cues ask for what they read
  likelihood_.AddFeatureNeeds(&needs);
  needs.roi = pending_.roi;
  return needs;
}

StepResult Tracker::FinishStep(const image::FrameFeatures& features) {
  CONETRACK_CHECK(begun_, "Tracker::FinishStep without BeginStep");
  CONETRACK_CHECK(likelihood_.num_cues() == 0 || (features.roi & pending_.roi) == pending_.roi,
                  "FinishStep: the features' ROI does not contain the particles' ROI");
  CONETRACK_CHECK(!has_previous_ || !features.previous_levels.empty(),
                  "FinishStep: the likelihood needs the levels of the previous frame");
  begun_ = false;
  StepResult result = std::move(pending_);
  Timer timer;
  if (likelihood_.num_cues() > 0) {
    if (frame_ > 0) PartitionedLayers(features, &result);
    result.computed_evaluations += Weigh(features, ~uint64_t{0});
    result.evaluations += particles_.size();
  } else {
    log_likelihoods_.setZero();
    num_samples_.setZero();
  }
  result.particles_ms += 1e3 * timer.Seconds();
  result.mean_samples = num_samples_.cast<double>().mean();

  result.final_beta = FinalBeta();
  const filter::NormalizedWeights normalized =
      filter::NormalizeLogWeights(particles_.log_weights + result.final_beta * log_likelihoods_);
  particles_.log_weights = normalized.log_normalized;
  result.log_evidence = normalized.log_evidence;
  result.degenerate = normalized.degenerate;
  result.estimate = filter::ComputeEstimate(*model_, particles_);
  result.map_log_likelihood = log_likelihoods_[result.estimate.map_index];
  result.map_log_weight = particles_.log_weights[result.estimate.map_index];
  for (int j = 0; j < body::kNumJoints; ++j) {
    Eigen::Vector2d px = Eigen::Vector2d::Zero();
    if (camera_.Project(result.estimate.mean_joints.col(j), &px)) result.mean_joints_px.col(j) = px;
  }

  if (filter::ShouldResample(options_.resampling, result.estimate.ess, particles_.size())) {
    Rng rng(options_.seed, {static_cast<uint64_t>(frame_), kResamplingStream});
    std::vector<int> indices =
        filter::Resample(options_.resampling.scheme, particles_.log_weights, particles_.size(), rng);
    particles_.Select(indices);
    if (keep_previous_) selected_.swap(indices);
    result.resampled = true;
  } else if (keep_previous_) {
    std::iota(selected_.begin(), selected_.end(), 0);
  }
  ++frame_;
  return result;
}

}  // namespace conetrack::tracker
