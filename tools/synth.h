// conetrack synth: its arguments and run function, shared with `conetrack demo`.
#pragma once

#include <filesystem>
#include <string>

#include "command.h"
#include "conetrack/synth/sequence_motion.h"

namespace conetrack::tools {

namespace fs = std::filesystem;

// The sequence's settings (their table gives the flags) and the command's inputs.
struct SynthArgs : synth::SequenceOptions {
  fs::path out;
  std::string background;  // empty: the shared video's first frame, if present
  fs::path body = DefaultBodyModelPath();
  fs::path camera_file;  // --camera
  fs::path pose;
  fs::path motion;           // a pose sequence in the ground-truth layout (conetrack retarget)
  fs::path mocap;            // a motion-capture file (.amc or .bvh), retargeted onto --body
  fs::path clothing_photos;  // a labelled image directory (joints.csv) to cut clothing from
  bool random_appearance = false;
  std::string video_name = "video.avi";
  bool save_frames = false;
};

// Renders the sequence into args.out; throws conetrack::Error on bad input.
int RunSynth(const SynthArgs& args);

}  // namespace conetrack::tools
