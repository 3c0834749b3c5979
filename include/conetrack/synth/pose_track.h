// A recorded motion (e.g. motion capture retargeted onto the body model) as
// poses sampled at a fixed rate, readable at any time in between: frame-rate
// conversion and motion-blur sub-frames for synthetic sequences.
//
// Between samples i and i + 1, at a = t fps - i in [0, 1),
//   pose(t) = p_i (+) a (p_{i+1} (-) p_i)
// with the BodyPose tangent-space Plus/Minus: linear in every joint angle and
// in the translation, and a geodesic (constant-speed slerp) of the global
// rotation on SO(3) (Sola et al., "A micro Lie theory", 2018, Eq. (25)-(26)).
// Joint limits hold at every time since each DOF moves between two in-limit
// values. Times before 0 or after the last sample clamp to the ends.
#pragma once

#include <vector>

#include "conetrack/body/body_pose.h"

namespace conetrack::synth {

class PoseTrack {
 public:
  // `poses` non-empty, all of one model; fps > 0. Throws InputError otherwise.
  PoseTrack(std::vector<body::BodyPose> poses, double fps);

  int NumSamples() const { return static_cast<int>(poses_.size()); }
  double fps() const { return fps_; }
  // Time of the last sample, s.
  double duration_s() const { return (NumSamples() - 1) / fps_; }
  const body::BodyPose& Sample(int i) const { return poses_[i]; }
  // The interpolated pose at time t (s), see the file comment.
  body::BodyPose Pose(double time_s) const;

 private:
  std::vector<body::BodyPose> poses_;
  double fps_;
};

}  // namespace conetrack::synth
