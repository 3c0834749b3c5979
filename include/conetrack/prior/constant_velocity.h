// ConstantVelocity: the constant-velocity ("smooth motion") temporal model of
// Sidenbladh, Black & Fleet, "Stochastic tracking of 3D human figures using
// 2D image motion" (ECCV 2000, Sec. 5, the general smooth-motion model used
// where no activity-specific model applies), in which every DOF evolves
// independently with Gaussian noise on its angle and on its velocity:
//   phi_t = phi_{t-1} + v_{t-1} + n_q,   v_t = v_{t-1} + n_v.
// Time is in frames (no dt): a velocity is a change per frame.
//
// Here the pose lives on the manifold of body_pose.h (ARCHITECTURE.md,
// convention 7). With D = model.NumDofs(), the latent state is
//   x = [q (D): BodyPose::values(),  v (D): velocity in the tangent space],
// and one step is, per DOF i with group g(i) (constant_velocity_options.h),
//   q_t = (q_{t-1} (+) (v_{t-1} + n_q)),   n_q,i ~ N(0, sigma_q,g(i)^2)
//   v_t = alpha_i v_{t-1} + n_v,           n_v,i ~ N(0, sigma_v,g(i)^2)
// (alpha_i = velocity_damping, times joint_velocity_damping for the joints)
// followed by the limit policy on the bounded DOFs of q_t (which may flip or
// zero entries of v_t). (+) is BodyPose::Plus: additive for revolute and
// prismatic DOFs, q_t's global rotation is R(q_{t-1}) Exp(v + n_q) on SO(3),
// so its velocity is a body-frame angular velocity and without noise the
// root turns about a fixed body axis at a constant rate. The rotation-vector
// components are never incremented additively. Global translation velocity
// is in world mm/frame.
//
// Init(pose, rng) is the pose with zero velocity, exactly (rng is not used):
// the first Propagate gives the particles their spread.
//
// The global rotation is unbounded: a model that limits its rotation-vector
// components is rejected (per-component limits on a rotation vector are not
// a region of SO(3) that a walk on the group can respect).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string_view>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/core/random.h"
#include "conetrack/prior/constant_velocity_options.h"
#include "conetrack/prior/motion_prior.h"

namespace conetrack::prior {

// The noise group of DOF `dof` of `model` (rules in constant_velocity_options.h).
DofGroup GroupOfDof(const body::BodyModel& model, int dof);

class ConstantVelocity final : public MotionPrior {
 public:
  // Throws InputError for bad options or a model with a bounded global
  // rotation; `model` must not be null.
  ConstantVelocity(std::shared_ptr<const body::BodyModel> model,
                   const ConstantVelocityOptions& options);

  int LatentDim() const override { return 2 * num_dofs_; }
  // [pose.values(), 0]. Throws InputError if `pose` is of a model with
  // another DOF layout or outside the model's limits (by more than 1e-9).
  Eigen::VectorXd Init(const body::BodyPose& pose, Rng& rng) const override;
  // One step of the model above. Draws 2 D normals from rng: the D pose
  // noises in DOF order, then the D velocity noises (also for zero sigmas,
  // so that the stream layout does not depend on the options).
  Eigen::VectorXd Propagate(const Eigen::VectorXd& latent, Rng& rng) const override;
  // [pose.values(), pose (-) previous]: the velocity of the last frame (rng
  // is not used). Both poses are checked as in Init.
  // The velocity kept on the DOFs `pose` leaves as they were, 0 on the others.
  Eigen::VectorXd WithPose(const Eigen::VectorXd& latent, const body::BodyPose& pose) const override;
  Eigen::VectorXd InitMoving(const body::BodyPose& previous, const body::BodyPose& pose,
                             Rng& rng) const override;
  // The pose moved by d ~ N(0, diag(dof_scales^2 (sigma_q^2 + sigma_v^2)))
  // in the tangent space (the spread of one Propagate step); the velocity is
  // kept. (Letting the velocity follow the move, v + d, made a tracker on a
  // still image drift: a layer's correction is mostly noise, and as velocity
  // it carries on into every later frame.) Limits as in Propagate, on the
  // moved DOFs only. Draws D normals (also for zero scales).
  Eigen::VectorXd Diffuse(const Eigen::VectorXd& latent, const Eigen::VectorXd& dof_scales,
                          Rng& rng) const override;
  body::BodyPose ToPose(const Eigen::VectorXd& latent) const override;
  std::string_view Name() const override { return "constant-velocity"; }

  // The latent state [pose.values(), velocity] (velocity of size D, tangent
  // coordinates per frame), for callers that know an initial velocity.
  Eigen::VectorXd MakeLatent(const body::BodyPose& pose, const Eigen::VectorXd& velocity) const;
  // The velocity part of a latent state.
  Eigen::VectorXd Velocity(const Eigen::VectorXd& latent) const;

  const ConstantVelocityOptions& options() const { return options_; }
  // The group of every DOF, in DOF order.
  const std::vector<DofGroup>& groups() const { return groups_; }

 private:
  // Applies the limit policy to DOF i of q, updating v.
  void ApplyLimit(int i, double* q, double* v) const;

  std::shared_ptr<const body::BodyModel> model_;
  ConstantVelocityOptions options_;
  int num_dofs_;
  std::vector<DofGroup> groups_;
  Eigen::VectorXd sigma_q_;  // per DOF
  Eigen::VectorXd sigma_v_;  // per DOF
  Eigen::VectorXd damping_;  // per DOF: velocity_damping (* joint_velocity_damping for joints)
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

}  // namespace conetrack::prior
