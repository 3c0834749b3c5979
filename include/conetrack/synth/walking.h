// A built-in procedural walking motion: a parametric gait for synthetic
// ground-truth sequences. It is NOT motion capture and not a learned prior;
// it reproduces the main features of normal level walking with smooth
// periodic functions of the gait phase, with peak values and timings taken
// from published gait data:
//   D. A. Winter, "The Biomechanics and Motor Control of Human Gait", 2nd ed.,
//     1991 (joint angles at natural cadence);
//   J. Perry and J. M. Burnfield, "Gait Analysis: Normal and Pathological
//     Function", 2nd ed., 2010 (stride, cadence, trunk and arm motion,
//     centre-of-mass excursions);
//   M. P. Murray, S. B. Sepic and E. J. Barnard, "Patterns of sagittal
//     rotation of the upper limbs in walking", Phys. Ther. 47, 1967 (arm swing).
//
// Phase of each leg: phi(t) = frac(phase + t / period) for the right leg
// (phi = 0 at right heel strike; toe-off near 0.6), phi + 1/2 for the left.
// With the von Mises bump B(phi; mu, kappa) = exp(kappa (cos 2 pi (phi - mu) - 1))
// (periodic, peak 1 at mu) and A = amplitude_scale, in degrees:
//   hip flexion      10 + 20 A cos 2 pi (phi - 0.92)    (-10 .. +30: peak
//                    extension at 42%, peak flexion at 92%, Winter Fig. 3.13)
//   hip abduction    -3 A sin 2 pi phi                  (adduction in stance)
//   knee flexion     3 + A (15 B(phi; 0.15, 14) + 57 B(phi; 0.72, 3.5))
//                    (double bump: ~18 at loading response, ~60 in mid-swing)
//   shoulder flexion -5 + 15 A cos 2 pi (psi - 0.92),   psi = phase of the
//                    opposite leg (the arm swings with the contralateral leg)
//   shoulder abduction 8 (constant, so the arms clear the torso)
//   elbow flexion    20 + 8 A cos 2 pi (psi - 0.92)
//   trunk yaw        3 A cos 2 pi phi (right side forward at right heel
//                    strike), and neck twist = -trunk yaw (head faces ahead)
// The pelvis (root) moves, in the walker's frame (x right, y forward, z up):
//   x = 22 A sin 2 pi phi  (lateral sway over the stance leg, +-22 mm;
//       Perry: ~45 mm peak to peak),
//   y = speed t,
//   z = h(phi)  (see below),
// turned by `heading` about +z and added to `start_xy`. Defaults: period 1.1 s
// (cadence ~109 steps/min) and speed 1.27 m/s, i.e. a stride of ~1.4 m (Perry,
// Table 1-1 and Ch. 2). Joint profiles do not change with speed, so the feet
// can slide a little at other speeds; ankles are not modelled (the default
// model has no ankle DOF).
//
// Pelvis height h(phi), from the model's geometry (leg lengths, radii, feet):
// with the pelvis at z = 0, let c(phi) = -(lowest point of the body's solid)
// (LowestPoint, over the cones' rims, feet included if the model has them),
// sampled on 512 phases. h is c's Fourier series truncated after 6
// harmonics, lifted by the smallest constant that keeps h >= c on the
// samples. Hence the lowest point of the body is at z = 0 at least once a
// cycle, never below it, and always within about 1 cm of it: the stance foot
// stays on the floor. The vertical bob is therefore the one the legs imply,
// not a prescribed curve: +-8 mm, highest at mid-stance, for the default
// model without feet; +-11 mm with its rigid feet, which lift the body at
// double support because the trailing foot cannot plantarflex (a prescribed
// +-22 mm bob (Perry) on top of that geometry floats the body by up to 6 cm).
// DOFs the gait does not drive stay 0; DOFs it drives that the model lacks
// are skipped; every value is clamped into the model's limits (a no-op for
// the default model, whose ranges hold every profile).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/core/options.h"

namespace conetrack::synth {

struct WalkingOptions {
  // Duration of one gait cycle (two steps), s; > 0.
  double period_s = 1.1;
  // Forward speed, mm/s; >= 0. The stride (one cycle) is speed * period.
  double speed_mm_per_s = 1270.0;
  // Ground position (world x, y, mm) of the pelvis at t = 0.
  Eigen::Vector2d start_xy_mm = Eigen::Vector2d::Zero();
  // Walking direction: rotation about world +z (radians) of the model's
  // facing direction +y; 0 walks along +y, pi/2 along -x.
  double heading_rad = 0.0;
  // Gait phase at t = 0, in [0, 1); 0 = right heel strike.
  double phase = 0.0;
  // Scales every joint excursion and the pelvis sway, in [0, 1.5]; 0 gives
  // a rigid upright glide.
  double amplitude_scale = 1.0;

  // The fields' table (core/options.h); start_xy_mm is the text "x,y".
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field that is out of range.
  void Check() const;
};

class WalkingGait {
 public:
  // Throws InputError on invalid options or if the model lacks the global
  // translation (global_tx, global_ty, global_tz) or rotation DOFs.
  WalkingGait(std::shared_ptr<const body::BodyModel> model, const WalkingOptions& options);

  // The pose at time t (s), any t (negative times walk backwards in time).
  body::BodyPose Pose(double time_s) const;
  // Right-leg gait phase at time t, in [0, 1).
  double Phase(double time_s) const;
  // Poses at t = start_time_s + i / fps, i = 0 .. num_frames - 1.
  std::vector<body::BodyPose> Sequence(double fps, int num_frames, double start_time_s = 0.0) const;

  // Height of the pelvis (root origin, world z, mm) at right-leg phase phi.
  double PelvisHeight(double phase) const;
  // Its mean over a cycle.
  double mean_pelvis_height_mm() const { return height_cos_[0]; }
  double stride_length_mm() const { return options_.speed_mm_per_s * options_.period_s; }
  const WalkingOptions& options() const { return options_; }
  const std::shared_ptr<const body::BodyModel>& model_ptr() const { return model_; }

 private:
  // The DOF vector at phase phi with pelvis height `height` and forward
  // distance `forward_mm`.
  Eigen::VectorXd Values(double phi, double height, double forward_mm) const;

  std::shared_ptr<const body::BodyModel> model_;
  WalkingOptions options_;
  // Fourier coefficients of PelvisHeight (index = harmonic).
  std::vector<double> height_cos_, height_sin_;
  // DOF indices, -1 where the model lacks the DOF.
  int tx_ = -1, ty_ = -1, tz_ = -1, rot_ = -1, neck_twist_ = -1;
  struct Side {
    int hip_flexion = -1, hip_abduction = -1, knee = -1;
    int shoulder_flexion = -1, shoulder_abduction = -1, elbow = -1;
  };
  Side right_, left_;
};

// WalkingGait(model, options).Pose(time_s); builds the gait (512 forward
// kinematics for the pelvis height) on every call, so prefer WalkingGait
// for sequences.
body::BodyPose WalkingPose(std::shared_ptr<const body::BodyModel> model,
                           const WalkingOptions& options, double time_s);

// Lowest world z of the body's solid (mm): over parts, the lower of each
// cone's two rims, c_z - r sqrt(1 - u_z^2) for a disc centred at c with unit
// axis u and radius r.
double LowestPoint(const body::BodyModel& model, const std::vector<Eigen::Isometry3d>& world_from_part);

}  // namespace conetrack::synth
