// PcaWalking: the walking-cycle motion prior of Sidenbladh, Black & Fleet,
// "Stochastic tracking of 3D human figures using 2D image motion" (ECCV
// 2000, Sec. 5), with the cycle model learned as in Ormoneit, Sidenbladh,
// Black & Hastie, "Learning and tracking cyclic human motion" (NIPS 2000):
// the joint angles of one gait cycle, sampled at P phases, are a vector that
// a mean and k principal components describe,
//   theta(phi, c) = m(phi) + B(phi) c,                            (1)
// with phi in [0, 1) the phase of the cycle and c in R^k the coefficients
// (ECCV 2000, Sec. 5: joint angles from the mean cycle plus a linear
// combination of eigen-cycles at the current phase). m and B are given at
// the P phase samples phi_p = p / P; between samples they are interpolated
// on the phase circle by periodic Catmull-Rom cubics (C1, passing through
// the samples).
//
// Training (TrainPcaWalking). Gait cycles are segmented at the upward zero
// crossings of the phase marker
//   d(t) = right_hip_flexion(t) - left_hip_flexion(t),
// smoothed by a centred moving average of smoothing_s seconds, the crossing
// time interpolated linearly between frames. The crossing is the instant the
// right thigh swings forward past the left one (mid-swing of the right leg);
// a hysteresis (d must fall below -hysteresis between two crossings) keeps
// noise near zero from splitting a cycle. A cycle is kept when its period is
// in [min_period_s, max_period_s] and d's peak-to-peak range in it is at
// least min_amplitude (rad), which rejects standing and shuffling. Each kept
// cycle is resampled at the P phases by linear interpolation in time between
// frames, stacked as a vector v_i (index p J + j, J joint DOFs), and with
// the SVD of the centred N x P J data matrix X = L S U^T (N cycles),
//   v_i = mean + U c_i,  cov(c) = diag(sigma^2),  sigma_m = S_mm / sqrt(N - 1)
// (the modes are the first k columns of U); k is the smallest number
// of components whose cumulative explained-variance fraction reaches
// `explained_variance` (or `num_modes` when set). The phase speed of a cycle
// is 1 / (its period in frames at the model's fps), cycles/frame. The
// residual sd of joint j is the RMS over the frames of the kept cycles of
// the pose minus its cycle's k-mode reconstruction (1) at the frame's phase.
//
// Latent state (K = k, J = joint DOFs, the DOFs not of the root part):
//   x = [t (3, mm), w (3, rotation vector of the root, as BodyPose),
//        v (3, world mm/frame), omega (3, body-frame rad/frame),
//        phi (in [0, 1)), s (cycles/frame), c (K), r (J)]
// and the pose is
//   joints = theta(phi, c) + r,   global translation t, global rotation w.
// The residual r makes ToPose(Init(pose)) == pose hold for any pose (a
// k-mode cycle cannot represent every pose exactly). One step is
//   phi_t = wrap(phi + s + n_phi),     s_t = reflect(s + n_s, [s_min, s_max])
//   c_t = reflect(c + n_c, +-b_m),  n_c,m ~ N(0, (coef_noise sigma_m)^2),
//         b_m = max(coefficient_bound sigma_m, |c_m|)  (a coefficient Init
//         fitted beyond the bound may only move back in)
//   r_t = rho r + n_r,                 n_r,j ~ N(0, (residual_noise sd_j)^2)
//   t_t = t + v + n_t,  v_t = v + n_v;   R(w_t) = R(w) Exp(omega + n_w),
//   omega_t = omega + n_omega
// (the root as in constant_velocity.h with damping 1; ECCV 2000 Sec. 5:
// phase, speed and coefficients each with Gaussian noise). A joint that
// theta_t + r_t takes outside its limits is reflected back into them and r_t
// is set so that the state's pose is the reflected value: the latent state
// always maps to a valid pose, and the residual decays back to the cycle
// from wherever the limit put it.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/core/random.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/prior/motion_trial.h"
#include "conetrack/prior/pca_walking_options.h"

namespace conetrack::prior {

// A trained walking-cycle model (plain data; io/pca_walking_io.h stores it).
struct PcaWalkingModel {
  // Every DOF of the body model, in order.
  std::vector<std::string> dof_names;
  // Indices (into dof_names) of the J cycle DOFs: the joint angles, every
  // DOF not on the root part.
  std::vector<int> cycle_dofs;
  // P, the phase samples of a cycle (phase p / P, p = 0..P-1).
  int phase_samples = 0;
  // Mean cycle, P x J (rad).
  Eigen::MatrixXd mean;
  // The k principal components, P J x k, orthonormal columns; row p J + j is
  // phase sample p of cycle DOF j.
  Eigen::MatrixXd modes;
  // Standard deviation of every kept component's coefficient (sqrt of the
  // covariance eigenvalue), k, > 0.
  Eigen::VectorXd mode_sd;
  // Explained-variance fraction of every component of the training data
  // (all of them, not only the k kept; non-increasing, sum 1).
  Eigen::VectorXd explained_variance;
  // k, the components kept (modes.cols()).
  int num_modes = 0;
  // Frame rate the phase speeds refer to, Hz.
  double fps = 0.0;
  // Phase speed over the training cycles, cycles/frame at fps.
  double speed_mean = 0.0;
  double speed_sd = 0.0;
  double speed_min = 0.0;
  double speed_max = 0.0;
  // Per cycle DOF (J): RMS of the pose minus its k-mode reconstruction over
  // the frames of the training cycles (rad).
  Eigen::VectorXd residual_sd;
  // Training trials and the number of cycles kept from each.
  std::vector<std::string> trial_names;
  std::vector<int> cycles_per_trial;
  // JSON text: trials, options and figures of the training.
  std::string manifest_json;

  int NumCycleDofs() const { return static_cast<int>(cycle_dofs.size()); }
  // Throws InputError naming the inconsistent field (sizes, non-finite
  // values, modes not orthonormal, speeds not 0 < min <= mean <= max, ...).
  void Check() const;
};

struct PcaWalkingTrainOptions {
  // P, phase samples per cycle (>= 4).
  int phase_samples = 32;
  // k is the smallest number of components whose cumulative explained
  // variance is >= this fraction, in (0, 1]; ignored when num_modes > 0.
  double explained_variance = 0.9;
  // k itself when > 0 (at most the number of components, N - 1 for N
  // cycles); 0 chooses k by explained_variance.
  int num_modes = 0;
  // Frame rate of the model (the tracker's video rate), Hz (> 0). Trials of
  // other rates are segmented in seconds; speeds are given per frame at this
  // rate.
  double fps = 30.0;
  // The phase marker: flexion DOFs of the right and left hips (names in the
  // body model).
  std::string right_hip_dof = "right_hip_flexion";
  std::string left_hip_dof = "left_hip_flexion";
  // Width of the moving average that smooths the marker, seconds (>= 0).
  double smoothing_s = 0.1;
  // Hysteresis of the crossing detector, rad (>= 0).
  double hysteresis = 0.05;
  // Plausible walking cycles: period range, seconds, and the least
  // peak-to-peak range of the marker within a cycle, rad.
  double min_period_s = 0.6;
  double max_period_s = 1.8;
  double min_amplitude = 0.3;
  // Fewest cycles over all trials (>= 3).
  int min_cycles = 3;

  // The fields' table (core/options.h).
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field that is out of range (and unless
  // max_period_s >= min_period_s).
  void Check() const;
};

// The periodic Catmull-Rom interpolation of (1): theta(phi) = sum_i
// weight[i] theta_{index[i]} over the four phase samples around phi * P
// (indices modulo P; the weights sum to 1, and at phi = p / P the weight of
// sample p is 1). phi is any real, taken modulo 1; P >= 4.
void PeriodicCubicWeights(double phase, int phase_samples, int index[4], double weight[4]);

// The cycles one trial yields: start and end times (frames of the trial, not
// rounded) of each kept cycle, and how many candidate cycles were rejected.
struct GaitCycles {
  std::vector<double> start;
  std::vector<double> end;
  int rejected = 0;
};

// Segments one trial as described above (the trial's fps is used for the
// seconds). Throws InputError if the hip DOFs are not in `model`.
GaitCycles SegmentGaitCycles(const body::BodyModel& model, const MotionTrial& trial,
                             const PcaWalkingTrainOptions& options);

// The cycle vector (P J, index p J + j) of the cycle [start, end) of
// `trial`, by linear interpolation in time; cycle_dofs as in the model.
Eigen::VectorXd ResampleCycle(const MotionTrial& trial, const std::vector<int>& cycle_dofs,
                              double start, double end, int phase_samples);

// Trains the model above. Throws InputError naming the trial for a pose of
// another DOF layout than `model` or a trial without fps, for bad options,
// for fewer than min_cycles cycles over all trials, or for num_modes larger
// than the components the cycles give.
PcaWalkingModel TrainPcaWalking(const body::BodyModel& model,
                                const std::vector<MotionTrial>& trials,
                                const PcaWalkingTrainOptions& options);

class PcaWalking final : public MotionPrior {
 public:
  // Throws InputError for bad options, a model whose DOF names differ from
  // walking->dof_names or whose joint DOFs differ from walking->cycle_dofs, a
  // root without three prismatic DOFs and an unbounded rotation vector, or
  // an inconsistent walking model. Neither pointer may be null.
  PcaWalking(std::shared_ptr<const body::BodyModel> model,
             std::shared_ptr<const PcaWalkingModel> walking, const PcaWalkingOptions& options);

  int LatentDim() const override { return kCoefficients + num_modes_ + num_joints_; }
  // The MAP fit of the pose (FitPhase), speed_mean, zero velocities and
  // r = joints - theta(phi, c), so that ToPose gives `pose` back (rng is not
  // used). Throws InputError for a pose of another DOF layout or outside the
  // limits (by more than 1e-9).
  Eigen::VectorXd Init(const body::BodyPose& pose, Rng& rng) const override;
  // Init(pose) with the root velocities pose (-) previous (as
  // ConstantVelocity::InitMoving) and the phase speed from the fitted phases
  // of the two poses (unwrapped into (-1/2, 1/2], clamped into the training
  // range [speed_min, speed_max]).
  Eigen::VectorXd InitMoving(const body::BodyPose& previous, const body::BodyPose& pose,
                             Rng& rng) const override;
  // One step of the model above. Draws 14 + K + J normals in latent order
  // (t, w, v, omega, phi, s, c, r), also for zero sigmas.
  Eigen::VectorXd Propagate(const Eigen::VectorXd& latent, Rng& rng) const override;
  // Root DOFs moved as in ConstantVelocity::Diffuse (by dof_scales times
  // hypot of the step and velocity sigmas; velocities kept); joint DOF j
  // moved through its residual, r_j += dof_scales_j spread_j N(0, 1), with
  // spread_j the one-frame spread of the joint under Propagate,
  //   spread_j^2 = sigma_r,j^2 + mean_p sum_m (B_pj,m sigma_c,m)^2
  //                + (sigma_phi rms_p dm_j/dphi)^2,
  // and reflected into its limits. Phase, speed and coefficients are kept.
  // Draws D normals (in DOF order, also for zero scales).
  Eigen::VectorXd Diffuse(const Eigen::VectorXd& latent, const Eigen::VectorXd& dof_scales,
                          Rng& rng) const override;
  // Globals copied, joints theta(phi, c) + r clamped into the limits (which
  // only removes rounding: Propagate keeps them inside).
  body::BodyPose ToPose(const Eigen::VectorXd& latent) const override;
  std::string_view Name() const override { return "walking"; }

  // theta(phi, c) of (1): the J cycle-DOF values (cycle_dofs order, not
  // clamped) at phase phi (any real; taken modulo 1) for coefficients c (K).
  Eigen::VectorXd CyclePose(double phase, const Eigen::VectorXd& coefficients) const;
  // The MAP fit of a pose's joints: the phase phi minimising
  //   E(phi) = min_c sum_j (y_j - theta_j(phi, c))^2 / s_j^2 + sum_m c_m^2 / sigma_m^2
  // (s_j = max(residual_sd_j, fit_min_sd): Tikhonov regularisation with the
  // mode variances, a MAP estimate under the PCA Gaussian), searched on
  // fit_grid * P phases and refined by golden section between the best one's
  // neighbours. Returns phi in [0, 1); c (K) into *coefficients if not null,
  // E(phi) into *energy if not null. Throws InputError for a pose of
  // another DOF layout (limits are not checked).
  double FitPhase(const body::BodyPose& pose, Eigen::VectorXd* coefficients,
                  double* energy = nullptr) const;

  // Parts of a latent state.
  double Phase(const Eigen::VectorXd& latent) const;
  double PhaseSpeed(const Eigen::VectorXd& latent) const;
  Eigen::VectorXd Coefficients(const Eigen::VectorXd& latent) const;
  Eigen::VectorXd Residual(const Eigen::VectorXd& latent) const;

  const PcaWalkingModel& walking() const { return *walking_; }
  const PcaWalkingOptions& options() const { return options_; }
  // spread_j of Diffuse per DOF (root DOFs: hypot of their sigmas).
  const Eigen::VectorXd& one_frame_spread() const { return spread_; }

  // Latent offsets.
  static constexpr int kTranslation = 0;
  static constexpr int kRotation = 3;
  static constexpr int kVelocity = 6;
  static constexpr int kAngularVelocity = 9;
  static constexpr int kPhase = 12;
  static constexpr int kSpeed = 13;
  static constexpr int kCoefficients = 14;

 private:
  // m(phi) (J) and B(phi) (J x K).
  void CycleBasis(double phase, Eigen::VectorXd* mean, Eigen::MatrixXd* basis) const;
  // E(phi) and the MAP coefficients for joint values y (J).
  double FitEnergy(const Eigen::VectorXd& y, double phase, Eigen::VectorXd* c) const;
  // Checks a pose for Init; returns its joint values (J).
  Eigen::VectorXd CheckedJoints(const body::BodyPose& pose) const;
  Eigen::VectorXd MakeLatent(const body::BodyPose& pose, double phase, const Eigen::VectorXd& c,
                             double speed) const;
  // The root DOFs of the latent state as a pose of the model (joints 0).
  body::BodyPose RootPose(const Eigen::VectorXd& latent) const;
  // Reflects joint j of the latent state into its limits, adjusting r_j.
  void LimitJoint(int j, double cycle_value, Eigen::VectorXd* latent) const;

  std::shared_ptr<const body::BodyModel> model_;
  std::shared_ptr<const PcaWalkingModel> walking_;
  PcaWalkingOptions options_;
  int num_dofs_;
  int num_joints_;
  int num_modes_;
  int phase_samples_;
  std::vector<int> translation_dofs_;  // 3
  int rotation_dof_;                   // first of 3
  Eigen::VectorXd lower_, upper_;      // per DOF
  Eigen::VectorXd coefficient_sigma_;  // K
  Eigen::VectorXd residual_sigma_;     // J
  Eigen::VectorXd fit_weight_;         // J: 1 / s_j^2
  Eigen::VectorXd spread_;             // D
};

}  // namespace conetrack::prior
