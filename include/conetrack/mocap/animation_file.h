// Reading any shared motion-capture file as an Animation (channel values,
// for `conetrack mocap-info`), and turning an Animation into the joint
// trajectories of joint_trajectories.h (what ReadMotionFile returns).
#pragma once

#include <filesystem>

#include "conetrack/mocap/joint_trajectories.h"
#include "conetrack/mocap/motion_file.h"
#include "conetrack/mocap/skeleton.h"

namespace conetrack::mocap {

// Reads an .amc (with its .asf, see MotionFileOptions) or a .bvh (in cm),
// chosen by the extension (case-insensitive). Throws InputError on an
// unknown extension, a missing file or malformed input.
Animation ReadAnimationFile(const std::filesystem::path& path,
                            const MotionFileOptions& options = {});

// The ASF skeleton of an .amc: `asf` if not empty, else the only .asf file
// in the AMC's directory. Throws InputError if there is none or several.
std::filesystem::path FindAsfFor(const std::filesystem::path& amc,
                                 const std::filesystem::path& asf = {});

// Every joint's point per frame, in mm in conetrack's frame
// (ConetrackFromMocap() * file-frame position). Names and points follow
// joint_trajectories.h: ASF bone -> its distal end, "root" -> the root's
// origin; BVH joint -> its origin (End Sites are "<parent>_end").
JointTrajectories ToJointTrajectories(const Animation& animation);

}  // namespace conetrack::mocap
