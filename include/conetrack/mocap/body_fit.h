// Fitting the cone body's dimensions to a motion-capture subject.
//
// The cone body (models/body/sidenbladh.yaml) is rigid between its joints, so
// its dimensions are distances between the 15 HumanEva joints that no pose
// changes. With m_j(f) the mapped mocap point of joint j at frame f
// (retarget.h) and med_f the median over frames, each dimension is
//   limb segment (per side)   L = med_f |m_a(f) - m_b(f)|   for (a, b) =
//                             (hip, knee), (knee, ankle), (shoulder, elbow),
//                             (elbow, wrist);
//   hip half-width            h = med_f |m_lhip - m_rhip| / 2;
//   pelvis to thorax          t = med_f |m_thorax - m_pelvis|;
//   shoulders (per side)      s = med_f B(f)^T (m_sho(f) - m_pelvis(f)),
//                             coordinate by coordinate, in the torso frame
//                             B = [x y z] of the frame: x along m_rhip -
//                             m_lhip, z along m_thorax - m_pelvis made
//                             orthogonal to x, y = z x x (the model's torso
//                             frame: x right, y forward, z up; the shoulders'
//                             offsets from the pelvis);
//   neck to head top          n = med_f |m_head - m_thorax| (the head part
//                             starts at the thorax joint).
// Per side and in 3D because real skeletons are not symmetric: the shared
// BVH skeleton has its left shoulder 47 mm higher than its right and the
// right 21 mm further back (walking_4.bvh).
// The median, not the mean, because mocap distances between points that the
// real skeleton does not hold rigid (spine bend, clavicle motion) vary with
// the pose; the median is the typical value and ignores a few bad frames.
// Everything the mocap does not determine (radii, hands, feet) keeps the
// model's proportions, scaled by `scale` (SizeRatio, the overall size). On
// the model's own joints, in any pose, MeasureBody returns the model's
// dimensions exactly (the torso frame above is then the root's frame), so
// FitBodyModel(model, MeasureBody(joints of model)) is the identity.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/kinematics.h"

namespace conetrack::mocap {

struct BodyDimensions {
  double pelvis_to_thorax_mm = 0.0;
  // Shoulder joints from the pelvis in the torso frame (x right, y forward,
  // z up), mm.
  Eigen::Vector3d left_shoulder_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_shoulder_mm = Eigen::Vector3d::Zero();
  double hip_half_width_mm = 0.0;                            // from the pelvis to each hip
  double neck_to_head_top_mm = 0.0;                          // thorax joint to the head joint
  double left_upper_arm_mm = 0.0, right_upper_arm_mm = 0.0;  // shoulder to elbow
  double left_forearm_mm = 0.0, right_forearm_mm = 0.0;      // elbow to wrist
  double left_thigh_mm = 0.0, right_thigh_mm = 0.0;          // hip to knee
  double left_shin_mm = 0.0, right_shin_mm = 0.0;            // knee to ankle
  // Ratio of the overall size to the reference model's (1 for the model
  // itself); scales what the mocap does not determine (radii, hands, feet).
  double scale = 1.0;

  // Names and values in a fixed order, for reports (the shoulders as
  // left_shoulder_x_mm, ..., right_shoulder_z_mm).
  std::vector<std::pair<std::string, double>> Named() const;
};

// The dimensions (scale left at 1) from the 15 joints of every frame (mm,
// kJointNames order). Throws InputError when `frames` is empty or a length
// comes out non-positive or non-finite, or a shoulder on the wrong side
// (coincident or mislabelled points).
BodyDimensions MeasureBody(const std::vector<body::Joints3d>& frames);

// The dimensions of `model` (measured on its zero pose; scale 1).
BodyDimensions ModelDimensions(const body::BodyModel& model);

// Sum of the lengths of `dims` (segments, hip half-width, shoulders'
// distances from the pelvis) over the same sum of `reference`: the overall
// size ratio stored in BodyDimensions::scale.
double SizeRatio(const BodyDimensions& dims, const BodyDimensions& reference);

// `model` with its segments set to `dims` and `dims.scale` applied to what
// the dimensions do not set (radii, optional parts, other offsets). The
// model must have the layout of models/body/sidenbladh.yaml: pelvis and
// thorax the proximal and distal ends of the root part, its axis +z; head the
// distal end of a root child starting at the thorax; shoulders and hips the
// proximal ends of root children; elbows and knees the proximal ends of
// their children, wrists and ankles the distal ends of those, and every
// segment along its part's direction. Throws InputError saying which
// assumption fails. The result has `dims` as ModelDimensions (to rounding).
body::BodyModel FitBodyModel(const body::BodyModel& model, const BodyDimensions& dims);

}  // namespace conetrack::mocap
