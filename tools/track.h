// conetrack track: the tracker over a video, streamed to a results file.
// Shared with `conetrack demo`.
#pragma once

#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "conetrack/io/tracking_config.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/tracker/tracker.h"

namespace conetrack::tools {

// The settings of a run without a --config file or flags: the tracker's
// defaults (tracker::TrackerOptions) and those of the likelihood and prior
// flags (likelihood_args.h, prior_args.h).
io::TrackingSettings DefaultTrackingSettings();

// DefaultTrackingSettings() with the keys of the configuration `path` (a
// YAML file or a results file, io/tracking_config.h) read over them, each
// checked as the tracker would check it; `path` empty: the defaults.
io::TrackingSettings ReadConfigSettings(const std::filesystem::path& path);

// The tracker's options of `settings`, the prior's and the likelihood's
// files read (MakePriorOptions, MakeLikelihoodOptions) and every value
// checked (TrackerOptions::Check): InputError on bad settings.
tracker::TrackerOptions MakeTrackerOptions(const io::TrackingSettings& settings);

// The motion prior of `settings`' sections (constant_velocity, walking,
// example), with the tracker's prior type; MakePriorOptions (prior_args.h)
// sets the type and model.
prior::MotionPriorOptions PriorSectionsOf(const io::TrackingSettings& settings);

// --config of the prior commands (evaluate-prior, sample-prior), bound to
// *path: a configuration whose prior sections they use (ReadConfigSettings).
void AddPriorConfigOption(CLI::App* cmd, std::filesystem::path* path);

struct TrackArgs {
  std::filesystem::path video;
  std::filesystem::path camera;
  std::filesystem::path init;     // ground truth .h5 (frame init_frame) or a pose file
  int init_frame = -1;            // of a ground-truth init; -1: first_frame
  std::filesystem::path out;      // results .h5
  std::filesystem::path overlay;  // optional video
  std::filesystem::path csv;      // optional joints CSV
  bool save_particles = false;
  bool overlay_particles = false;
  // Everything the run chooses (io/tracking_config.h): the command's
  // defaults, then a --config file's keys, then the flags given. settings.body
  // empty: the ground truth's model without hands and feet, else the default.
  io::TrackingSettings settings = DefaultTrackingSettings();
  int first_frame = 0;
  int frames = 0;                 // 0 = all
  double fps = 25.0;              // for image directories
};

// Returns the exit code; throws conetrack::Error on bad input.
int RunTrack(const TrackArgs& args);

}  // namespace conetrack::tools
