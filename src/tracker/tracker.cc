#include "conetrack/tracker/tracker.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
#include "conetrack/core/timing.h"
#include "conetrack/prior/constant_velocity.h"

namespace conetrack::tracker {

prior::MotionPriorOptions DefaultTrackingPrior() {
  prior::MotionPriorOptions options;
  prior::ConstantVelocityOptions& cv = options.constant_velocity;
  cv.joint_velocity_damping = 0.0;
  for (prior::GroupSigmas* g :
       {&cv.global_translation, &cv.global_rotation, &cv.neck, &cv.right_arm, &cv.left_arm,
        &cv.right_leg, &cv.left_leg, &cv.other})
    g->velocity *= 0.3;
  return options;
}

void TrackerOptions::VisitFields(OptionVisitor& v) {
  filter::ParticleFilterOptions::VisitFields(v);
  v.Integer("islands", &islands, Range::Closed(1, 64),
            "Independent filters of `particles` each, averaged (island_tracker.h)");
  v.Numbers("feature_sigmas", &feature_sigmas, Range::Above(0),
            "Scales of the placeholder edge's Gaussian derivatives (px); a learned model's edge "
            "scales replace them");
  v.Number("roi_margin_px", &roi_margin_px, Range::AtLeast(0),
           "Growth of the features' region around the particles' boxes (px)");
  prior.VisitFields(v);
  likelihood.VisitFields(v);
  v.Section("reinit", "Re-initialisation of lost limb chains (reinit/reinitializer.h)",
            FieldsOf(reinit));
  v.Section("ground", "The ground-contact factor (tracker/ground_contact.h)", FieldsOf(ground));
}

void TrackerOptions::Check() const {
  CheckFieldsOf(*this);
  prior.Check();
  likelihood.Check();
  reinit.Check();
  ground.Check();
  image::FeatureOptions features;
  features.sigmas = feature_sigmas;
  features.Check();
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

// The DOFs of `groups` and the parts they move.
filter::Partition PartitionOf(const body::BodyModel& model,
                              const std::vector<prior::DofGroup>& groups) {
  filter::Partition partition{Eigen::VectorXd::Zero(model.NumDofs()), 0};
  for (int k = 0; k < model.NumDofs(); ++k) {
    if (std::find(groups.begin(), groups.end(), prior::GroupOfDof(model, k)) == groups.end())
      continue;
    partition.dofs[k] = 1.0;
    partition.parts |= uint64_t{1} << model.dof(k).part;
  }
  return partition;
}

// The DOF masks of the partitions, in the order of the header comment; empty
// ones (a model without arms, say) are left out.
std::vector<filter::Partition> Partitions(const body::BodyModel& model) {
  using prior::DofGroup;
  const std::vector<std::vector<DofGroup>> order = {
      {DofGroup::kGlobalTranslation, DofGroup::kGlobalRotation},
      {DofGroup::kRightLeg},
      {DofGroup::kLeftLeg},
      {DofGroup::kRightArm},
      {DofGroup::kLeftArm},
      {DofGroup::kNeck, DofGroup::kOther}};
  std::vector<filter::Partition> out;
  for (const auto& groups : order) {
    filter::Partition partition = PartitionOf(model, groups);
    if (partition.parts != 0) out.push_back(std::move(partition));
  }
  return out;
}

// The parts whose DOFs move the ankles: the root's and the legs' partitions.
uint64_t GroundParts(const body::BodyModel& model) {
  using prior::DofGroup;
  return PartitionOf(model, {DofGroup::kGlobalTranslation, DofGroup::kGlobalRotation,
                             DofGroup::kRightLeg, DofGroup::kLeftLeg})
      .parts;
}

const std::shared_ptr<const body::BodyModel>& Checked(
    const std::shared_ptr<const body::BodyModel>& model) {
  CONETRACK_CHECK(model != nullptr, "Tracker needs a body model");
  return model;
}

}  // namespace

Tracker::Tracker(std::shared_ptr<const body::BodyModel> model, const camera::Camera& camera,
                 const TrackerOptions& options)
    : model_(Checked(model)),
      camera_(camera),
      options_((options.Check(), options)),
      prior_(prior::MotionPrior::Create(options.prior, model_)),
      likelihood_(options.likelihood),
      dynamics_(*prior_, model_->NumDofs()),
      bodies_(model_, camera_, options_.num_particles, likelihood_.NeedsPreviousFrame()),
      filter_(options_, dynamics_, bodies_, Partitions(*model_), likelihood_.NeedsPreviousFrame()),
      ground_parts_(GroundParts(*model_)) {
  if (options_.reinit.mode != reinit::ReinitMode::kOff && likelihood_.num_cues() > 0)
    AddReinitStage();
}

Tracker::~Tracker() = default;

// The re-initialiser's view of the frame being weighed: a pose's chain
// scored with the step's features, as the weigher scores a particle.
class Tracker::ReinitView final : public reinit::TrackerView {
 public:
  explicit ReinitView(const Tracker& tracker) : t_(tracker) {}
  reinit::ChainScore Score(const Eigen::VectorXd& pose, uint64_t parts,
                           int previous_slot) const override {
    const camera::ProjectedBody body = camera::ProjectBody(
        t_.camera_, *t_.model_, body::ForwardKinematics(body::BodyPose(t_.model_, pose)));
    const camera::ProjectedBody* previous =
        previous_slot >= 0 ? &t_.bodies_.previous(previous_slot) : nullptr;
    const filter::ParticleScore score = t_.Score(body, previous, parts, *t_.step_features_);
    // The whole body's score, which the swarms maximise and compare with the
    // MAP's, is the filter's target (the ground factor too); a chain's score,
    // a detector feature, is the likelihood's alone.
    const double factor = parts == ~uint64_t{0} ? score.log_factor : 0.0;
    return {score.log_likelihood + factor, score.num_samples};
  }
  Eigen::Vector2d JointPx(int slot, int joint) const override {
    return t_.bodies_.body(slot).joints_px.col(joint);
  }
  Eigen::VectorXd LatentWithPose(const Eigen::VectorXd& latent,
                                 const Eigen::VectorXd& pose) const override {
    return t_.prior_->WithPose(latent, body::BodyPose(t_.model_, pose));
  }

 private:
  const Tracker& t_;
};

void Tracker::AddReinitStage() {
  reinit_view_ = std::make_unique<ReinitView>(*this);
  auto stage = std::make_unique<reinit::Reinitializer>(options_.reinit, *model_, *reinit_view_,
                                                       options_.seed);
  reinitializer_ = stage.get();
  filter_.AddStage(std::move(stage));
}

void Tracker::SetFloor(const body::BodyPose& start) {
  floor_mm_ = std::isnan(options_.ground.floor_mm) ? LowestAnkleZ(body::JointPositions(start))
                                                   : options_.ground.floor_mm;
}

void Tracker::Initialize(const body::BodyPose& pose) {
  SetFloor(pose);
  Rng rng(options_.seed, {kResamplingStream, 0});
  filter_.Initialize(prior_->Init(pose, rng));
  previous_levels_.clear();
}

void Tracker::Initialize(const body::BodyPose& previous, const body::BodyPose& pose) {
  SetFloor(pose);
  Rng rng(options_.seed, {kResamplingStream, 0});
  filter_.Initialize(prior_->InitMoving(previous, pose, rng));
  previous_levels_.clear();
}

const camera::ProjectedBody& Tracker::projected(int i) const {
  return bodies_.body(filter_.slot(i));
}

const camera::ProjectedBody* Tracker::previous_body(int i) const {
  const int slot = filter_.previous_slot(i);
  return slot >= 0 ? &bodies_.previous(slot) : nullptr;
}

cv::Rect Tracker::FeatureRoi() const {
  Eigen::AlignedBox2d box;
  for (int i = 0; i < filter_.size(); ++i) {
    for (const camera::ProjectedCone& part : projected(i).parts) {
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

StepResult Tracker::Step(const cv::Mat& frame) {
  const cv::Mat grey = ToGrey(frame);
  const std::optional<image::FeatureOptions> needs = BeginStep(frame);
  Timer timer;
  const image::FrameFeatures features = StepFeatures(
      grey, needs, NeedsPreviousLevels(), likelihood_.NeedsPreviousFrame(), &previous_levels_);
  const double features_ms = 1e3 * timer.Seconds();
  StepResult result = FinishStep(features);
  result.features_ms = features_ms;
  return result;
}

std::optional<image::FeatureOptions> Tracker::BeginStep(const cv::Mat& frame) {
  CONETRACK_CHECK(!begun_, "Tracker::BeginStep twice without FinishStep");
  if (frame.cols != camera_.width() || frame.rows != camera_.height())
    throw InputError(fmt::format("frame {} is {} x {}, but the camera's image is {} x {}",
                                 filter_.frame(), frame.cols, frame.rows, camera_.width(),
                                 camera_.height()));
  Timer timer;
  filter_.Predict();  // InternalError before Initialize
  begun_ = true;
  pending_ = StepResult{};
  pending_.frame = filter_.frame();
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

filter::ParticleScore Tracker::Score(const camera::ProjectedBody& body,
                                     const camera::ProjectedBody* previous, uint64_t parts,
                                     const image::FrameFeatures& features) const {
  const likelihood::CueContext context{camera_, body, previous, features, parts};
  const likelihood::CueScore score = likelihood_.Evaluate(context);
  const double ground = (parts & ground_parts_) != 0
                            ? GroundLogFactor(body.joints_in_world, floor_mm_, options_.ground)
                            : 0.0;
  return filter::ParticleScore{score.log_ratio, score.num_samples, ground};
}

filter::Weigher Tracker::Weigher(const image::FrameFeatures& features) const {
  if (likelihood_.num_cues() == 0) return {};
  return [this, &features](int slot, int previous_slot, uint64_t parts) {
    const camera::ProjectedBody* previous =
        previous_slot >= 0 ? &bodies_.previous(previous_slot) : nullptr;
    return Score(bodies_.body(slot), previous, parts, features);
  };
}

void Tracker::Estimate(const filter::ParticleSet& weighted, StepResult* result) const {
  result->estimate = ComputeEstimate(*model_, weighted);
  result->map_log_likelihood = filter_.log_likelihoods()[result->estimate.map_index];
  result->map_log_weight = weighted.log_weights[result->estimate.map_index];
  for (int j = 0; j < body::kNumJoints; ++j) {
    Eigen::Vector2d px = Eigen::Vector2d::Zero();
    if (camera_.Project(result->estimate.mean_joints.col(j), &px))
      result->mean_joints_px.col(j) = px;
  }
}

StepResult Tracker::FinishStep(const image::FrameFeatures& features) {
  CONETRACK_CHECK(begun_, "Tracker::FinishStep without BeginStep");
  CONETRACK_CHECK(likelihood_.num_cues() == 0 || (features.roi & pending_.roi) == pending_.roi,
                  "FinishStep: the features' ROI does not contain the particles' ROI");
  CONETRACK_CHECK(!NeedsPreviousLevels() || !features.previous_levels.empty(),
                  "FinishStep: the likelihood needs the levels of the previous frame");
  begun_ = false;
  StepResult result = std::move(pending_);
  step_features_ = &features;
  const filter::StepRecord record = filter_.Update(
      Weigher(features), [&](const filter::ParticleSet& weighted) { Estimate(weighted, &result); });
  step_features_ = nullptr;
  if (reinitializer_ != nullptr) {
    result.reinit_events = reinitializer_->events();
    result.reinit_judgements = reinitializer_->judgements();
  }
  result.particles_ms += record.StageMs("weight");
  result.mean_samples = record.mean_samples;
  result.final_beta = record.final_beta;
  result.log_evidence = record.log_evidence;
  result.degenerate = record.degenerate;
  result.resampled = record.resampled;
  result.evaluations = record.evaluations;
  result.computed_evaluations = record.computed_evaluations;
  result.annealing_betas = record.annealing_betas;
  result.injected = record.injected;
  result.stage_ms = record.stage_ms;
  return result;
}

}  // namespace conetrack::tracker
