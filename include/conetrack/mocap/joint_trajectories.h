// Joint positions over time: where the motion-capture readers (ASF/AMC, BVH)
// hand a motion to the retargeting, which fits the cone body to it.
//
// Frames. The CMU files are Y up, right-handed, with the subject facing +Z
// and their left side towards +X in the rest pose (shared/data/README.md).
// conetrack's world is z up with the body facing +y and its right side
// towards +x at the zero pose (body_model.h). Positions here are already in
// conetrack's frame and in mm:
//   x_conetrack = -X_mocap,  y_conetrack = Z_mocap,  z_conetrack = Y_mocap
// (ConetrackFromMocap(), a proper rotation: det = +1).
#pragma once

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace conetrack::mocap {

// Which correspondence table maps a skeleton's joints onto the body model.
enum class SkeletonFamily {
  kCmuAsf,  // CMU Acclaim ASF/AMC (bones named root, lfemur, ltibia, ...)
  kCmuBvh,  // the CMU-style BVH of shared/data (joints Hips, LeftUpLeg, ...)
};

struct JointTrajectories {
  std::string source;  // the file the motion came from, for messages
  SkeletonFamily family = SkeletonFamily::kCmuAsf;
  double fps = 0.0;  // frames per second, > 0
  // One point per skeleton joint, named as the file names it. For ASF the
  // point of a bone is its distal end (where its children start) and "root"
  // is the root's origin; for BVH the point of a joint is its origin, and End
  // Sites are "<parent>_end".
  std::vector<std::string> names;
  std::vector<int> parents;  // index into names, -1 for the root
  // frames[f].col(j): point j at frame f, mm, conetrack world frame.
  std::vector<Eigen::Matrix3Xd> frames;

  int NumFrames() const { return static_cast<int>(frames.size()); }
  int NumJoints() const { return static_cast<int>(names.size()); }
  // Index of a point by name, or -1.
  int Index(std::string_view name) const;
};

// The rotation taking mocap-file coordinates to conetrack's (see above).
Eigen::Matrix3d ConetrackFromMocap();

}  // namespace conetrack::mocap
