// conetrack synth: its arguments and run function, shared with `conetrack demo`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "command.h"

namespace conetrack::tools {

namespace fs = std::filesystem;

struct SynthArgs {
  fs::path out;
  int frames = 60;  // 0 with --motion/--mocap: every frame from --start-time to the end
  double fps = 30.0;
  int width = 640;
  int height = 480;
  std::string background;  // empty: the shared video's first frame, if present
  int background_frame = 0;
  fs::path body = DefaultBodyModelPath();
  double subject_height_mm = 0.0;
  fs::path camera;
  double distance_mm = 0.0;
  double camera_height_mm = 1000.0;
  double azimuth_deg = -60.0;
  double fov_deg = 50.0;
  fs::path pose;
  fs::path motion;          // a pose sequence in the ground-truth layout (conetrack retarget)
  fs::path mocap;           // a motion-capture file (.amc or .bvh), retargeted onto --body
  fs::path asf;             // the skeleton of an .amc (default: the .asf beside it)
  double amc_fps = 120.0;   // frame rate of an .amc
  double start_time = 0.0;  // s into --motion / --mocap
  fs::path clothing_photos;  // a labelled image directory (joints.csv) to cut clothing from
  int clothing_images = 0;   // only its first N images (0: all)
  double walk_speed = 1270.0;
  double walk_period = 1.1;
  double heading_deg = 0.0;
  double noise = 2.0;
  double blur = 0.0;
  int motion_blur = 1;
  int supersampling = 2;
  bool random_appearance = false;
  uint64_t seed = 1;
  std::string video_name = "video.avi";
  bool save_frames = false;
};

// Renders the sequence into args.out; throws conetrack::Error on bad input.
int RunSynth(const SynthArgs& args);

}  // namespace conetrack::tools
