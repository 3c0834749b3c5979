#include "conetrack/tracker/estimates.h"

#include <cmath>
#include <limits>
#include <vector>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/rotation.h"
#include "conetrack/filter/weights.h"

namespace conetrack::tracker {

using filter::EffectiveSampleSize;
using filter::NormalizedLinearWeights;
using filter::NormalizeLogWeights;

namespace {

void CheckShapes(const body::BodyModel& model, const Eigen::MatrixXd& poses,
                 const Eigen::VectorXd& log_weights) {
  CONETRACK_CHECK(poses.cols() > 0, "estimate of an empty particle set");
  CONETRACK_CHECK(poses.rows() == model.NumDofs(), "poses have {} rows, the model {} DOFs",
                  poses.rows(), model.NumDofs());
  CONETRACK_CHECK(poses.cols() == log_weights.size(), "{} poses but {} log-weights", poses.cols(),
                  log_weights.size());
}

}  // namespace

Eigen::VectorXd WeightedMeanPose(const body::BodyModel& model, const Eigen::MatrixXd& poses,
                                 const Eigen::VectorXd& log_weights) {
  CheckShapes(model, poses, log_weights);
  const Eigen::VectorXd w = NormalizedLinearWeights(log_weights);
  const int n = static_cast<int>(poses.cols());
  Eigen::VectorXd mean = poses * w;  // arithmetic weighted mean of every DOF
  // Revolute DOFs that wrap: circular mean.
  for (int d = 0; d < model.NumDofs(); ++d) {
    const body::Dof& dof = model.dof(d);
    if (dof.type != body::DofType::kRevolute || dof.max - dof.min < 2 * kPi) continue;
    double s = 0.0, c = 0.0;
    for (int i = 0; i < n; ++i) {
      s += w[i] * std::sin(poses(d, i));
      c += w[i] * std::cos(poses(d, i));
    }
    mean[d] = std::atan2(s, c);
  }
  // Global rotation: chordal mean on SO(3).
  const int r = model.global_rotation_dof();
  if (r >= 0) {
    std::vector<Eigen::Matrix3d> rotations(n);
    for (int i = 0; i < n; ++i) rotations[i] = SO3Exp(poses.block<3, 1>(r, i));
    mean.segment<3>(r) = SO3Log(ChordalMean(rotations.data(), w.data(), n));
  }
  return mean;
}

int MapIndex(const Eigen::VectorXd& log_weights) {
  if (log_weights.size() == 0) return -1;
  int best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < log_weights.size(); ++i) {
    const double l = log_weights[i];
    if (std::isfinite(l) && l > best_value) {
      best_value = l;
      best = i;
    }
  }
  return best;
}

JointStatistics WeightedJointStatistics(const body::BodyModel& model, const Eigen::MatrixXd& poses,
                                        const Eigen::VectorXd& log_weights) {
  CheckShapes(model, poses, log_weights);
  const Eigen::VectorXd w = NormalizedLinearWeights(log_weights);
  const int n = static_cast<int>(poses.cols());
  // Joints of every particle, then two passes (mean, then spread about it):
  // exact zero spread for identical particles, no cancellation.
  std::vector<body::Joints3d> joints(n);
  std::vector<Eigen::Isometry3d> world_from_part;
  JointStatistics out;
  for (int i = 0; i < n; ++i) {
    if (w[i] == 0.0) continue;
    body::ForwardKinematics(model, poses.col(i), &world_from_part);
    joints[i] = body::JointPositions(model, world_from_part);
    out.mean += w[i] * joints[i];
  }
  for (int i = 0; i < n; ++i) {
    if (w[i] == 0.0) continue;
    out.spread += w[i] * (joints[i] - out.mean).colwise().squaredNorm().transpose();
  }
  out.spread = out.spread.cwiseSqrt();
  return out;
}

PoseEstimate ComputeEstimate(const body::BodyModel& model, const filter::ParticleSet& particles) {
  particles.Check();
  PoseEstimate e;
  e.mean_pose = WeightedMeanPose(model, particles.poses, particles.log_weights);
  e.map_index = MapIndex(particles.log_weights);
  e.map_pose = particles.poses.col(e.map_index);
  const JointStatistics joints =
      WeightedJointStatistics(model, particles.poses, particles.log_weights);
  e.mean_joints = joints.mean;
  e.joint_spread = joints.spread;
  e.ess = EffectiveSampleSize(particles.log_weights);
  e.degenerate = NormalizeLogWeights(particles.log_weights).degenerate;
  return e;
}

}  // namespace conetrack::tracker
