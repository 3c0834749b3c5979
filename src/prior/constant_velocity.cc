#include "conetrack/prior/constant_velocity.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "conetrack/core/error.h"

namespace conetrack::prior {
namespace {

bool Contains(std::string_view name, std::string_view word) {
  return name.find(word) != std::string_view::npos;
}

}  // namespace

std::string_view DofGroupName(DofGroup group) {
  switch (group) {
    case DofGroup::kGlobalTranslation:
      return "global_translation";
    case DofGroup::kGlobalRotation:
      return "global_rotation";
    case DofGroup::kNeck:
      return "neck";
    case DofGroup::kRightArm:
      return "right_arm";
    case DofGroup::kLeftArm:
      return "left_arm";
    case DofGroup::kRightLeg:
      return "right_leg";
    case DofGroup::kLeftLeg:
      return "left_leg";
    case DofGroup::kOther:
      return "other";
  }
  return "unknown";
}

const GroupSigmas& ConstantVelocityOptions::sigmas(DofGroup group) const {
  switch (group) {
    case DofGroup::kGlobalTranslation:
      return global_translation;
    case DofGroup::kGlobalRotation:
      return global_rotation;
    case DofGroup::kNeck:
      return neck;
    case DofGroup::kRightArm:
      return right_arm;
    case DofGroup::kLeftArm:
      return left_arm;
    case DofGroup::kRightLeg:
      return right_leg;
    case DofGroup::kLeftLeg:
      return left_leg;
    case DofGroup::kOther:
      return other;
  }
  CONETRACK_CHECK(false, "unknown DOF group {}", static_cast<int>(group));
  return other;
}

void ConstantVelocityOptions::VisitFields(OptionVisitor& v) {
  static constexpr std::pair<LimitPolicy, std::string_view> kPolicies[] = {
      {LimitPolicy::kReflect, "reflect"}, {LimitPolicy::kClamp, "clamp"}};
  for (int g = 0; g < kNumDofGroups; ++g) {
    const auto group = static_cast<DofGroup>(g);
    GroupSigmas& s = const_cast<GroupSigmas&>(sigmas(group));  // a member of *this
    v.Section(DofGroupName(group), "Noise sigmas of the group's DOFs (mm or rad)",
              [&s](OptionVisitor& f) {
                f.Number("position", &s.position, Range::AtLeast(0),
                         "Sigma of the noise on the pose step, per frame");
                f.Number("velocity", &s.velocity, Range::AtLeast(0),
                         "Sigma of the noise on the velocity, per frame");
              });
  }
  v.Number("velocity_damping", &velocity_damping, Range::Closed(0, 1),
           "alpha in v_t = alpha v_{t-1} + n_v; 1 = constant velocity");
  v.Number("joint_velocity_damping", &joint_velocity_damping, Range::Closed(0, 1),
           "A further factor on the joints' velocities; 0 = the joints a random walk");
  ChoiceField(v, "limit_policy", &limit_policy, kPolicies,
              "At a joint limit: reflect (bounce) or clamp (stop)");
}

void ConstantVelocityOptions::Check() const {
  CheckFieldsOf(*this, "constant-velocity options");
  if (limit_policy != LimitPolicy::kReflect && limit_policy != LimitPolicy::kClamp) {
    throw InputError(
        fmt::format("constant-velocity options: unknown limit_policy {} (known: reflect, clamp)",
                    static_cast<int>(limit_policy)));
  }
}

DofGroup GroupOfDof(const body::BodyModel& model, int dof) {
  CONETRACK_CHECK(dof >= 0 && dof < model.NumDofs(), "DOF index {} out of range", dof);
  const body::Dof& d = model.dof(dof);
  const body::Part& part = model.part(d.part);
  const std::string_view name = part.name;
  if (d.type == body::DofType::kPrismatic) return DofGroup::kGlobalTranslation;
  if (part.parent < 0 || Contains(name, "torso")) return DofGroup::kGlobalRotation;
  if (Contains(name, "head") || Contains(name, "neck")) return DofGroup::kNeck;
  const bool right = Contains(name, "right");
  const bool left = Contains(name, "left");
  if (right == left) return DofGroup::kOther;  // no side, or both
  if (Contains(name, "arm") || Contains(name, "hand"))
    return right ? DofGroup::kRightArm : DofGroup::kLeftArm;
  if (Contains(name, "thigh") || Contains(name, "shin") || Contains(name, "leg") ||
      Contains(name, "foot"))
    return right ? DofGroup::kRightLeg : DofGroup::kLeftLeg;
  return DofGroup::kOther;
}

ConstantVelocity::ConstantVelocity(std::shared_ptr<const body::BodyModel> model,
                                   const ConstantVelocityOptions& options)
    : model_(std::move(model)), options_(options) {
  CONETRACK_CHECK(model_ != nullptr, "ConstantVelocity needs a body model");
  options_.Check();
  const body::BodyModel& m = *model_;
  num_dofs_ = m.NumDofs();
  groups_.resize(num_dofs_);
  sigma_q_.resize(num_dofs_);
  sigma_v_.resize(num_dofs_);
  damping_.resize(num_dofs_);
  lower_ = m.LowerLimits();
  upper_ = m.UpperLimits();
  for (int i = 0; i < num_dofs_; ++i) {
    const body::Dof& d = m.dof(i);
    if (d.type == body::DofType::kRotationVector &&
        (std::isfinite(d.min) || std::isfinite(d.max))) {
      throw InputError(
          fmt::format("constant-velocity: model '{}' bounds the global rotation component '{}' to "
                      "[{}, {}]; the "
                      "prior moves the global rotation on SO(3) and needs it unbounded",
                      m.name(), d.name, d.min, d.max));
    }
    groups_[i] = GroupOfDof(m, i);
    sigma_q_[i] = options_.sigmas(groups_[i]).position;
    sigma_v_[i] = options_.sigmas(groups_[i]).velocity;
    const bool global =
        groups_[i] == DofGroup::kGlobalTranslation || groups_[i] == DofGroup::kGlobalRotation;
    damping_[i] = options_.velocity_damping * (global ? 1.0 : options_.joint_velocity_damping);
  }
}

Eigen::VectorXd ConstantVelocity::MakeLatent(const body::BodyPose& pose,
                                             const Eigen::VectorXd& velocity) const {
  if (pose.model().NumDofs() != num_dofs_) {
    throw InputError(
        fmt::format("constant-velocity: pose of model '{}' has {} DOFs, the prior's model '{}' {}",
                    pose.model().name(), pose.model().NumDofs(), model_->name(), num_dofs_));
  }
  CONETRACK_CHECK(velocity.size() == num_dofs_, "velocity has {} entries, expected {}",
                  velocity.size(), num_dofs_);
  if (const std::vector<std::string> bad = pose.LimitViolations(); !bad.empty()) {
    throw InputError(fmt::format("constant-velocity: initial pose outside the model's limits: {}",
                                 fmt::join(bad, "; ")));
  }
  Eigen::VectorXd latent(2 * num_dofs_);
  latent << pose.values(), velocity;
  return latent;
}

Eigen::VectorXd ConstantVelocity::Velocity(const Eigen::VectorXd& latent) const {
  CheckLatent(latent);
  return latent.tail(num_dofs_);
}

Eigen::VectorXd ConstantVelocity::Init(const body::BodyPose& pose, Rng& /*rng*/) const {
  return MakeLatent(pose, Eigen::VectorXd::Zero(num_dofs_));
}

Eigen::VectorXd ConstantVelocity::InitMoving(const body::BodyPose& previous,
                                             const body::BodyPose& pose, Rng& /*rng*/) const {
  MakeLatent(previous, Eigen::VectorXd::Zero(num_dofs_));  // the same checks for `previous`
  return MakeLatent(pose, pose.Minus(previous));
}

Eigen::VectorXd ConstantVelocity::WithPose(const Eigen::VectorXd& latent,
                                           const body::BodyPose& pose) const {
  CheckLatent(latent);
  Eigen::VectorXd velocity = latent.tail(num_dofs_);
  for (int k = 0; k < num_dofs_; ++k)
    if (pose.values()[k] != latent[k]) velocity[k] = 0.0;
  return MakeLatent(pose, velocity);
}

body::BodyPose ConstantVelocity::ToPose(const Eigen::VectorXd& latent) const {
  CheckLatent(latent);
  return body::BodyPose(model_, latent.head(num_dofs_));
}

void ConstantVelocity::ApplyLimit(int i, double* q, double* v) const {
  const double lo = lower_[i], hi = upper_[i];
  if (*q >= lo && *q <= hi) return;
  if (options_.limit_policy == LimitPolicy::kClamp) {
    *q = std::clamp(*q, lo, hi);
    *v = 0.0;
    return;
  }
  if (std::isfinite(lo) && std::isfinite(hi)) {
    const double width = hi - lo;
    if (width <= 0.0) {
      *q = lo;
      *v = 0.0;
      return;
    }
    // k reflections fold q into [lo, hi]: even k keeps the direction, odd k reverses it.
    const double k = std::floor((*q - lo) / width);
    const double r = (*q - lo) - k * width;
    const bool odd = std::fmod(std::fabs(k), 2.0) == 1.0;
    *q = std::clamp(odd ? hi - r : lo + r, lo, hi);
    if (odd) *v = -*v;
    return;
  }
  *q = *q < lo ? 2.0 * lo - *q : 2.0 * hi - *q;  // one finite bound: a single reflection
  *v = -*v;
}

Eigen::VectorXd ConstantVelocity::Propagate(const Eigen::VectorXd& latent, Rng& rng) const {
  CheckLatent(latent);
  const int n = num_dofs_;
  Eigen::VectorXd step(n), velocity(n);
  for (int i = 0; i < n; ++i) step[i] = latent[n + i] + sigma_q_[i] * rng.Normal();
  for (int i = 0; i < n; ++i)
    velocity[i] = damping_[i] * latent[n + i] + sigma_v_[i] * rng.Normal();
  const body::BodyPose next = body::BodyPose(model_, latent.head(n)).Plus(step);
  Eigen::VectorXd out(2 * n);
  out.head(n) = next.values();
  out.tail(n) = velocity;
  for (int i = 0; i < n; ++i) {
    if (model_->dof(i).type != body::DofType::kRotationVector) ApplyLimit(i, &out[i], &out[n + i]);
  }
  return out;
}

Eigen::VectorXd ConstantVelocity::Diffuse(const Eigen::VectorXd& latent,
                                          const Eigen::VectorXd& dof_scales, Rng& rng) const {
  CheckDiffuseArguments(latent, dof_scales, num_dofs_);
  const int n = num_dofs_;
  Eigen::VectorXd step(n);
  for (int i = 0; i < n; ++i)
    step[i] = dof_scales[i] * std::hypot(sigma_q_[i], sigma_v_[i]) * rng.Normal();
  Eigen::VectorXd out(2 * n);
  out.head(n) = body::BodyPose(model_, latent.head(n)).Plus(step).values();
  out.tail(n) = latent.tail(n);
  for (int i = 0; i < n; ++i) {
    if (dof_scales[i] == 0) continue;
    if (model_->dof(i).type != body::DofType::kRotationVector) ApplyLimit(i, &out[i], &out[n + i]);
  }
  return out;
}

}  // namespace conetrack::prior
