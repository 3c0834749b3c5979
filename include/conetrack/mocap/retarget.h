// Retargeting motion capture onto the cone body: joint correspondences,
// frame-rate conversion, body fit (body_fit.h) and per-frame IK
// (retarget_ik.h), with an honest residual.
//
// Correspondence (m_j, the mocap point of HumanEva joint j; a list means the
// mean of its points). CMU ASF, points at the bones' distal ends
// (joint_trajectories.h):
//   pelvis = mean(lhipjoint, rhipjoint)   the hip-joint centres' midpoint,
//            not "root": the cone body's pelvis is on its hip line (hips at
//            (+-95, 0, 0) mm from it), while the ASF root sits ~10 cm above
//            and ~5 cm behind the hip centres (07-walk.asf lhipjoint).
//   thorax = thorax (where the clavicles and the neck start), head = head
//            (the head bone's end, the top of the head), shoulders =
//            l/rclavicle, elbows = l/rhumerus, wrists = l/rradius, hips =
//            l/rhipjoint, knees = l/rfemur, ankles = l/rtibia.
// CMU-style BVH (shared/data/README.md, section 2; points are joint origins):
//   pelvis = mean(LeftUpLeg, RightUpLeg), thorax = Spine1 (= Neck: that
//   skeleton has no thorax segment), head = Head_end, shoulders = Left/RightArm,
//   elbows = Left/RightForeArm, wrists = Left/RightHand (it has no wrist
//   segment), hips = Left/RightUpLeg, knees = Left/RightLeg, ankles =
//   Left/RightFoot.
//
// Frame-rate conversion resamples the mocap points before the IK, by linear
// interpolation in time: output frame i is at t_i = i / fps_out, input
// sample s = t_i fps_in, m(t_i) = (1 - a) m(floor s) + a m(floor s + 1),
// a = s - floor s, for t_i up to the last input frame. At an integer ratio
// (120 -> 30 Hz) s is an integer and the output is exactly every 4th frame.
// Positions, not poses, are interpolated because the residual is then
// measured against what the mocap says at that instant; the IK then solves
// each output frame warm-started from the previous output frame. (Between
// two samples, a segment of length L turning by dtheta is shortened by at
// most L (1 - cos(dtheta / 2)): 0.16 mm for L = 500 mm and dtheta = 0.05 rad,
// a fast limb's turn per 120 Hz frame.) The body is fitted on every input
// frame.
//
// Residual: e_j(f) = |p_j(q_f) - m_j(f)| for every one of the 15 joints of
// the fitted body at its solved pose against the mapped mocap point, mm;
// reported per joint (mean, max over frames) and overall (mean, max over
// joints and frames). Nothing is left out or weighted away.
//
// Expected residual. The cone body reaches any hip-knee-ankle and shoulder-
// elbow-wrist chain of the fitted lengths exactly (a 3-DOF ball and a hinge,
// within the limits), and the head anywhere on its sphere about the thorax.
// What it cannot follow is the torso: one rigid piece from the hips to the
// shoulders, so spine bend and clavicle motion stay in the residual (the
// shared BVH skeleton's missing thorax and wrist segments do not: the body
// takes that skeleton's own lengths). In walking the thorax turns against the
// pelvis by the order of +-5 degrees and bends by a few degrees (trunk and
// pelvis motion in Perry & Burnfield, "Gait Analysis", 2nd ed., 2010): at the
// shoulders (~200 mm out, ~400 mm up) 5 and 3 degrees are 17 and 21 mm at the
// peaks, which a rigid fit splits between the hips and the shoulders, about 6
// mm on average on the 6 torso points; the limbs take a share of the error of
// the point they hang from. Over the 15 joints this predicts a mean of about
// 4-5 mm; the bound used in the tests is 10 mm, twice that, for the spread of
// trunk motion between subjects. A limb solved into the wrong branch (a knee
// flipped, an arm swapped) costs 100 mm or more and would show in the max,
// bounded at 60 mm for walks. Measured on the shared walks (mean, max): BVH
// walking_1-5 2.8-5.0 mm, 14-36 mm; ASF 07_01/02/09/10 4.7-5.9 mm, 36-46 mm;
// subject 35 (35_01, walk30_*) 3.7-5.0 mm, 15-21 mm. On the 6 torso points
// alone (BVH walks and 07_01) the best rigid fit (generalised Procrustes, any
// template) leaves 3.7-6.0 mm mean, so most of what remains is the rigid
// torso. The 07 maxima come from the hip-extension limit (-0.55 rad, relative
// to the rigid torso, which leans with the thorax): 07_01 has its left hip
// there in 37 and its right in 23 of its 316 frames.
//
// Restarts. Frame 0 starts from InitialPose (pelvis and heading from the
// targets) with each of PoseSolver::restart_poses() and keeps the lowest E.
// Later frames are warm-started from the previous frame's solution; when the
// largest joint residual then exceeds restart_threshold_mm, the restarts of
// frame 0 (plus the warm limbs under a freshly aligned torso) are tried too
// and the best is kept (RetargetResult::restarts counts such frames).
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/mocap/body_fit.h"
#include "conetrack/mocap/joint_trajectories.h"
#include "conetrack/mocap/retarget_ik.h"

namespace conetrack::mocap {

// For each of the 15 joints (kJointNames order), the mocap points whose mean
// is its target.
using CorrespondenceTable = std::array<std::vector<std::string>, body::kNumJoints>;
const CorrespondenceTable& Correspondence(SkeletonFamily family);
std::string FamilyName(SkeletonFamily family);  // "cmu_asf", "cmu_bvh"

// Targets per frame (mm, conetrack world). Throws InputError naming the
// source file and the missing point when the motion lacks one of the table's
// points, or when it has no frames.
std::vector<body::Joints3d> MapJoints(const JointTrajectories& motion);

// The motion at `fps` (> 0) by linear interpolation (see the file comment);
// the same motion when fps equals its rate. Throws InputError on fps <= 0 or
// a motion without frames or rate.
JointTrajectories Resample(const JointTrajectories& motion, double fps);

struct RetargetOptions {
  // Output frame rate, Hz; 0 = the input's. >= 0.
  double output_fps = 0.0;
  // Fit the body's dimensions to the mocap (body_fit.h); false keeps the
  // given model as is.
  bool fit_body = true;
  // Per-frame solver settings.
  PoseSolverOptions solver;
  // Largest joint residual (mm) after a warm-started solve above which the
  // restarts are tried too; > 0.
  double restart_threshold_mm = 80.0;

  // The table (core/options.h): output_fps, fit_body ("true"/"false"),
  // restart_threshold_mm, solver (a section).
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field that is out of range.
  void Check() const;
};

struct ResidualStats {
  double mean_mm = 0.0;
  double max_mm = 0.0;
};

struct RetargetResult {
  std::shared_ptr<const body::BodyModel> model;  // the fitted body
  BodyDimensions dimensions;                     // its dimensions (scale vs the given model)
  double input_fps = 0.0;
  int input_frames = 0;
  double fps = 0.0;                     // of the frames below
  std::vector<body::BodyPose> poses;    // one per output frame, within the limits
  std::vector<body::Joints3d> targets;  // m_j per output frame
  std::vector<body::Joints3d> joints;   // p_j(q) per output frame
  Eigen::MatrixXd residual_mm;          // frames x 15: e_j(f)
  std::array<ResidualStats, body::kNumJoints> per_joint;
  ResidualStats overall;
  int restarts = 0;  // frames (after the first) where the restarts were tried

  int NumFrames() const { return static_cast<int>(poses.size()); }
};

// Retargets `motion` onto `model` (sidenbladh.yaml layout, body_fit.h).
// `on_frame`, if set, is called after each output frame (for progress).
// Throws InputError on invalid options, a motion the correspondence cannot
// map, or a model the fit cannot adapt.
RetargetResult Retarget(const JointTrajectories& motion, const body::BodyModel& model,
                        const RetargetOptions& options,
                        const std::function<void(int frames_done)>& on_frame = {});

}  // namespace conetrack::mocap
