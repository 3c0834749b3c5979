#include "conetrack/prior/pca_walking.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "conetrack/core/error.h"

namespace conetrack::prior {
namespace {

// Folds q into [lo, hi] as off mirrors (repeatedly for long steps); returns
// true for an odd number of reflections (the direction reversed).
bool Reflect(double lo, double hi, double* q) {
  if (*q >= lo && *q <= hi) return false;
  if (std::isfinite(lo) && std::isfinite(hi)) {
    const double width = hi - lo;
    if (width <= 0.0) {
      *q = lo;
      return false;
    }
    const double k = std::floor((*q - lo) / width);
    const double r = (*q - lo) - k * width;
    const bool odd = std::fmod(std::fabs(k), 2.0) == 1.0;
    *q = std::clamp(odd ? hi - r : lo + r, lo, hi);
    return odd;
  }
  *q = *q < lo ? 2.0 * lo - *q : 2.0 * hi - *q;
  return true;
}

double Wrap(double phase) {
  const double w = phase - std::floor(phase);
  return w >= 1.0 ? 0.0 : w;
}

}  // namespace

void PcaWalkingOptions::VisitFields(OptionVisitor& v) {
  const Range sigma = Range::AtLeast(0);
  v.Number("translation_sigma", &translation_sigma, sigma, "Noise on the root's step (mm)");
  v.Number("translation_velocity_sigma", &translation_velocity_sigma, sigma,
           "Noise on the root's velocity (mm/frame)");
  v.Number("rotation_sigma", &rotation_sigma, sigma, "Noise on the rotation step (rad)");
  v.Number("rotation_velocity_sigma", &rotation_velocity_sigma, sigma,
           "Noise on the angular velocity (rad/frame)");
  v.Number("phase_sigma", &phase_sigma, sigma, "Noise on the phase step (cycles)");
  v.Number("speed_sigma", &speed_sigma, sigma, "Noise on the phase speed (cycles/frame per frame)");
  v.Number("coefficient_noise", &coefficient_noise, sigma,
           "Noise on each PCA coefficient, in mode standard deviations");
  v.Number("coefficient_bound", &coefficient_bound, Range::Above(0),
           "Coefficients reflected into +- this many mode standard deviations");
  v.Number("residual_decay", &residual_decay, Range::Closed(0, 1),
           "rho in r_t = rho r_{t-1} + n_r: the residual's decay towards the cycle");
  v.Number("residual_noise", &residual_noise, sigma,
           "Noise on the residual, in the model's residual sd per DOF");
  v.Integer("fit_grid", &fit_grid, Range::AtLeast(1),
            "Init's phase search: points per principal period before refinement");
  v.Number("fit_min_sd", &fit_min_sd, Range::Above(0),
           "Floor of the per-DOF sd weighting Init's fit (rad)");
}

void PcaWalkingOptions::Check() const { CheckFieldsOf(*this, "walking prior options"); }

PcaWalking::PcaWalking(std::shared_ptr<const body::BodyModel> model,
                       std::shared_ptr<const PcaWalkingModel> walking,
                       const PcaWalkingOptions& options)
    : model_(std::move(model)), walking_(std::move(walking)), options_(options) {
  CONETRACK_CHECK(model_ != nullptr, "PcaWalking needs a body model");
  CONETRACK_CHECK(walking_ != nullptr, "PcaWalking needs a walking model");
  options_.Check();
  walking_->Check();
  const body::BodyModel& m = *model_;
  const PcaWalkingModel& w = *walking_;
  num_dofs_ = m.NumDofs();
  const std::vector<std::string> names = m.DofNames();
  if (names != w.dof_names)
    throw InputError(fmt::format(
        "walking prior: body model '{}' has DOFs [{}], the walking model was trained on [{}]",
        m.name(), fmt::join(names, ", "), fmt::join(w.dof_names, ", ")));
  std::vector<int> joints;
  for (int i = 0; i < num_dofs_; ++i)
    if (m.part(m.dof(i).part).parent >= 0) joints.push_back(i);
  if (joints != w.cycle_dofs)
    throw InputError(fmt::format(
        "walking prior: the joint DOFs of body model '{}' are [{}], the walking model's cycle "
        "DOFs [{}]",
        m.name(), fmt::join(joints, ", "), fmt::join(w.cycle_dofs, ", ")));
  translation_dofs_ = m.global_translation_dofs();
  rotation_dof_ = m.global_rotation_dof();
  if (translation_dofs_.size() != 3 || rotation_dof_ < 0 ||
      static_cast<int>(joints.size()) + 6 != num_dofs_)
    throw InputError(fmt::format(
        "walking prior: body model '{}' must have a root of three prismatic DOFs and a rotation "
        "vector, and joint DOFs elsewhere",
        m.name()));
  for (int i = rotation_dof_; i < rotation_dof_ + 3; ++i) {
    const body::Dof& d = m.dof(i);
    if (std::isfinite(d.min) || std::isfinite(d.max))
      throw InputError(fmt::format(
          "walking prior: model '{}' bounds the global rotation component '{}' to [{}, {}]; the "
          "prior moves the global rotation on SO(3) and needs it unbounded",
          m.name(), d.name, d.min, d.max));
  }
  num_joints_ = w.NumCycleDofs();
  num_modes_ = w.num_modes;
  phase_samples_ = w.phase_samples;
  lower_ = m.LowerLimits();
  upper_ = m.UpperLimits();
  coefficient_sigma_ = options_.coefficient_noise * w.mode_sd;
  residual_sigma_ = options_.residual_noise * w.residual_sd;
  fit_weight_ = w.residual_sd.cwiseMax(options_.fit_min_sd).array().square().inverse();

  spread_ = Eigen::VectorXd::Zero(num_dofs_);
  for (int i : translation_dofs_)
    spread_[i] = std::hypot(options_.translation_sigma, options_.translation_velocity_sigma);
  for (int i = rotation_dof_; i < rotation_dof_ + 3; ++i)
    spread_[i] = std::hypot(options_.rotation_sigma, options_.rotation_velocity_sigma);
  const int p_count = phase_samples_;
  for (int j = 0; j < num_joints_; ++j) {
    double coefficient_var = 0, slope_sq = 0;
    for (int p = 0; p < p_count; ++p) {
      coefficient_var += (w.modes.row(static_cast<Eigen::Index>(p) * num_joints_ + j)
                              .transpose()
                              .cwiseProduct(coefficient_sigma_))
                             .squaredNorm();
      const double slope = (w.mean((p + 1) % p_count, j) - w.mean(p, j)) * p_count;
      slope_sq += slope * slope;
    }
    spread_[w.cycle_dofs[j]] =
        std::sqrt(residual_sigma_[j] * residual_sigma_[j] + coefficient_var / p_count +
                  options_.phase_sigma * options_.phase_sigma * slope_sq / p_count);
  }
}

void PcaWalking::CycleBasis(double phase, Eigen::VectorXd* mean, Eigen::MatrixXd* basis) const {
  int index[4];
  double weight[4];
  PeriodicCubicWeights(phase, phase_samples_, index, weight);
  const PcaWalkingModel& w = *walking_;
  mean->setZero(num_joints_);
  basis->setZero(num_joints_, num_modes_);
  for (int i = 0; i < 4; ++i) {
    *mean += weight[i] * w.mean.row(index[i]).transpose();
    *basis += weight[i] *
              w.modes.middleRows(static_cast<Eigen::Index>(index[i]) * num_joints_, num_joints_);
  }
}

Eigen::VectorXd PcaWalking::CyclePose(double phase, const Eigen::VectorXd& coefficients) const {
  CONETRACK_CHECK(coefficients.size() == num_modes_, "{} coefficients, expected {}",
                  coefficients.size(), num_modes_);
  Eigen::VectorXd mean;
  Eigen::MatrixXd basis;
  CycleBasis(phase, &mean, &basis);
  return mean + basis * coefficients;
}

double PcaWalking::FitEnergy(const Eigen::VectorXd& y, double phase, Eigen::VectorXd* c) const {
  Eigen::VectorXd mean;
  Eigen::MatrixXd basis;
  CycleBasis(phase, &mean, &basis);
  const Eigen::VectorXd e = y - mean;
  Eigen::MatrixXd normal = basis.transpose() * fit_weight_.asDiagonal() * basis;
  normal.diagonal() += walking_->mode_sd.array().square().inverse().matrix();
  *c = normal.llt().solve(basis.transpose() * fit_weight_.cwiseProduct(e));
  const Eigen::VectorXd residual = e - basis * *c;
  return residual.cwiseProduct(fit_weight_).dot(residual) +
         c->cwiseQuotient(walking_->mode_sd).squaredNorm();
}

double PcaWalking::FitPhase(const body::BodyPose& pose, Eigen::VectorXd* coefficients,
                            double* energy) const {
  if (pose.model().NumDofs() != num_dofs_)
    throw InputError(
        fmt::format("walking prior: pose of model '{}' has {} DOFs, the prior's model '{}' {}",
                    pose.model().name(), pose.model().NumDofs(), model_->name(), num_dofs_));
  Eigen::VectorXd y(num_joints_);
  for (int j = 0; j < num_joints_; ++j) y[j] = pose.values()[walking_->cycle_dofs[j]];
  const int grid = options_.fit_grid * phase_samples_;
  Eigen::VectorXd c;
  double best_phase = 0, best_energy = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_c;
  for (int g = 0; g < grid; ++g) {
    const double phase = static_cast<double>(g) / grid;
    const double e = FitEnergy(y, phase, &c);
    if (e < best_energy) {
      best_energy = e;
      best_phase = phase;
      best_c = c;
    }
  }
  // Golden-section search between the best grid point's neighbours.
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = best_phase - 1.0 / grid, b = best_phase + 1.0 / grid;
  double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
  Eigen::VectorXd c1, c2;
  double e1 = FitEnergy(y, x1, &c1), e2 = FitEnergy(y, x2, &c2);
  for (int it = 0; it < 40; ++it) {
    if (e1 < e2) {
      b = x2;
      x2 = x1;
      e2 = e1;
      c2 = c1;
      x1 = b - ratio * (b - a);
      e1 = FitEnergy(y, x1, &c1);
    } else {
      a = x1;
      x1 = x2;
      e1 = e2;
      c1 = c2;
      x2 = a + ratio * (b - a);
      e2 = FitEnergy(y, x2, &c2);
    }
  }
  if (e1 < best_energy) {
    best_energy = e1;
    best_phase = x1;
    best_c = c1;
  }
  if (e2 < best_energy) {
    best_energy = e2;
    best_phase = x2;
    best_c = c2;
  }
  if (coefficients != nullptr) *coefficients = best_c;
  if (energy != nullptr) *energy = best_energy;
  return Wrap(best_phase);
}

Eigen::VectorXd PcaWalking::CheckedJoints(const body::BodyPose& pose) const {
  if (pose.model().NumDofs() != num_dofs_)
    throw InputError(
        fmt::format("walking prior: pose of model '{}' has {} DOFs, the prior's model '{}' {}",
                    pose.model().name(), pose.model().NumDofs(), model_->name(), num_dofs_));
  if (const std::vector<std::string> bad = pose.LimitViolations(); !bad.empty())
    throw InputError(fmt::format("walking prior: initial pose outside the model's limits: {}",
                                 fmt::join(bad, "; ")));
  Eigen::VectorXd y(num_joints_);
  for (int j = 0; j < num_joints_; ++j) y[j] = pose.values()[walking_->cycle_dofs[j]];
  return y;
}

Eigen::VectorXd PcaWalking::MakeLatent(const body::BodyPose& pose, double phase,
                                       const Eigen::VectorXd& c, double speed) const {
  const Eigen::VectorXd y = CheckedJoints(pose);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(LatentDim());
  for (int i = 0; i < 3; ++i) {
    x[kTranslation + i] = pose.values()[translation_dofs_[i]];
    x[kRotation + i] = pose.values()[rotation_dof_ + i];
  }
  x[kPhase] = phase;
  x[kSpeed] = speed;
  x.segment(kCoefficients, num_modes_) = c;
  x.tail(num_joints_) = y - CyclePose(phase, c);
  return x;
}

Eigen::VectorXd PcaWalking::Init(const body::BodyPose& pose, Rng& /*rng*/) const {
  CheckedJoints(pose);
  Eigen::VectorXd c;
  const double phase = FitPhase(pose, &c);
  return MakeLatent(pose, phase, c, walking_->speed_mean);
}

Eigen::VectorXd PcaWalking::InitMoving(const body::BodyPose& previous, const body::BodyPose& pose,
                                       Rng& /*rng*/) const {
  CheckedJoints(previous);
  CheckedJoints(pose);
  Eigen::VectorXd c_previous, c;
  const double phase_previous = FitPhase(previous, &c_previous);
  const double phase = FitPhase(pose, &c);
  double step = phase - phase_previous;
  step -= std::ceil(step - 0.5);  // into (-1/2, 1/2]
  const double speed = std::clamp(step, walking_->speed_min, walking_->speed_max);
  Eigen::VectorXd x = MakeLatent(pose, phase, c, speed);
  const Eigen::VectorXd d = pose.Minus(previous);
  for (int i = 0; i < 3; ++i) {
    x[kVelocity + i] = d[translation_dofs_[i]];
    x[kAngularVelocity + i] = d[rotation_dof_ + i];
  }
  return x;
}

body::BodyPose PcaWalking::RootPose(const Eigen::VectorXd& latent) const {
  Eigen::VectorXd values = Eigen::VectorXd::Zero(num_dofs_);
  for (int i = 0; i < 3; ++i) {
    values[translation_dofs_[i]] = latent[kTranslation + i];
    values[rotation_dof_ + i] = latent[kRotation + i];
  }
  return body::BodyPose(model_, std::move(values));
}

void PcaWalking::LimitJoint(int j, double cycle_value, Eigen::VectorXd* latent) const {
  const int dof = walking_->cycle_dofs[j];
  double& r = (*latent)[kCoefficients + num_modes_ + j];
  double q = cycle_value + r;
  if (q >= lower_[dof] && q <= upper_[dof]) return;
  Reflect(lower_[dof], upper_[dof], &q);
  r = q - cycle_value;
}

Eigen::VectorXd PcaWalking::Propagate(const Eigen::VectorXd& latent, Rng& rng) const {
  CheckLatent(latent);
  const PcaWalkingModel& w = *walking_;
  Eigen::VectorXd out = latent;
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(num_dofs_);
  for (int i = 0; i < 3; ++i)
    delta[translation_dofs_[i]] = latent[kVelocity + i] + options_.translation_sigma * rng.Normal();
  for (int i = 0; i < 3; ++i)
    delta[rotation_dof_ + i] =
        latent[kAngularVelocity + i] + options_.rotation_sigma * rng.Normal();
  for (int i = 0; i < 3; ++i)
    out[kVelocity + i] = latent[kVelocity + i] + options_.translation_velocity_sigma * rng.Normal();
  for (int i = 0; i < 3; ++i)
    out[kAngularVelocity + i] =
        latent[kAngularVelocity + i] + options_.rotation_velocity_sigma * rng.Normal();
  const body::BodyPose root = RootPose(latent).Plus(delta);
  for (int i = 0; i < 3; ++i) {
    double t = root.values()[translation_dofs_[i]];
    const int dof = translation_dofs_[i];
    if (Reflect(lower_[dof], upper_[dof], &t)) out[kVelocity + i] = -out[kVelocity + i];
    out[kTranslation + i] = t;
    out[kRotation + i] = root.values()[rotation_dof_ + i];
  }
  out[kPhase] = Wrap(latent[kPhase] + latent[kSpeed] + options_.phase_sigma * rng.Normal());
  double speed = latent[kSpeed] + options_.speed_sigma * rng.Normal();
  Reflect(w.speed_min, w.speed_max, &speed);
  out[kSpeed] = speed;
  for (int m = 0; m < num_modes_; ++m) {
    double c = latent[kCoefficients + m] + coefficient_sigma_[m] * rng.Normal();
    // A coefficient that started beyond the bound (a pose fitted far out)
    // may only move back inwards.
    const double bound =
        std::max(options_.coefficient_bound * w.mode_sd[m], std::abs(latent[kCoefficients + m]));
    Reflect(-bound, bound, &c);
    out[kCoefficients + m] = c;
  }
  const int r0 = kCoefficients + num_modes_;
  for (int j = 0; j < num_joints_; ++j)
    out[r0 + j] = options_.residual_decay * latent[r0 + j] + residual_sigma_[j] * rng.Normal();
  const Eigen::VectorXd cycle = CyclePose(out[kPhase], out.segment(kCoefficients, num_modes_));
  for (int j = 0; j < num_joints_; ++j) LimitJoint(j, cycle[j], &out);
  return out;
}

Eigen::VectorXd PcaWalking::Diffuse(const Eigen::VectorXd& latent,
                                    const Eigen::VectorXd& dof_scales, Rng& rng) const {
  CheckDiffuseArguments(latent, dof_scales, num_dofs_);
  Eigen::VectorXd step(num_dofs_);
  for (int i = 0; i < num_dofs_; ++i) step[i] = dof_scales[i] * spread_[i] * rng.Normal();
  Eigen::VectorXd out = latent;
  bool root_moves = false;
  for (int i : translation_dofs_) root_moves = root_moves || dof_scales[i] != 0;
  for (int i = rotation_dof_; i < rotation_dof_ + 3; ++i)
    root_moves = root_moves || dof_scales[i] != 0;
  if (root_moves) {
    Eigen::VectorXd root_step = Eigen::VectorXd::Zero(num_dofs_);
    for (int i : translation_dofs_) root_step[i] = step[i];
    for (int i = rotation_dof_; i < rotation_dof_ + 3; ++i) root_step[i] = step[i];
    const body::BodyPose root = RootPose(latent).Plus(root_step);
    for (int i = 0; i < 3; ++i) {
      const int dof = translation_dofs_[i];
      double t = root.values()[dof];
      if (dof_scales[dof] != 0 && Reflect(lower_[dof], upper_[dof], &t))
        out[kVelocity + i] = -out[kVelocity + i];
      out[kTranslation + i] = t;
      out[kRotation + i] = root.values()[rotation_dof_ + i];
    }
  }
  const int r0 = kCoefficients + num_modes_;
  bool joints_move = false;
  for (int j = 0; j < num_joints_; ++j) {
    const int dof = walking_->cycle_dofs[j];
    if (dof_scales[dof] == 0) continue;
    out[r0 + j] += step[dof];
    joints_move = true;
  }
  if (joints_move) {
    const Eigen::VectorXd cycle = CyclePose(out[kPhase], out.segment(kCoefficients, num_modes_));
    for (int j = 0; j < num_joints_; ++j)
      if (dof_scales[walking_->cycle_dofs[j]] != 0) LimitJoint(j, cycle[j], &out);
  }
  return out;
}

body::BodyPose PcaWalking::ToPose(const Eigen::VectorXd& latent) const {
  CheckLatent(latent);
  body::BodyPose pose = RootPose(latent);
  const Eigen::VectorXd cycle =
      CyclePose(latent[kPhase], latent.segment(kCoefficients, num_modes_));
  const int r0 = kCoefficients + num_modes_;
  for (int j = 0; j < num_joints_; ++j) {
    const int dof = walking_->cycle_dofs[j];
    pose.mutable_values()[dof] = std::clamp(cycle[j] + latent[r0 + j], lower_[dof], upper_[dof]);
  }
  return pose;
}

double PcaWalking::Phase(const Eigen::VectorXd& latent) const {
  CheckLatent(latent);
  return latent[kPhase];
}

double PcaWalking::PhaseSpeed(const Eigen::VectorXd& latent) const {
  CheckLatent(latent);
  return latent[kSpeed];
}

Eigen::VectorXd PcaWalking::Coefficients(const Eigen::VectorXd& latent) const {
  CheckLatent(latent);
  return latent.segment(kCoefficients, num_modes_);
}

Eigen::VectorXd PcaWalking::Residual(const Eigen::VectorXd& latent) const {
  CheckLatent(latent);
  return latent.tail(num_joints_);
}

}  // namespace conetrack::prior
