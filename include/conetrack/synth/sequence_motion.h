// What moves in a synthetic sequence (`conetrack synth`): a body model and
// its pose at any time t (s) from the first frame, made from the procedural
// walk (walking.h), a held pose, a recorded pose sequence (pose_track.h) or
// motion capture retargeted onto the body (mocap/retarget.h); and the
// sub-frame part frames of a frame's open shutter (renderer.h
// RenderMotionBlurred).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/core/options.h"
#include "conetrack/mocap/joint_trajectories.h"
#include "conetrack/mocap/motion_file.h"
#include "conetrack/mocap/retarget.h"
#include "conetrack/synth/appearance.h"
#include "conetrack/synth/renderer.h"
#include "conetrack/synth/scene.h"
#include "conetrack/synth/walking.h"

namespace conetrack::synth {

struct SequenceMotion {
  std::shared_ptr<const body::BodyModel> model;
  std::function<body::BodyPose(double time_s)> pose_at;
  bool moving = true;  // false for a held pose (nothing to blur)
  int max_frames = 0;  // frames the motion can fill at the sequence's rate, 0 = unbounded
  // For motion capture: how well the cone body follows it (mm, over the 15 joints; -1: none).
  double retarget_mean_mm = -1.0, retarget_max_mm = -1.0;
  std::string source;  // the recorded motion's file, for messages
  // A recorded motion's samples and their rate (Hz); 0 for the others.
  int recorded_frames = 0;
  double recorded_fps = 0.0;
};

// The walk of `options` (checked) on `model`, unbounded.
SequenceMotion WalkingMotion(std::shared_ptr<const body::BodyModel> model,
                             const WalkingOptions& options);
// `pose` held still; InputError naming `source` when it is outside the joint limits.
SequenceMotion HeldMotion(const body::BodyPose& pose, const std::string& source);
// `poses` (at `fps`) from `start_time_s` on, interpolated (PoseTrack) for
// frames at `output_fps`: max_frames = floor((duration - start) output_fps) + 1.
// InputError naming `source` when start_time_s is outside the poses' duration.
SequenceMotion RecordedMotion(std::vector<body::BodyPose> poses, double fps, double start_time_s,
                              double output_fps, const std::string& source);
// `trajectories` retargeted onto `base` (fitted to the subject, default
// RetargetOptions) at its own rate, then RecordedMotion of the fit; the
// residuals and the fit's frames are recorded. `on_frame` as in mocap::Retarget.
SequenceMotion MocapMotion(const mocap::JointTrajectories& trajectories,
                           const body::BodyModel& base, double start_time_s, double output_fps,
                           const std::string& source,
                           const std::function<void(int)>& on_frame = {});

// The number of frames to render: `frames`, or with 0 all the motion has
// (max_frames). InputError when frames < 0, frames = 0 for an unbounded
// motion, or more frames than the motion has.
int SequenceFrameCount(const SequenceMotion& motion, int frames, double fps, double start_time_s);

// Part frames (world_from_part) of frame `frame` at `fps`: `samples` >= 1
// sub-frames over an open shutter of half the frame interval, centred on the
// frame time (sub-frame k at t = frame / fps + (k / (samples - 1) - 1/2) / (2 fps));
// one, of `pose`, for a held motion or samples = 1.
std::vector<std::vector<Eigen::Isometry3d>> ShutterSamples(const SequenceMotion& motion,
                                                           const body::BodyPose& pose, int frame,
                                                           double fps, int samples);

struct SequenceRenderOptions {
  double fps = 30.0;     // frames per second, > 0
  int motion_blur = 1;   // sub-frames over the shutter (ShutterSamples), >= 1
  RenderOptions render;  // checked too
  uint64_t seed = 1;     // frame i's noise from StreamId({seed, i})
  // The fields' table (core/options.h): fps, motion_blur, render's fields at
  // this level, seed (the keys of SequenceOptions, which holds its own copies).
  void VisitFields(OptionVisitor& v);
  // InputError naming the field.
  void Check() const;
};

// Frame `frame` of a sequence, `pose` being the motion's pose at frame / fps:
// RenderMotionBlurred of its ShutterSamples with seed StreamId({seed, frame}),
// so that every frame is bit-identical whatever else is rendered.
Rendering RenderSequenceFrame(const camera::Camera& camera, const SequenceMotion& motion,
                              const body::BodyPose& pose, int frame, const cv::Mat& background,
                              const Appearance& appearance, const SequenceRenderOptions& options);

// Losses induced on purpose (the re-initialisation experiment of the
// failure-detection issue): an occluding bar that sweeps across a joint, and
// frames dropped from the sequence.
//  - The bar: a vertical band of occluder_width_px, full image height, in
//    flat grey occluder_grey, drawn over the rendered frames occluder_start
//    .. occluder_start + occluder_frames - 1; its centre moves linearly from
//    c - occluder_sweep_px / 2 to c + occluder_sweep_px / 2, c the column of
//    occluder_joint (body::kJointNames) in the middle one of those frames.
//  - Dropped frames: frames drop_start .. drop_start + drop_frames - 1 of the
//    motion are neither in the video nor in the ground truth, whose frames
//    stay numbered 0, 1, ... as the video's are: the tracker sees a jump of
//    drop_frames + 1 frames of motion between two consecutive frames.
// A start of -1 induces nothing.
struct InducedLosses {
  int occluder_start = -1;           // >= -1
  int occluder_frames = 10;          // >= 1
  double occluder_width_px = 40.0;   // > 0
  double occluder_sweep_px = 160.0;  // >= 0
  double occluder_grey = 60.0;       // in [0, 255]
  std::string occluder_joint = "right_wrist";
  int drop_start = -1;  // >= -1
  int drop_frames = 5;  // >= 1
  void VisitFields(OptionVisitor& v);
  bool Occluded(int frame) const {
    return occluder_start >= 0 && frame >= occluder_start &&
           frame < occluder_start + occluder_frames;
  }
  bool Dropped(int frame) const {
    return drop_start >= 0 && frame >= drop_start && frame < drop_start + drop_frames;
  }
  // The bar's centre column at `frame` (Occluded(frame)), given the joint's
  // column in the middle occluded frame.
  double OccluderCentre(int frame, double joint_column) const;
};

// The settings of a synthetic sequence (`conetrack synth`) in the units a
// person gives them (degrees), with their table (core/options.h): one level
// of keys, as synth.yaml records them. The inputs' paths (background, body,
// camera, pose and motion files, clothing photographs) are the command's.
struct SequenceOptions {
  int frames = 60;                 // >= 0; 0 with a recorded motion: all of it (SequenceFrameCount)
  double start_time_s = 0.0;       // into a recorded motion, >= 0
  int background_frame = 0;        // of a background video, >= 0
  double subject_height_mm = 0.0;  // the body scaled to this height, >= 0; 0 keeps the model's
  CameraPlacement camera;          // width, height, distance_mm, ... (its fields at this level)
  mocap::MotionFileOptions motion_file;  // asf, amc_fps
  int clothing_images = 0;               // cut clothing from the first N photographs only, 0 = all
  double walk_speed_mm_per_s = 1270.0;   // the procedural walk (walking.h), >= 0
  double walk_period_s = 1.1;            // > 0
  double heading_deg = 0.0;              // walking direction about +z
  double fps = 30.0;                     // > 0
  int motion_blur = 1;                   // sub-frames over the shutter, >= 1
  RenderOptions render = [] {            // supersampling, noise_sigma, ... (at this level)
    RenderOptions r;
    r.noise_sigma = 2.0;
    return r;
  }();
  uint64_t seed = 1;  // of the sensor noise and of a random appearance or clothing
  InducedLosses induced;  // occluder_*, drop_* (at this level)

  void VisitFields(OptionVisitor& v);
  // Every field's range, and those of the structs it holds.
  void Check() const;
  WalkingOptions Walking() const;
  SequenceRenderOptions Rendering() const { return {fps, motion_blur, render, seed}; }
};

}  // namespace conetrack::synth
