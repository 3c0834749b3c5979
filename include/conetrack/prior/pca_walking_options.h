// Run-time options of the PCA walking prior (pca_walking.h), kept apart so
// that MotionPriorOptions (motion_prior.h) can hold them by value.
//
// Every sigma is the standard deviation of a per-frame Gaussian noise (time
// in frames, as in constant_velocity.h); the defaults are starting points for
// 30 fps video (the rate the walking model is trained at), not fitted values.
#pragma once

#include "conetrack/core/options.h"

namespace conetrack::prior {

struct PcaWalkingOptions {
  // Global translation: noise on the step (mm) and on the world-frame
  // velocity (mm/frame), as the tracker's constant-velocity prior
  // (tracker::DefaultTrackingPrior: the velocity noise 0.3 times the
  // constant-velocity defaults). With the full defaults (2 mm/frame and
  // 0.005 rad/frame on the velocities) the random walk of the root's
  // velocities turned the tracked walker away: on the benchmark walk
  // (walk_s35, 300 particles) the root-relative MPJPE grew to 480 mm by frame
  // 80 (mean 213 mm) against a mean of 77 mm with these.
  double translation_sigma = 5.0;
  double translation_velocity_sigma = 0.6;
  // Global rotation: noise on the body-frame rotation step (rad) and on the
  // body-frame angular velocity (rad/frame), likewise.
  double rotation_sigma = 0.01;
  double rotation_velocity_sigma = 0.0015;
  // Noise on the phase step, cycles (a walking cycle at 30 fps is ~33 frames,
  // a phase speed of ~0.03 cycles/frame).
  double phase_sigma = 0.005;
  // Noise on the phase speed, cycles/frame per frame; the speed is reflected
  // into the training range [speed_min, speed_max] of the model.
  double speed_sigma = 0.001;
  // Noise on coefficient m, in units of the mode's standard deviation
  // (PcaWalkingModel::mode_sd): sigma_c,m = coefficient_noise * mode_sd[m].
  double coefficient_noise = 0.1;
  // Coefficients are reflected into [-coefficient_bound, coefficient_bound]
  // mode standard deviations (> 0), so that the cycle stays near the
  // training cycles under the random walk of the coefficients (one that
  // Init fitted beyond it may only move back in: pca_walking.h).
  double coefficient_bound = 3.0;
  // rho in r_t = rho r_{t-1} + n_r, in [0, 1]: the residual of the pose
  // about the cycle decays towards the learned cycle.
  double residual_decay = 0.8;
  // Noise on the residual of joint j, in units of the model's residual sd of
  // that DOF: sigma_r,j = residual_noise * residual_sd[j]. The default
  // sqrt(1 - 0.8^2) = 0.6 gives the stationary residual the training spread.
  double residual_noise = 0.6;
  // Init's phase search: the phase is tried at fit_grid * P points of the
  // circle (>= 1), then refined by golden-section search.
  int fit_grid = 8;
  // Floor of the per-DOF standard deviation (rad, > 0) that weights the
  // least-squares fit of Init (the model's residual sd, at least this), so
  // that a DOF that barely moved in training does not dominate the fit.
  double fit_min_sd = 0.02;

  // The fields' table (core/options.h).
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field that is out of range.
  void Check() const;
};

}  // namespace conetrack::prior
