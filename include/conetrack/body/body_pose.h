// BodyPose: a value of every DOF of a BodyModel.
//
// The tangent space used by Plus/Minus has one coordinate per DOF. For
// revolute and prismatic DOFs it is the DOF itself; for the global rotation
// (three rotation-vector components w) it is a body-frame perturbation on
// SO(3):  R(w) (+) d = R(w) * Exp(d),  R_a (-) R_b = Log(R_b^T R_a)
// (Sola et al., "A micro Lie theory", 2018, Eqs. (25)-(26), right-plus).
// Noise is therefore added in the tangent space, never to raw Euler triples.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "conetrack/body/body_model.h"

namespace conetrack::body {

class BodyPose {
 public:
  // The zero pose (every DOF 0: identity global rotation, standing upright).
  explicit BodyPose(std::shared_ptr<const BodyModel> model);
  // Throws InternalError if values.size() != model->NumDofs().
  BodyPose(std::shared_ptr<const BodyModel> model, Eigen::VectorXd values);

  const BodyModel& model() const { return *model_; }
  const std::shared_ptr<const BodyModel>& model_ptr() const { return model_; }
  const Eigen::VectorXd& values() const { return values_; }
  Eigen::VectorXd& mutable_values() { return values_; }

  // Named access; throws InputError for an unknown DOF name.
  double Get(std::string_view dof) const;
  void Set(std::string_view dof, double value);

  // world_from_root rotation (identity if the model has no global rotation).
  Eigen::Matrix3d GlobalRotation() const;
  void SetGlobalRotation(const Eigen::Matrix3d& world_from_root);

  // this (+) delta, with delta in the tangent space (size NumDofs()).
  BodyPose Plus(const Eigen::VectorXd& delta) const;
  // this (-) other: the tangent vector d with other.Plus(d) == this.
  Eigen::VectorXd Minus(const BodyPose& other) const;

  // Every bounded DOF clamped into [min, max].
  BodyPose Clamped() const;
  // Names (with values and limits) of DOFs outside their limits by more than
  // `tolerance`; empty when the pose is valid.
  std::vector<std::string> LimitViolations(double tolerance = 1e-9) const;

 private:
  std::shared_ptr<const BodyModel> model_;
  Eigen::VectorXd values_;
};

// The fastest turn of the global rotation between two consecutive poses of
// a sequence sampled at `fps`: the angle of R_{i-1}^T R_i times fps, in
// degrees per second, and the frame i it ends on (0 with fewer than two
// poses). People turn at a few hundred degrees per second (of the shared
// captures retargeted at 30 Hz the fastest, 49_18, at 389 deg/s); thousands are
// a capture's glitch (marker swaps: directing_traffic_1 turns by 69 degrees
// in one 30 Hz frame at 7.97 s and by up to 148 later), which a tracker
// cannot and should not follow.
struct RootTurn {
  double degrees_per_s = 0.0;
  int frame = 0;
};
RootTurn LargestRootTurn(const std::vector<BodyPose>& poses, double fps);
// The speed above which `synth` and `retarget` warn of a glitch: about twice
// the fastest turn of the shared captures.
inline constexpr double kImplausibleRootTurnDegPerS = 720.0;

}  // namespace conetrack::body
