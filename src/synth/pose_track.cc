#include "conetrack/synth/pose_track.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "conetrack/core/error.h"

namespace conetrack::synth {

PoseTrack::PoseTrack(std::vector<body::BodyPose> poses, double fps) : poses_(std::move(poses)), fps_(fps) {
  if (poses_.empty()) throw InputError("a pose track needs at least one pose");
  if (!(fps_ > 0.0 && std::isfinite(fps_))) {
    throw InputError(fmt::format("a pose track needs fps > 0 (got {})", fps_));
  }
  for (const body::BodyPose& pose : poses_) {
    if (&pose.model() != &poses_.front().model()) {
      throw InputError("the poses of a pose track must share one body model");
    }
  }
}

body::BodyPose PoseTrack::Pose(double time_s) const {
  const double x = std::clamp(time_s * fps_, 0.0, static_cast<double>(NumSamples() - 1));
  const int i = std::min(static_cast<int>(std::floor(x)), NumSamples() - 1);
  const double a = x - i;
  if (a == 0.0 || i + 1 >= NumSamples()) return poses_[i];
  return poses_[i].Plus(a * poses_[i + 1].Minus(poses_[i]));
}

}  // namespace conetrack::synth
