// Inverse kinematics of the cone body on 15 target joints: one frame's pose
// by damped least squares (Levenberg-Marquardt), within the joint limits.
//
// Problem. With p_j(q) the HumanEva joints of the pose q (kinematics.h),
// m_j the targets (mm), w_j >= 0 the joint weights, q_prev the previous
// frame's solution (if any) and A the non-global DOFs (joint angles),
//   E(q) = sum_j w_j |p_j(q) - m_j|^2 + w_t sum_{i in A} (q_i - q_prev,i)^2,
//   subject to min_i <= q_i <= max_i.
// The temporal term (weight w_t, mm^2 per rad^2) is small: it only holds
// DOFs that the joints do not determine (the twist of a straight arm, the
// neck twist; the head is one point) at their previous value instead of
// letting them wander; for a determined DOF with curvature H_ii ~ |limb|^2
// ~ 1e5 mm^2 it moves the minimiser by w_t / H_ii of the inter-frame change.
//
// Parametrisation. Steps d live in BodyPose's tangent space (body_pose.h):
// q (+) d, the global rotation perturbed on SO(3) as R Exp(d) (Sola et al.,
// "A micro Lie theory", 2018, Eq. (25)).
//
// Jacobian (analytic; checked against central differences in the test). In
// forward kinematics, let a_i be the world direction of DOF i's axis at the
// moment it acts and o_i the world origin of its part's frame then. For a
// joint k on a part that DOF i moves (its part or a descendant),
//   revolute:        dp_k/dq_i = a_i x (p_k - o_i)
//   prismatic:       dp_k/dq_i = a_i
//   rotation vector: dp_k/dd_c = (R e_c) x (p_k - o), c = x, y, z, with R the
//                    root's world rotation after Exp(w) (right perturbation),
// and 0 for joints the DOF does not move.
//
// Iteration (Levenberg 1944, Marquardt 1963; Nocedal & Wright, "Numerical
// Optimization", 2nd ed., Sec. 10.3). With r the stacked weighted residuals,
// J their Jacobian, H = J^T J (+ w_t on A), g = J^T r (+ w_t (q - q_prev) on A):
//   (H + lambda (diag H + 1)) d = -g,   q' = clamp(q (+) d),
// accepted if E(q') < E(q) (lambda /= 3), else rejected (lambda *= 4). The
// "+ 1" keeps the damping positive on DOFs no joint constrains. Limits by
// projection with an active set (Bertsekas, "Projected Newton methods",
// SIAM J. Control Optim. 20, 1982): a DOF at a bound whose gradient pushes
// it outwards is held fixed for that iteration, and every trial point is
// clamped into the box. Stops when the relative decrease of E falls below
// `relative_tolerance`, the step below `step_tolerance`, or after
// `max_iterations`.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/core/options.h"

namespace conetrack::mocap {

struct PoseSolverOptions {
  // Iterations per solve, >= 1.
  int max_iterations = 40;
  // Stop when (E - E') / E < this, >= 0.
  double relative_tolerance = 1e-10;
  // Stop when the tangent step's norm is below this, >= 0.
  double step_tolerance = 1e-9;
  // lambda of the first iteration (relative to diag H), > 0.
  double initial_damping = 1e-3;
  // w_t, mm^2 per rad^2 (or per mm^2 for a prismatic joint DOF), >= 0.
  double temporal_weight = 10.0;
  // w_j in kJointNames order, >= 0, not all 0.
  std::array<double, body::kNumJoints> joint_weights = [] {
    std::array<double, body::kNumJoints> w;
    w.fill(1.0);
    return w;
  }();

  // The table (core/options.h); joint_weights is a comma-separated list of 15.
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field that is out of range.
  void Check() const;
};

class PoseSolver {
 public:
  // Throws InputError on invalid options.
  PoseSolver(std::shared_ptr<const body::BodyModel> model, const PoseSolverOptions& options);

  using Jacobian = Eigen::Matrix<double, 3 * body::kNumJoints, Eigen::Dynamic>;

  // The joints of pose q and, if `jacobian` is not null, their derivative
  // with respect to the tangent coordinates (row 3 k + c: coordinate c of
  // joint k; column i: DOF i).
  body::Joints3d Linearize(const Eigen::VectorXd& q, Jacobian* jacobian) const;

  struct Solution {
    body::BodyPose pose;
    body::Joints3d joints;  // p_j of the pose, mm
    double cost = 0.0;      // E at the pose
    int iterations = 0;
  };
  // Minimises E from `start` (clamped into the limits first); `previous` may
  // be null (no temporal term).
  Solution Solve(const body::Joints3d& targets, const body::BodyPose& start,
                 const body::BodyPose* previous) const;

  // A starting pose for the targets alone: the pelvis at its target, the
  // root's x axis along the right hip minus the left hip, its z axis towards
  // the thorax (orthogonalised; identity if degenerate), joint angles from
  // `limbs` (zero pose if null).
  body::BodyPose InitialPose(const body::Joints3d& targets, const body::BodyPose* limbs) const;

  // Joint-angle configurations to restart from (zero, arms and legs bent,
  // arms raised sideways, a knee raised), with the global DOFs zero.
  const std::vector<body::BodyPose>& restart_poses() const { return restart_poses_; }

  const std::shared_ptr<const body::BodyModel>& model_ptr() const { return model_; }

 private:
  double Cost(const body::Joints3d& joints, const body::Joints3d& targets, const Eigen::VectorXd& q,
              const body::BodyPose* previous) const;

  std::shared_ptr<const body::BodyModel> model_;
  PoseSolverOptions options_;
  // moves_(i, k): DOF i moves joint k.
  Eigen::Matrix<bool, Eigen::Dynamic, body::kNumJoints> moves_;
  // Non-global DOFs (those the temporal term acts on).
  std::vector<bool> joint_angle_;
  Eigen::VectorXd lower_, upper_;
  std::vector<body::BodyPose> restart_poses_;
};

}  // namespace conetrack::mocap
