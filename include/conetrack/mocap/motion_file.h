// Reading any shared motion-capture file into joint trajectories: the one
// entry point that commands (mocap-info, retarget, synth --mocap) use.
#pragma once

#include <filesystem>

#include "conetrack/core/options.h"
#include "conetrack/mocap/joint_trajectories.h"

namespace conetrack::mocap {

struct MotionFileOptions {
  // The ASF skeleton of an .amc file; empty: the only .asf file in the AMC's
  // directory (an error if there is none or more than one).
  std::filesystem::path asf;
  // Frame rate of an .amc file, which does not record its own (> 0). The
  // shared walk30_*/jog30_* files are 30 Hz, the others 120 Hz. Ignored for
  // BVH, whose Frame Time gives the rate.
  double amc_fps = 120.0;

  // The table (core/options.h): asf, amc_fps.
  void VisitFields(OptionVisitor& v);
  // Throws InputError "amc_fps must be > 0 (got x)".
  void Check() const;
};

// Reads an .amc (with its .asf) or a .bvh file, chosen by extension, and
// returns every joint's position per frame (mm, conetrack world frame).
// Throws InputError with the file, line and what was expected on malformed
// input.
JointTrajectories ReadMotionFile(const std::filesystem::path& path,
                                 const MotionFileOptions& options = {});

}  // namespace conetrack::mocap
