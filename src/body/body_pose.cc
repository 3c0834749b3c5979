#include "conetrack/body/body_pose.h"

#include <fmt/format.h>

#include <algorithm>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/rotation.h"

namespace conetrack::body {

BodyPose::BodyPose(std::shared_ptr<const BodyModel> model)
    : model_(std::move(model)), values_(Eigen::VectorXd::Zero(model_->NumDofs())) {}

BodyPose::BodyPose(std::shared_ptr<const BodyModel> model, Eigen::VectorXd values)
    : model_(std::move(model)), values_(std::move(values)) {
  CONETRACK_CHECK(values_.size() == model_->NumDofs(), "pose has {} values, the model {} DOFs",
                  values_.size(), model_->NumDofs());
}

double BodyPose::Get(std::string_view dof) const { return values_[model_->RequireDof(dof)]; }

void BodyPose::Set(std::string_view dof, double value) { values_[model_->RequireDof(dof)] = value; }

Eigen::Matrix3d BodyPose::GlobalRotation() const {
  const int g = model_->global_rotation_dof();
  return g < 0 ? Eigen::Matrix3d::Identity() : SO3Exp(values_.segment<3>(g));
}

void BodyPose::SetGlobalRotation(const Eigen::Matrix3d& world_from_root) {
  const int g = model_->global_rotation_dof();
  CONETRACK_CHECK(g >= 0, "model '{}' has no global rotation", model_->name());
  values_.segment<3>(g) = SO3Log(world_from_root);
}

BodyPose BodyPose::Plus(const Eigen::VectorXd& delta) const {
  CONETRACK_CHECK(delta.size() == values_.size(), "tangent size {} != {}", delta.size(),
                  values_.size());
  BodyPose out(model_, values_ + delta);
  if (const int g = model_->global_rotation_dof(); g >= 0)
    out.values_.segment<3>(g) = SO3Log(SO3Exp(values_.segment<3>(g)) * SO3Exp(delta.segment<3>(g)));
  return out;
}

Eigen::VectorXd BodyPose::Minus(const BodyPose& other) const {
  CONETRACK_CHECK(other.values_.size() == values_.size(), "poses of different models");
  Eigen::VectorXd d = values_ - other.values_;
  if (const int g = model_->global_rotation_dof(); g >= 0)
    d.segment<3>(g) = SO3Log(other.GlobalRotation().transpose() * GlobalRotation());
  return d;
}

BodyPose BodyPose::Clamped() const {
  BodyPose out = *this;
  for (int i = 0; i < model_->NumDofs(); ++i)
    out.values_[i] = std::clamp(values_[i], model_->dof(i).min, model_->dof(i).max);
  return out;
}

std::vector<std::string> BodyPose::LimitViolations(double tolerance) const {
  std::vector<std::string> out;
  for (int i = 0; i < model_->NumDofs(); ++i) {
    const Dof& d = model_->dof(i);
    const double v = values_[i];
    if (!std::isfinite(v) || v < d.min - tolerance || v > d.max + tolerance)
      out.push_back(fmt::format("{} = {:.4g} outside [{:.4g}, {:.4g}]", d.name, v, d.min, d.max));
  }
  return out;
}

RootTurn LargestRootTurn(const std::vector<BodyPose>& poses, double fps) {
  RootTurn largest;
  for (size_t i = 1; i < poses.size(); ++i) {
    const Eigen::Matrix3d step =
        poses[i - 1].GlobalRotation().transpose() * poses[i].GlobalRotation();
    const double degrees_per_s = RadToDeg(Eigen::AngleAxisd(step).angle()) * fps;
    if (degrees_per_s > largest.degrees_per_s) largest = {degrees_per_s, static_cast<int>(i)};
  }
  return largest;
}

}  // namespace conetrack::body
