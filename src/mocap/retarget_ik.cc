#include "conetrack/mocap/retarget_ik.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "conetrack/core/error.h"
#include "conetrack/core/rotation.h"

namespace conetrack::mocap {
namespace {

constexpr int kRows = 3 * body::kNumJoints;

}  // namespace

void PoseSolverOptions::VisitFields(OptionVisitor& v) {
  v.Integer("max_iterations", &max_iterations, Range::AtLeast(1), "Iterations per solve");
  v.Number("relative_tolerance", &relative_tolerance, Range::AtLeast(0),
           "Stop when the relative decrease of the cost is below this");
  v.Number("step_tolerance", &step_tolerance, Range::AtLeast(0),
           "Stop when the tangent step's norm is below this");
  v.Number("initial_damping", &initial_damping, Range::Above(0),
           "Levenberg-Marquardt lambda of the first iteration (relative to diag H)");
  v.Number("temporal_weight", &temporal_weight, Range::AtLeast(0),
           "Weight of the pull towards the previous frame's pose (mm^2 per rad^2)");
  v.Text(
      "joint_weights", "Weight of each joint's residual, in kJointNames order (15, >= 0)",
      [this] {
        std::string text;
        for (double w : joint_weights) text += (text.empty() ? "" : ",") + NumberText(w);
        return text;
      },
      [this](const std::string& text) {
        std::array<double, body::kNumJoints> w{};
        std::size_t n = 0, at = 0;
        for (; at <= text.size() && n < w.size(); ++n) {
          const std::size_t comma = std::min(text.find(',', at), text.size());
          w[n] = ParseNumber(text.substr(at, comma - at), "joint_weights");
          at = comma + 1;
        }
        if (n != w.size() || at <= text.size())
          throw InputError(
              fmt::format("joint_weights: expected {} numbers (got '{}')", body::kNumJoints, text));
        joint_weights = w;
      });
}

void PoseSolverOptions::Check() const {
  CheckFieldsOf(*this, "IK options");
  double total = 0;
  for (double w : joint_weights) {
    if (!(w >= 0) || !std::isfinite(w))
      throw InputError(fmt::format("IK options: joint weights must be >= 0 (got {})", w));
    total += w;
  }
  if (!(total > 0)) throw InputError("IK options: at least one joint weight must be > 0");
}

PoseSolver::PoseSolver(std::shared_ptr<const body::BodyModel> model,
                       const PoseSolverOptions& options)
    : model_(std::move(model)), options_(options) {
  options_.Check();
  const body::BodyModel& m = *model_;
  if (m.global_rotation_dof() < 0 || m.global_translation_dofs().size() != 3)
    throw InputError(
        fmt::format("body model '{}' needs a global translation and rotation to be "
                    "retargeted onto",
                    m.name()));
  const int n = m.NumDofs();
  moves_.setConstant(n, body::kNumJoints, false);
  joint_angle_.assign(n, true);
  for (int i : m.global_translation_dofs()) joint_angle_[i] = false;
  for (int c = 0; c < 3; ++c) joint_angle_[m.global_rotation_dof() + c] = false;
  for (int k = 0; k < body::kNumJoints; ++k) {
    for (int p = m.joints()[k].part; p >= 0; p = m.part(p).parent)
      for (int i : m.part(p).dofs) moves_(i, k) = true;
  }
  lower_ = m.LowerLimits();
  upper_ = m.UpperLimits();

  // Restart configurations, by DOF name where the model has the DOF (radians).
  const std::vector<std::vector<std::pair<const char*, double>>> configs = {
      {},
      {{"left_elbow", 0.8},
       {"right_elbow", 0.8},
       {"left_knee", 0.6},
       {"right_knee", 0.6},
       {"left_hip_flexion", 0.3},
       {"right_hip_flexion", 0.3}},
      {{"left_shoulder_abduction", 1.5},
       {"right_shoulder_abduction", 1.5},
       {"left_elbow", 0.3},
       {"right_elbow", 0.3}},
      {{"left_shoulder_flexion", 2.5},
       {"right_shoulder_flexion", 2.5},
       {"left_elbow", 0.3},
       {"right_elbow", 0.3}},
      {{"right_hip_flexion", 1.4},
       {"right_knee", 1.4},
       {"left_shoulder_abduction", 1.2},
       {"right_shoulder_abduction", 1.2}},
      {{"left_hip_flexion", 1.4},
       {"left_knee", 1.4},
       {"left_shoulder_abduction", 1.2},
       {"right_shoulder_abduction", 1.2}},
  };
  for (const auto& config : configs) {
    body::BodyPose pose(model_);
    for (const auto& [name, value] : config)
      if (const int i = m.DofIndex(name); i >= 0) pose.mutable_values()[i] = value;
    restart_poses_.push_back(pose.Clamped());
  }
}

body::Joints3d PoseSolver::Linearize(const Eigen::VectorXd& q, Jacobian* jacobian) const {
  const body::BodyModel& m = *model_;
  CONETRACK_CHECK(q.size() == m.NumDofs(), "pose has {} values, the model {} DOFs", q.size(),
                  m.NumDofs());
  // Forward kinematics as in kinematics.cc, recording each DOF's world axis
  // and pivot as it acts.
  std::vector<Eigen::Isometry3d> world_from_part(m.NumParts());
  std::vector<Eigen::Vector3d> axis(m.NumDofs()), pivot(m.NumDofs());
  for (int p = 0; p < m.NumParts(); ++p) {
    const body::Part& part = m.part(p);
    Eigen::Isometry3d T =
        part.parent >= 0 ? world_from_part[part.parent] : Eigen::Isometry3d::Identity();
    T.translate(part.offset);
    for (size_t k = 0; k < part.dofs.size(); ++k) {
      const int i = part.dofs[k];
      const body::Dof& dof = m.dof(i);
      switch (dof.type) {
        case body::DofType::kRevolute:
          axis[i] = T.linear() * dof.axis;
          pivot[i] = T.translation();
          T.rotate(Eigen::AngleAxisd(q[i], dof.axis));
          break;
        case body::DofType::kPrismatic:
          axis[i] = T.linear() * dof.axis;
          T.translate(q[i] * dof.axis);
          break;
        case body::DofType::kRotationVector:
          T.linear() = T.linear() * SO3Exp(q.segment<3>(i));
          for (int c = 0; c < 3; ++c) {
            axis[i + c] = T.linear().col(c);
            pivot[i + c] = T.translation();
          }
          k += 2;
          break;
      }
    }
    world_from_part[p] = T;
  }
  const body::Joints3d joints = body::JointPositions(m, world_from_part);
  if (jacobian) {
    jacobian->setZero(kRows, m.NumDofs());
    for (int i = 0; i < m.NumDofs(); ++i) {
      const bool prismatic = m.dof(i).type == body::DofType::kPrismatic;
      for (int k = 0; k < body::kNumJoints; ++k) {
        if (!moves_(i, k)) continue;
        jacobian->block<3, 1>(3 * k, i) =
            prismatic ? axis[i] : Eigen::Vector3d(axis[i].cross(joints.col(k) - pivot[i]));
      }
    }
  }
  return joints;
}

double PoseSolver::Cost(const body::Joints3d& joints, const body::Joints3d& targets,
                        const Eigen::VectorXd& q, const body::BodyPose* previous) const {
  double cost = 0;
  for (int k = 0; k < body::kNumJoints; ++k)
    cost += options_.joint_weights[k] * (joints.col(k) - targets.col(k)).squaredNorm();
  if (previous) {
    for (int i = 0; i < q.size(); ++i)
      if (joint_angle_[i])
        cost += options_.temporal_weight * std::pow(q[i] - previous->values()[i], 2);
  }
  return cost;
}

PoseSolver::Solution PoseSolver::Solve(const body::Joints3d& targets, const body::BodyPose& start,
                                       const body::BodyPose* previous) const {
  const int n = model_->NumDofs();
  body::BodyPose pose = start.Clamped();
  Jacobian J;
  body::Joints3d joints = Linearize(pose.values(), &J);
  double cost = Cost(joints, targets, pose.values(), previous);
  double lambda = options_.initial_damping;
  int iterations = 0;
  Eigen::VectorXd sqrt_w(kRows);
  for (int k = 0; k < body::kNumJoints; ++k)
    sqrt_w.segment<3>(3 * k).setConstant(std::sqrt(options_.joint_weights[k]));
  bool relinearize = false;
  while (iterations < options_.max_iterations) {
    ++iterations;
    if (relinearize) joints = Linearize(pose.values(), &J);
    relinearize = false;
    Eigen::VectorXd r(kRows);
    for (int k = 0; k < body::kNumJoints; ++k) r.segment<3>(3 * k) = joints.col(k) - targets.col(k);
    const Jacobian Jw = sqrt_w.asDiagonal() * J;
    Eigen::MatrixXd H = Jw.transpose() * Jw;
    Eigen::VectorXd g = Jw.transpose() * sqrt_w.cwiseProduct(r);
    if (previous) {
      for (int i = 0; i < n; ++i) {
        if (!joint_angle_[i]) continue;
        H(i, i) += options_.temporal_weight;
        g[i] += options_.temporal_weight * (pose.values()[i] - previous->values()[i]);
      }
    }
    // Active set: DOFs at a bound that the descent direction -g pushes out.
    std::vector<bool> fixed(n, false);
    for (int i = 0; i < n; ++i) {
      const double v = pose.values()[i];
      fixed[i] = (v <= lower_[i] && g[i] > 0) || (v >= upper_[i] && g[i] < 0);
    }
    bool accepted = false;
    bool converged = false;
    while (!accepted) {
      Eigen::MatrixXd A = H;
      Eigen::VectorXd b = -g;
      for (int i = 0; i < n; ++i) A(i, i) += lambda * (H(i, i) + 1.0);
      for (int i = 0; i < n; ++i) {
        if (!fixed[i]) continue;
        A.row(i).setZero();
        A.col(i).setZero();
        A(i, i) = 1.0;
        b[i] = 0.0;
      }
      const Eigen::VectorXd d = A.ldlt().solve(b);
      const body::BodyPose trial = pose.Plus(d).Clamped();
      const body::Joints3d trial_joints = Linearize(trial.values(), nullptr);
      const double trial_cost = Cost(trial_joints, targets, trial.values(), previous);
      if (trial_cost < cost) {
        const double decrease = cost - trial_cost;
        converged =
            decrease <= options_.relative_tolerance * cost || d.norm() < options_.step_tolerance;
        pose = trial;
        joints = trial_joints;
        cost = trial_cost;
        lambda = std::max(lambda / 3.0, 1e-12);
        accepted = true;
        relinearize = true;
      } else {
        lambda *= 4.0;
        // A step this damped changes nothing: at a (constrained) minimum.
        if (lambda > 1e10 || d.norm() < options_.step_tolerance) {
          converged = true;
          break;
        }
      }
    }
    if (converged) break;
  }
  return {pose, joints, cost, iterations};
}

body::BodyPose PoseSolver::InitialPose(const body::Joints3d& targets,
                                       const body::BodyPose* limbs) const {
  const body::BodyModel& m = *model_;
  body::BodyPose pose = limbs ? *limbs : body::BodyPose(model_);
  const std::vector<int>& t = m.global_translation_dofs();
  // The model's pelvis is the root origin (body_fit.h checks the layout).
  const Eigen::Vector3d pelvis = targets.col(0);
  for (int c = 0; c < 3; ++c) pose.mutable_values()[t[c]] = pelvis[c];
  // Columns of kJointNames: 1 thorax, 9 left hip, 12 right hip.
  const Eigen::Vector3d right = targets.col(12) - targets.col(9);
  const Eigen::Vector3d up = targets.col(1) - targets.col(0);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (right.norm() > 1e-6) {
    const Eigen::Vector3d x = right.normalized();
    Eigen::Vector3d z = up - up.dot(x) * x;
    if (z.norm() < 1e-6) z = Eigen::Vector3d::UnitZ() - x.z() * x;
    if (z.norm() > 1e-6) {
      z.normalize();
      R.col(0) = x;
      R.col(1) = z.cross(x);
      R.col(2) = z;
    }
  }
  pose.SetGlobalRotation(R);
  return pose;
}

}  // namespace conetrack::mocap
