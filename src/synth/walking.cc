#include "conetrack/synth/walking.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/rotation.h"

namespace conetrack::synth {
namespace {

// Phases at which the support height is sampled, and harmonics kept of it (walking.h).
constexpr int kHeightSamples = 512;
constexpr int kHeightHarmonics = 6;

// von Mises bump: periodic in phi with period 1, peak 1 at mu.
double Bump(double phi, double mu, double kappa) {
  return std::exp(kappa * (std::cos(2.0 * kPi * (phi - mu)) - 1.0));
}

double Cos(double phi, double mu) { return std::cos(2.0 * kPi * (phi - mu)); }

double Frac(double x) {
  const double f = x - std::floor(x);
  return f >= 1.0 ? 0.0 : f;
}

}  // namespace

void WalkingOptions::VisitFields(OptionVisitor& v) {
  v.Number("period_s", &period_s, Range::Above(0), "Gait cycle, two steps (s)");
  v.Number("speed_mm_per_s", &speed_mm_per_s, Range::AtLeast(0), "Forward speed (mm/s)");
  v.Text(
      "start_xy_mm", "Ground position (world x,y, mm) of the pelvis at t = 0",
      [this] { return NumberText(start_xy_mm.x()) + "," + NumberText(start_xy_mm.y()); },
      [this](const std::string& text) {
        const std::size_t comma = text.find(',');
        if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
          throw InputError(fmt::format("start_xy_mm: expected x,y (got '{}')", text));
        start_xy_mm = {ParseNumber(text.substr(0, comma), "start_xy_mm x"),
                       ParseNumber(text.substr(comma + 1), "start_xy_mm y")};
      });
  v.Number("heading_rad", &heading_rad, Range::Any(),
           "Walking direction about world +z (rad); 0 walks along +y, pi/2 along -x");
  v.Number("phase", &phase, Range::ClosedOpen(0, 1), "Gait phase at t = 0 (0 = right heel strike)");
  v.Number("amplitude_scale", &amplitude_scale, Range::Closed(0, 1.5),
           "Scale of every joint excursion and of the pelvis sway (0 = a rigid upright glide)");
}

void WalkingOptions::Check() const {
  CheckFieldsOf(*this, "walking options");
  if (!start_xy_mm.allFinite()) {
    throw InputError("walking options: start_xy_mm must be finite");
  }
}

WalkingGait::WalkingGait(std::shared_ptr<const body::BodyModel> model, const WalkingOptions& options)
    : model_(std::move(model)), options_(options) {
  CONETRACK_CHECK(model_ != nullptr, "WalkingGait needs a model");
  options_.Check();
  const body::BodyModel& m = *model_;
  tx_ = m.DofIndex("global_tx");
  ty_ = m.DofIndex("global_ty");
  tz_ = m.DofIndex("global_tz");
  rot_ = m.global_rotation_dof();
  if (tx_ < 0 || ty_ < 0 || tz_ < 0 || rot_ < 0) {
    throw InputError(fmt::format(
        "walking: model '{}' needs global_tx, global_ty, global_tz and a global rotation", m.name()));
  }
  const Eigen::Vector3d expected[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                       Eigen::Vector3d::UnitZ()};
  const int translations[3] = {tx_, ty_, tz_};
  for (int i = 0; i < 3; ++i) {
    const body::Dof& d = m.dof(translations[i]);
    if (d.type != body::DofType::kPrismatic || d.part != m.dof(rot_).part ||
        !d.axis.isApprox(expected[i], 1e-9) || translations[i] > rot_) {
      throw InputError(fmt::format(
          "walking: model '{}': DOF '{}' must be a prismatic DOF of the root along world {}, before "
          "its rotation",
          m.name(), d.name, "xyz"[i]));
    }
  }
  neck_twist_ = m.DofIndex("neck_twist");
  for (auto [side, prefix] : {std::pair{&right_, "right_"}, std::pair{&left_, "left_"}}) {
    const std::string p = prefix;
    side->hip_flexion = m.DofIndex(p + "hip_flexion");
    side->hip_abduction = m.DofIndex(p + "hip_abduction");
    side->knee = m.DofIndex(p + "knee");
    side->shoulder_flexion = m.DofIndex(p + "shoulder_flexion");
    side->shoulder_abduction = m.DofIndex(p + "shoulder_abduction");
    side->elbow = m.DofIndex(p + "elbow");
  }

  // Support height c(phi) = -(lowest point with the pelvis at z = 0), its
  // truncated Fourier series F, and the lift that keeps F + lift >= c.
  std::vector<Eigen::Isometry3d> frames;
  std::vector<double> support(kHeightSamples);
  for (int i = 0; i < kHeightSamples; ++i) {
    body::ForwardKinematics(m, Values(static_cast<double>(i) / kHeightSamples, 0.0, 0.0), &frames);
    support[i] = -LowestPoint(m, frames);
  }
  height_cos_.assign(kHeightHarmonics + 1, 0.0);
  height_sin_.assign(kHeightHarmonics + 1, 0.0);
  for (int k = 0; k <= kHeightHarmonics; ++k) {
    for (int i = 0; i < kHeightSamples; ++i) {
      const double angle = 2.0 * kPi * k * i / kHeightSamples;
      height_cos_[k] += support[i] * std::cos(angle);
      height_sin_[k] += support[i] * std::sin(angle);
    }
    const double scale = (k == 0 ? 1.0 : 2.0) / kHeightSamples;
    height_cos_[k] *= scale;
    height_sin_[k] *= scale;
  }
  double lift = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < kHeightSamples; ++i) {
    lift = std::max(lift, support[i] - PelvisHeight(static_cast<double>(i) / kHeightSamples));
  }
  height_cos_[0] += lift;
}

double WalkingGait::PelvisHeight(double phase) const {
  double z = height_cos_[0];
  for (int k = 1; k <= kHeightHarmonics; ++k) {
    const double angle = 2.0 * kPi * k * phase;
    z += height_cos_[k] * std::cos(angle) + height_sin_[k] * std::sin(angle);
  }
  return z;
}

Eigen::VectorXd WalkingGait::Values(double phi, double height, double forward_mm) const {
  const body::BodyModel& m = *model_;
  const double a = options_.amplitude_scale;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.NumDofs());
  auto set = [&](int dof, double degrees) {
    if (dof >= 0) q[dof] = DegToRad(degrees);
  };
  auto drive = [&](const Side& side, double leg_phase, double arm_phase) {
    set(side.hip_flexion, 10.0 + 20.0 * a * Cos(leg_phase, 0.92));
    set(side.hip_abduction, -3.0 * a * std::sin(2.0 * kPi * leg_phase));
    set(side.knee, 3.0 + a * (15.0 * Bump(leg_phase, 0.15, 14.0) + 57.0 * Bump(leg_phase, 0.72, 3.5)));
    set(side.shoulder_flexion, -5.0 + 15.0 * a * Cos(arm_phase, 0.92));
    set(side.shoulder_abduction, 8.0);
    set(side.elbow, 20.0 + 8.0 * a * Cos(arm_phase, 0.92));
  };
  const double left_phase = Frac(phi + 0.5);
  drive(right_, phi, left_phase);
  drive(left_, left_phase, phi);
  const double yaw_deg = 3.0 * a * Cos(phi, 0.0);
  set(neck_twist_, -yaw_deg);

  const double heading = options_.heading_rad;
  q.segment<3>(rot_) = SO3Log(AxisAngle(Eigen::Vector3d::UnitZ(), heading + DegToRad(yaw_deg)));
  const double sway = 22.0 * a * std::sin(2.0 * kPi * phi);
  const double c = std::cos(heading), s = std::sin(heading);
  // Rz(heading) applied to (sway, forward) in the walker's frame.
  const Eigen::Vector3d pelvis(options_.start_xy_mm.x() + c * sway - s * forward_mm,
                               options_.start_xy_mm.y() + s * sway + c * forward_mm, height);
  const Eigen::Vector3d root_offset = m.part(m.dof(rot_).part).offset;
  q[tx_] = pelvis.x() - root_offset.x();
  q[ty_] = pelvis.y() - root_offset.y();
  q[tz_] = pelvis.z() - root_offset.z();

  for (int i = 0; i < m.NumDofs(); ++i) {
    const body::Dof& d = m.dof(i);
    if (d.type != body::DofType::kRotationVector) q[i] = std::clamp(q[i], d.min, d.max);
  }
  return q;
}

double WalkingGait::Phase(double time_s) const { return Frac(options_.phase + time_s / options_.period_s); }

body::BodyPose WalkingGait::Pose(double time_s) const {
  const double phi = Phase(time_s);
  return body::BodyPose(model_, Values(phi, PelvisHeight(phi), options_.speed_mm_per_s * time_s));
}

std::vector<body::BodyPose> WalkingGait::Sequence(double fps, int num_frames, double start_time_s) const {
  if (!(fps > 0.0 && std::isfinite(fps))) {
    throw InputError(fmt::format("walking: fps must be > 0 (got {})", fps));
  }
  if (num_frames < 0) {
    throw InputError(fmt::format("walking: num_frames must be >= 0 (got {})", num_frames));
  }
  std::vector<body::BodyPose> poses;
  poses.reserve(num_frames);
  for (int i = 0; i < num_frames; ++i) poses.push_back(Pose(start_time_s + i / fps));
  return poses;
}

body::BodyPose WalkingPose(std::shared_ptr<const body::BodyModel> model, const WalkingOptions& options,
                           double time_s) {
  return WalkingGait(std::move(model), options).Pose(time_s);
}

double LowestPoint(const body::BodyModel& model, const std::vector<Eigen::Isometry3d>& world_from_part) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < model.NumParts(); ++k) {
    const body::TruncatedCone cone = body::PartCone(model, k, world_from_part[k]);
    const double uz = cone.Axis().z();
    const double spread = std::sqrt(std::max(0.0, 1.0 - uz * uz));
    lowest = std::min({lowest, cone.proximal.z() - cone.radius_proximal * spread,
                       cone.distal.z() - cone.radius_distal * spread});
  }
  return lowest;
}

}  // namespace conetrack::synth
