#include "conetrack/synth/sequence_motion.h"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/random.h"
#include "conetrack/synth/pose_track.h"

namespace conetrack::synth {

SequenceMotion WalkingMotion(std::shared_ptr<const body::BodyModel> model,
                             const WalkingOptions& options) {
  options.Check();
  auto gait = std::make_shared<WalkingGait>(model, options);
  SequenceMotion motion;
  motion.model = std::move(model);
  motion.pose_at = [gait](double t) { return gait->Pose(t); };
  return motion;
}

SequenceMotion HeldMotion(const body::BodyPose& pose, const std::string& source) {
  if (const auto bad = pose.LimitViolations(); !bad.empty())
    throw InputError(source, 0, "pose outside the joint limits: " + bad.front());
  SequenceMotion motion;
  motion.model = pose.model_ptr();
  motion.pose_at = [pose](double) { return pose; };
  motion.moving = false;
  return motion;
}

SequenceMotion RecordedMotion(std::vector<body::BodyPose> poses, double fps, double start_time_s,
                              double output_fps, const std::string& source) {
  auto model = poses.empty() ? nullptr : poses.front().model_ptr();
  const int recorded_frames = static_cast<int>(poses.size());
  auto track = std::make_shared<PoseTrack>(std::move(poses), fps);
  const double remaining_s = track->duration_s() - start_time_s;
  if (start_time_s < 0.0 || remaining_s < 0.0)
    throw InputError(fmt::format("start time {} s is outside {} ({:.3f} s long)", start_time_s,
                                 source, track->duration_s()));
  SequenceMotion motion;
  motion.model = std::move(model);
  motion.pose_at = [track, start_time_s](double t) { return track->Pose(start_time_s + t); };
  motion.max_frames = static_cast<int>(std::floor(remaining_s * output_fps + 1e-9)) + 1;
  motion.source = source;
  motion.recorded_frames = recorded_frames;
  motion.recorded_fps = fps;
  return motion;
}

SequenceMotion MocapMotion(const mocap::JointTrajectories& trajectories,
                           const body::BodyModel& base, double start_time_s, double output_fps,
                           const std::string& source, const std::function<void(int)>& on_frame) {
  const mocap::RetargetResult fit =
      mocap::Retarget(trajectories, base, mocap::RetargetOptions{}, on_frame);
  SequenceMotion motion = RecordedMotion(fit.poses, fit.fps, start_time_s, output_fps, source);
  motion.retarget_mean_mm = fit.overall.mean_mm;
  motion.retarget_max_mm = fit.overall.max_mm;
  return motion;
}

int SequenceFrameCount(const SequenceMotion& motion, int frames, double fps, double start_time_s) {
  if (frames == 0 && motion.max_frames > 0) return motion.max_frames;
  if (frames <= 0) throw InputError(fmt::format("frames must be > 0 (got {})", frames));
  if (motion.max_frames > 0 && frames > motion.max_frames)
    throw InputError(
        fmt::format("{} frames at {} fps need more motion than {} has after "
                    "{} s: at most {} frames (or 0 frames for all)",
                    frames, fps, motion.source, start_time_s, motion.max_frames));
  return frames;
}

std::vector<std::vector<Eigen::Isometry3d>> ShutterSamples(const SequenceMotion& motion,
                                                           const body::BodyPose& pose, int frame,
                                                           double fps, int samples) {
  if (!motion.moving || samples == 1) return {body::ForwardKinematics(pose)};
  std::vector<std::vector<Eigen::Isometry3d>> parts;
  for (int k = 0; k < samples; ++k) {
    const double t = frame / fps + (k / double(samples - 1) - 0.5) * 0.5 / fps;
    parts.push_back(body::ForwardKinematics(motion.pose_at(t)));
  }
  return parts;
}

void SequenceRenderOptions::VisitFields(OptionVisitor& v) {
  v.Number("fps", &fps, Range::Above(0), "Frame rate (frames/s)");
  v.Integer("motion_blur", &motion_blur, Range::AtLeast(1),
            "Sub-frames averaged over a half-frame shutter (1 = none)");
  render.VisitFields(v);
  v.Seed("seed", &seed, "Seed of the sensor noise (frame i's from StreamId({seed, i}))");
}

void SequenceRenderOptions::Check() const {
  CheckFieldsOf(*this, "sequence rendering");
  render.Check();
}

void InducedLosses::VisitFields(OptionVisitor& v) {
  v.Integer("occluder_start", &occluder_start, Range::AtLeast(-1),
            "First frame of an occluding bar sweeping across --occluder-joint (-1 = none)");
  v.Integer("occluder_frames", &occluder_frames, Range::AtLeast(1), "Frames the bar is drawn in");
  v.Number("occluder_width_px", &occluder_width_px, Range::Above(0), "The bar's width (px)");
  v.Number("occluder_sweep_px", &occluder_sweep_px, Range::AtLeast(0),
           "How far the bar's centre moves over its frames (px), centred on the joint");
  v.Number("occluder_grey", &occluder_grey, Range::Closed(0, 255), "The bar's grey level");
  v.Text(
      "occluder_joint", "The joint the bar sweeps across (a name of the 15 joints)",
      [this] { return occluder_joint; },
      [this](const std::string& text) {
        if (body::JointIndex(text) < 0)
          ThrowUnknownChoice("occluder joint", text,
                             "the 15 joints of docs/model.md, e.g. right_wrist");
        occluder_joint = text;
      });
  v.Integer("drop_start", &drop_start, Range::AtLeast(-1),
            "First frame of the motion to drop from the video and the ground truth (-1 = none)");
  v.Integer("drop_frames", &drop_frames, Range::AtLeast(1), "Frames dropped");
}

double InducedLosses::OccluderCentre(int frame, double joint_column) const {
  const double a = occluder_frames > 1
                       ? static_cast<double>(frame - occluder_start) / (occluder_frames - 1)
                       : 0.5;
  return joint_column + occluder_sweep_px * (a - 0.5);
}

void SequenceOptions::VisitFields(OptionVisitor& v) {
  v.Integer("frames", &frames, Range::AtLeast(0),
            "Number of frames (0 with a recorded motion: all of it)");
  v.Number("start_time_s", &start_time_s, Range::AtLeast(0),
           "Seconds into a recorded motion to start at");
  v.Integer("background_frame", &background_frame, Range::AtLeast(0),
            "Frame of a background video to use");
  v.Number("subject_height_mm", &subject_height_mm, Range::AtLeast(0),
           "Scale the body to this standing height (mm); 0 keeps the model's");
  camera.VisitFields(v);
  motion_file.VisitFields(v);
  v.Integer("clothing_images", &clothing_images, Range::AtLeast(0),
            "Cut clothing only from the first N labelled photographs (0 = all), e.g. 2500 to "
            "keep the last 500 LSPET images for evaluating likelihoods");
  v.Number("walk_speed_mm_per_s", &walk_speed_mm_per_s, Range::AtLeast(0), "Walking speed (mm/s)");
  v.Number("walk_period_s", &walk_period_s, Range::Above(0), "Gait cycle (s)");
  v.Number("heading_deg", &heading_deg, Range::Any(), "Walking direction about +z (deg)");
  v.Number("fps", &fps, Range::Above(0), "Frame rate (frames/s)");
  v.Integer("motion_blur", &motion_blur, Range::AtLeast(1),
            "Sub-frames averaged over a half-frame shutter (1 = none)");
  render.VisitFields(v);
  v.Seed("seed", &seed, "Seed of the sensor noise (and of a random appearance or clothing)");
  induced.VisitFields(v);
}

void SequenceOptions::Check() const {
  CheckFieldsOf(*this, "synth options");
  camera.Check();
  Rendering().Check();
}

WalkingOptions SequenceOptions::Walking() const {
  WalkingOptions walk;
  walk.speed_mm_per_s = walk_speed_mm_per_s;
  walk.period_s = walk_period_s;
  walk.heading_rad = DegToRad(heading_deg);
  return walk;
}

Rendering RenderSequenceFrame(const camera::Camera& camera, const SequenceMotion& motion,
                              const body::BodyPose& pose, int frame, const cv::Mat& background,
                              const Appearance& appearance, const SequenceRenderOptions& options) {
  return RenderMotionBlurred(camera, *motion.model,
                             ShutterSamples(motion, pose, frame, options.fps, options.motion_blur),
                             background, appearance, options.render,
                             StreamId({options.seed, static_cast<uint64_t>(frame)}));
}

}  // namespace conetrack::synth
