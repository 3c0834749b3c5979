// Point estimates and spread of the weighted particle set of poses.
//
// With normalised weights w~_i (weights.h; uniform when degenerate):
//
//  Mean pose. The global rotation (the model's three rotation-vector DOFs)
//  lives on SO(3), where the arithmetic mean of rotation vectors is wrong (it
//  depends on the chart and fails near angle pi). It is averaged as the
//  weighted chordal L2 mean R* = argmin_R sum_i w~_i ||R - R_i||_F^2, the
//  projection of sum_i w~_i R_i onto SO(3) (core ChordalMean; Hartley, Trumpf,
//  Dai & Li, "Rotation averaging", IJCV 2013, Sec. 5.1), with R_i =
//  SO3Exp(w_i), and written back as SO3Log(R*). Prismatic DOFs (mm) are
//  Euclidean: arithmetic weighted mean. Revolute DOFs whose limits span less
//  than 2 pi (every anatomical joint) are coordinates on an interval, not on
//  a circle: no value wraps around, so the arithmetic weighted mean is the
//  Euclidean (Frechet) mean there, lies between the particles' values and
//  hence within the limits (the interval is convex). A revolute DOF whose
//  range is 2 pi or more does wrap; it gets the circular mean
//  atan2(sum w~ sin q, sum w~ cos q) instead.
//
//  MAP particle: the particle of highest weight (the first of equals), a
//  consistent pose that the mean need not be (Sidenbladh et al. 2000 report
//  both).
//
//  Joints. J_i = body::JointPositions of particle i (15 HumanEva joints, mm).
//  mean_joints = sum_i w~_i J_i (the mean of the joints, which differs from
//  the joints of the mean pose), and per joint j the spread
//    s_j = sqrt( sum_i w~_i || J_i[:, j] - mean_joints[:, j] ||^2 )   (mm),
//  the weighted RMS distance to the mean, i.e. the square root of the trace
//  of the weighted covariance, without Bessel's correction (the weights are a
//  distribution, not a sample). s_j = 0 for identical particles.
#pragma once

#include <Eigen/Core>

#include "conetrack/body/body_model.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/filter/particle_set.h"

namespace conetrack::tracker {

struct PoseEstimate {
  Eigen::VectorXd mean_pose;  // NumDofs, see above
  Eigen::VectorXd map_pose;   // NumDofs, the pose of particle map_index
  int map_index = -1;
  body::Joints3d mean_joints = body::Joints3d::Zero();  // mm
  Eigen::Matrix<double, body::kNumJoints, 1> joint_spread =
      Eigen::Matrix<double, body::kNumJoints, 1>::Zero();  // mm
  double ess = 0.0;                                        // EffectiveSampleSize(log_weights)
  bool degenerate = false;  // NormalizeLogWeights(log_weights).degenerate
};

// Weighted mean of the columns of `poses` (NumDofs x N) as described above.
// Throws InternalError if N = 0 or poses.rows() != model.NumDofs().
Eigen::VectorXd WeightedMeanPose(const body::BodyModel& model, const Eigen::MatrixXd& poses,
                                 const Eigen::VectorXd& log_weights);

// Index of the highest finite log-weight (the first of equals); 0 when none
// is finite; -1 when N = 0. NaN and +inf entries are ignored (weights.h).
int MapIndex(const Eigen::VectorXd& log_weights);

struct JointStatistics {
  body::Joints3d mean = body::Joints3d::Zero();  // mm
  Eigen::Matrix<double, body::kNumJoints, 1> spread =
      Eigen::Matrix<double, body::kNumJoints, 1>::Zero();  // mm
};
// Weighted mean and spread of the 15 joints over the particles (one forward
// kinematics per particle with a nonzero weight).
JointStatistics WeightedJointStatistics(const body::BodyModel& model, const Eigen::MatrixXd& poses,
                                        const Eigen::VectorXd& log_weights);

// All of the above for a particle set whose poses belong to `model`.
PoseEstimate ComputeEstimate(const body::BodyModel& model, const filter::ParticleSet& particles);

}  // namespace conetrack::tracker
