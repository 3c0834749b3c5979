// One tracking run from files: the tracker (tracker/island_tracker.h) over a
// video, from an initial pose file or a ground truth's frame, streamed frame
// by frame to a results file (io/results.h) with an optional overlay video
// and joints CSV. `conetrack track`, `demo` and the experiment grids run it.
#pragma once

#include <filesystem>
#include <string>

#include "conetrack/core/options.h"
#include "conetrack/tracker/tracking_settings.h"

namespace conetrack::experiment {

// The inputs of a run, which a results file's `config` holds before its
// settings (as text: the results record what was given).
struct TrackInputs {
  std::string video, camera, init;
  int init_frame = -1;
  int first_frame = 0;
  int frames = 0;
  void VisitFields(OptionVisitor& v);
};

struct TrackJob {
  std::filesystem::path video;    // a file OpenCV reads, or an image directory
  std::filesystem::path camera;   // calibration YAML; its image size must match
  std::filesystem::path init;     // ground truth .h5 (frame init_frame) or a pose file
  int init_frame = -1;            // of a ground-truth init; -1: first_frame
  std::filesystem::path out;      // results .h5
  std::filesystem::path overlay;  // optional video
  std::filesystem::path csv;      // optional joints CSV
  bool save_particles = false;
  bool overlay_particles = false;
  // Everything the run chooses (defaults, a configuration, flags): body
  // empty = the default model without hands and feet, kGroundTruthBody =
  // the ground truth's own.
  tracker::TrackingSettings settings;
  int first_frame = 0;
  int frames = 0;                 // 0 = all
  double fps = 25.0;              // for image directories
  // InputError naming the flag for a frame range out of range.
  void Check() const;
};

// Runs the job; a killed run keeps every finished frame (the results are
// streamed). Throws conetrack::Error on bad input, naming the file.
void RunTrackJob(const TrackJob& job);

}  // namespace conetrack::experiment
