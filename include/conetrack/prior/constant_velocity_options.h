// Options of the constant-velocity motion prior (constant_velocity.h), kept
// apart so that MotionPriorOptions (motion_prior.h) can hold them by value.
#pragma once

#include "conetrack/core/options.h"

#include <string_view>

namespace conetrack::prior {

// The groups of DOFs that share noise levels. A DOF's group follows from the
// name of the part it moves (GroupOfDof, constant_velocity.h):
//   root part, or a part whose name contains "torso":
//       prismatic DOFs -> kGlobalTranslation, all others -> kGlobalRotation;
//   name contains "head" or "neck"                       -> kNeck;
//   name contains "arm" or "hand" (upper_arm, forearm)   -> kRightArm / kLeftArm;
//   name contains "thigh", "shin", "leg" or "foot"       -> kRightLeg / kLeftLeg;
// the side from "right" / "left" in the part name. Every other DOF (a part
// with another name, or a limb whose name gives no side) is in kOther; a
// prismatic DOF off the root is in kGlobalTranslation, the only group in mm.
enum class DofGroup {
  kGlobalTranslation,
  kGlobalRotation,
  kNeck,
  kRightArm,
  kLeftArm,
  kRightLeg,
  kLeftLeg,
  kOther
};
inline constexpr int kNumDofGroups = 8;

// "global_translation", "global_rotation", "neck", "right_arm", "left_arm",
// "right_leg", "left_leg", "other".
std::string_view DofGroupName(DofGroup group);

// Standard deviations of the per-frame Gaussian noise of one group: mm and
// mm/frame for kGlobalTranslation, radians and radians/frame otherwise.
struct GroupSigmas {
  // Noise added to the pose step (sigma_q), >= 0.
  double position = 0.0;
  // Noise added to the velocity (sigma_v), >= 0.
  double velocity = 0.0;
};

// What happens when a step leaves a bounded DOF's [min, max].
enum class LimitPolicy {
  // Fold the value back into the range as off a mirror (repeatedly for steps
  // longer than the range) and flip the sign of that DOF's velocity for an
  // odd number of reflections: the joint bounces off its stop.
  kReflect,
  // Clamp the value to the limit and set that DOF's velocity to 0: the joint
  // stops at its stop.
  kClamp,
};

struct ConstantVelocityOptions {
  // Per-frame noise levels per group. The defaults are starting points for
  // 25-30 fps video, not fitted values: the root moves slowly, the arms,
  // which move fastest (and are lost first), get the largest noise.
  GroupSigmas global_translation{5.0, 2.0};  // mm, mm/frame
  GroupSigmas global_rotation{0.01, 0.005};  // rad, rad/frame
  GroupSigmas neck{0.02, 0.01};
  GroupSigmas right_arm{0.05, 0.02};
  GroupSigmas left_arm{0.05, 0.02};
  GroupSigmas right_leg{0.03, 0.015};
  GroupSigmas left_leg{0.03, 0.015};
  GroupSigmas other{0.02, 0.01};
  // alpha in v_t = alpha v_{t-1} + n_v, in [0, 1]: 1 is pure constant
  // velocity; 0 makes v_t pure noise, so the pose does a random walk with
  // per-frame variance sigma_q^2 + sigma_v^2.
  double velocity_damping = 1.0;
  // A further factor on the joints' velocities (every group but the global
  // translation and rotation), in [0, 1]: v_t = velocity_damping *
  // joint_velocity_damping * v_{t-1} + n_v for a joint DOF. 0 keeps the
  // root's constant velocity (a walker moves steadily) and makes the joints
  // a random walk: a tracker selects particles by their pose, not their
  // velocity, and a swinging limb's velocity noise, kept from frame to frame,
  // carries the selected particles away (tracker.h).
  double joint_velocity_damping = 1.0;
  // Joint limits. Reflection is the default: clamping piles the particles
  // that overshoot onto the limit itself, a point mass of identical poses
  // pressed against the stop that sticks there; reflection keeps the
  // propagated density smooth inside the range and turns the motion back.
  LimitPolicy limit_policy = LimitPolicy::kReflect;

  // The fields' table (core/options.h).
  void VisitFields(OptionVisitor& v);
  const GroupSigmas& sigmas(DofGroup group) const;
  // Throws InputError naming the field for a negative or non-finite sigma, a
  // damping outside [0, 1] or an unknown limit policy.
  void Check() const;
};

}  // namespace conetrack::prior
