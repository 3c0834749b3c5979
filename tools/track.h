// conetrack track: the tracker over a video, streamed to a results file.
// Shared with `conetrack demo` and `bench`.
#pragma once

#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "conetrack/core/options.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/tracker/tracker.h"
#include "conetrack/tracker/tracking_settings.h"

namespace conetrack::tools {

// The input keys of a results file's `config` (TrackInputs' fields), which a
// configuration file may not set.
const std::vector<std::string>& TrackInputKeys();

// The command's defaults (tracker::TrackingSettings) with the keys of the
// configuration `path` (a YAML file or a results file, io/options_yaml.h)
// read over them, each value checked at its line; `path` empty: the defaults.
tracker::TrackingSettings ReadConfigSettings(const std::filesystem::path& path);

// The tracker's options of `settings` with the prior's and the likelihood's
// files read (MakePriorOptions, LoadLikelihoodModel) and every value checked
// (TrackerOptions::Check): InputError on bad settings.
tracker::TrackerOptions MakeTrackerOptions(const tracker::TrackingSettings& settings);

// The motion prior sections of `settings` (constant_velocity, walking,
// example) with its prior type; MakePriorOptions (prior_args.h) reads the model.
prior::MotionPriorOptions PriorSectionsOf(const tracker::TrackingSettings& settings);

// --config of the prior commands (evaluate-prior, sample-prior), bound to
// *path: a configuration whose prior sections they use (ReadConfigSettings).
void AddPriorConfigOption(CLI::App* cmd, std::filesystem::path* path);

// The inputs of a run, which a results file's `config` holds before its
// settings (as text: the results record what was given).
struct TrackInputs {
  std::string video, camera, init;
  int init_frame = -1;
  int first_frame = 0;
  int frames = 0;
  void VisitFields(OptionVisitor& v);
};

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
  // Everything the run chooses: the command's defaults, then a --config
  // file's keys, then the flags given. settings.body empty: the ground
  // truth's model without hands and feet, else the default.
  tracker::TrackingSettings settings;
  int first_frame = 0;
  int frames = 0;                 // 0 = all
  double fps = 25.0;              // for image directories
};

// Returns the exit code; throws conetrack::Error on bad input.
int RunTrack(const TrackArgs& args);

}  // namespace conetrack::tools
