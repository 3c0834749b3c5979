#include "conetrack/likelihood/discrimination.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "conetrack/body/body_pose.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/likelihood/limb2d.h"

namespace conetrack::likelihood {
namespace {

// The parts of each limb chain (upper and lower part).
const std::vector<std::vector<const char*>> kLimbChains = {{"right_upper_arm", "right_forearm"},
                                                           {"left_upper_arm", "left_forearm"},
                                                           {"right_thigh", "right_shin"},
                                                           {"left_thigh", "left_shin"}};

// Row of each frame index.
std::map<int64_t, int> RowsByFrame(const std::vector<int64_t>& frame_indices) {
  std::map<int64_t, int> rows;
  for (size_t i = 0; i < frame_indices.size(); ++i) rows[frame_indices[i]] = static_cast<int>(i);
  return rows;
}

}  // namespace

std::vector<PairedAuc> CueAucs(const std::vector<std::vector<CueTrial>>& trials, size_t num_cues) {
  std::vector<PairedAuc> auc(num_cues);
  for (const std::vector<CueTrial>& group : trials)
    for (const CueTrial& t : group)
      for (size_t c = 0; c < num_cues; ++c) {
        std::vector<double> p;
        for (const auto& s : t.perturbed) p.push_back(s[c]);
        auc[c].Add(t.truth[c], p);
      }
  return auc;
}

const std::vector<std::string>& LimbCueNames() {
  static const std::vector<std::string> names = {"placeholder_edge", "edge", "ridge", "edge+ridge"};
  return names;
}

void DiscriminationOptions::VisitFields(OptionVisitor& v) {
  v.Integer("perturbations", &perturbations, Range::AtLeast(1), "Perturbations per limb or frame");
  v.Section("perturb", "The perturbations' ranges", FieldsOf(perturb), "perturbations");
  v.Seed("seed", &seed, "Random seed");
}

void DiscriminationOptions::Check() const {
  CheckFieldsOf(*this, "discrimination");
  perturb.Check();
}

std::vector<CueTrial> LimbTrials(const image::FrameFeatures& frame,
                                 const std::vector<NamedLimb>& limbs, const LikelihoodModel& model,
                                 const DiscriminationOptions& options, int image_number) {
  const LimbSampling sampling;
  const EdgeModelOptions placeholder;
  const auto score = [&](const Limb2d& limb) {
    const LimbScore s = ScoreLimb(frame, limb, model, sampling);
    return std::vector<double>{PlaceholderEdgeScore(frame, limb, placeholder, sampling), s.edge,
                               s.ridge, s.edge + s.ridge};
  };
  std::vector<CueTrial> trials;
  for (size_t l = 0; l < limbs.size(); ++l) {
    Rng rng(options.seed, {4, static_cast<uint64_t>(image_number), l});
    CueTrial t;
    t.truth = score(limbs[l].limb);
    for (int k = 0; k < options.perturbations; ++k)
      t.perturbed.push_back(score(PerturbLimb(limbs[l].limb, options.perturb, rng)));
    trials.push_back(std::move(t));
  }
  return trials;
}

Eigen::VectorXd PerturbPose(const camera::Camera& camera,
                            const std::shared_ptr<const body::BodyModel>& model_ptr,
                            const Eigen::VectorXd& pose, const PerturbOptions& options, Rng& rng) {
  const body::BodyModel& model = *model_ptr;
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(model.NumDofs());
  const auto& chain = kLimbChains[rng.UniformInt(0, static_cast<int>(kLimbChains.size()) - 1)];
  for (const char* part_name : chain) {
    const int part = model.PartIndex(part_name);
    if (part < 0) continue;
    for (int d : model.part(part).dofs)
      if (model.dof(d).type == body::DofType::kRevolute)
        delta[d] = (rng.Uniform() < 0.5 ? -1.0 : 1.0) *
                   rng.Uniform(options.min_angle_rad, options.max_angle_rad);
  }
  const body::BodyPose true_pose(model_ptr, pose);
  const body::Joints3d joints = body::JointPositions(true_pose);
  const Eigen::Vector3d pelvis_in_cam = camera.cam_from_world() * joints.col(0);
  const double px = rng.Uniform(options.min_shift_px, options.max_shift_px);
  const double a = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  const double depth = std::max(pelvis_in_cam.z(), 1.0);
  const Eigen::Vector3d shift_in_cam(std::cos(a) * px * depth / camera.fx(),
                                     std::sin(a) * px * depth / camera.fy(), 0.0);
  const Eigen::Vector3d shift_in_world =
      camera.cam_from_world().linear().transpose() * shift_in_cam;
  const std::vector<int>& translation = model.global_translation_dofs();
  for (size_t i = 0; i < translation.size() && i < 3; ++i)
    delta[translation[i]] = shift_in_world[i];
  return true_pose.Plus(delta).Clamped().values();
}

CueTrial PoseTrial(const CuePanel& panel, const image::FrameFeatures& frame,
                   const camera::Camera& camera,
                   const std::shared_ptr<const body::BodyModel>& model, const Eigen::VectorXd& pose,
                   const Eigen::VectorXd& previous, const DiscriminationOptions& options,
                   int sequence, int row) {
  const camera::ProjectedBody before = ProjectPose(camera, model, previous);
  const auto score = [&](const Eigen::VectorXd& q) {
    const camera::ProjectedBody body = ProjectPose(camera, model, q);
    return panel.Scores(CueContext{camera, body, &before, frame, ~uint64_t{0}});
  };
  Rng rng(options.seed, {5, static_cast<uint64_t>(sequence), static_cast<uint64_t>(row)});
  CueTrial trial;
  trial.truth = score(pose);
  for (int k = 0; k < options.perturbations; ++k)
    trial.perturbed.push_back(score(PerturbPose(camera, model, pose, options.perturb, rng)));
  return trial;
}

SearchErrorScorer::SearchErrorScorer(const ScoredTrack& truth, const ScoredTrack& estimate)
    : truth_(truth),
      estimate_(estimate),
      truth_rows_(RowsByFrame(truth.frame_indices)),
      estimate_rows_(RowsByFrame(estimate.frame_indices)) {}

std::optional<std::vector<double>> SearchErrorScorer::Deltas(const CuePanel& panel,
                                                             const image::FrameFeatures& frame,
                                                             int64_t row) const {
  const auto both = [&](int64_t f) {
    return truth_rows_.count(f) > 0 && estimate_rows_.count(f) > 0;
  };
  if (row < 1 || !both(row) || !both(row - 1)) return std::nullopt;
  const auto score = [&](const ScoredTrack& track, const std::map<int64_t, int>& rows) {
    return ScorePose(panel, frame, track.camera, track.model,
                     track.poses.row(rows.at(row)).transpose(),
                     track.poses.row(rows.at(row - 1)).transpose());
  };
  const std::vector<double> truth = score(truth_, truth_rows_);
  const std::vector<double> estimate = score(estimate_, estimate_rows_);
  std::vector<double> delta;
  for (size_t c = 0; c < truth.size(); ++c) delta.push_back(truth[c] - estimate[c]);
  return delta;
}

DeltaSummary SummarizeDeltas(std::vector<double> d) {
  DeltaSummary s;
  if (d.empty()) return s;
  s.truth_higher =
      static_cast<int>(std::count_if(d.begin(), d.end(), [](double x) { return x > 0; }));
  for (double x : d) s.mean += x / static_cast<double>(d.size());
  std::sort(d.begin(), d.end());
  const size_t n = d.size();
  s.median = n % 2 == 1 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
  return s;
}

}  // namespace conetrack::likelihood
