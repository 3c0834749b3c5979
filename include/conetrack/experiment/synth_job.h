// One synthetic sequence from files: the motion (a walk, a held pose, a
// recorded pose sequence or motion capture retargeted onto the body), the
// camera, the background, the appearance (drawn, or cut from a labelled
// photograph), rendered into a directory with its exact ground truth.
// `conetrack synth` and `demo` run it.
#pragma once

#include <filesystem>
#include <string>

#include "conetrack/experiment/resources.h"
#include "conetrack/synth/sequence_motion.h"

namespace conetrack::experiment {

// The sequence's settings (their table gives the flags) and the inputs.
struct SynthJob : synth::SequenceOptions {
  std::filesystem::path out;
  std::string background;  // empty: the shared video's first frame, if present
  std::filesystem::path body = DefaultBodyModelPath();
  std::filesystem::path camera_file;  // --camera
  std::filesystem::path pose;
  std::filesystem::path motion;  // a pose sequence in the ground-truth layout (conetrack retarget)
  std::filesystem::path mocap;   // a motion-capture file (.amc or .bvh), retargeted onto --body
  std::filesystem::path clothing_photos;  // a labelled image directory (joints.csv)
  bool random_appearance = false;
  std::string video_name = "video.avi";
  bool save_frames = false;
};

struct SynthResult {
  int frames = 0;
  std::string body;  // the body model's name
  std::filesystem::path video, ground_truth, camera, preview;
};

// Renders the sequence into job.out: every input is read and checked before
// anything is written, and a failure leaves no partial files behind. Throws
// conetrack::Error on bad input.
SynthResult RunSynthJob(const SynthJob& job);

}  // namespace conetrack::experiment
