// Tracking configuration files: the settings of a `conetrack track` run in
// YAML, so that a run's choices (particles, prior and its noise levels, cues,
// annealing, resampling, features) can be written once, shared and repeated.
// The same text is the results file's `config` attribute (io/results.h), so
// a finished run's settings can be reused as they are: `track --config
// old/results.h5` (ReadTrackingSettings).
//
//   body: ""                        # body model YAML ("" = the default; ground-truth = the
//                                   # ground truth's own model, hands and feet included)
//   particles: 1000
//   seed: 1
//   prior: constant-velocity        # constant-velocity | walking | example
//   prior_model: ""                 # trained prior file ("" or default = the shipped one)
//   cues: edge,ridge,flow
//   cue_weights: 1
//   likelihood_model: default
//   partition_passes: 2
//   islands: 1                      # independent filters averaged (tracker/island_tracker.h)
//   feature_sigmas: [1, 2, 4]
//   roi_margin_px: 24
//   annealing: {survival: 0.5, diffusion: 0.5, decay: 0.5}
//   resampling: {scheme: systematic, ess_threshold: 0.5}
//   constant_velocity:              # prior/constant_velocity_options.h
//     global_translation: {position: 5, velocity: 0.6}
//     ...                           # global_rotation, neck, right_arm, left_arm,
//                                   # right_leg, left_leg, other
//     velocity_damping: 1
//     joint_velocity_damping: 0
//     limit_policy: reflect         # reflect | clamp
//   walking: {translation_sigma: 5, ...}   # prior/pca_walking_options.h, by field name
//   example: {leaf_size: 12, ...}          # prior/example_based_options.h, by field name
//
// Every key is optional: a key that is given replaces that setting, the
// others keep the value the caller put in (the command's defaults). The
// field names and meanings are those of the options structs named above
// (tracker/tracker.h for the tracker's own: partition_passes, islands, feature_sigmas,
// roi_margin_px, annealing). A results file's text also holds the run's
// inputs (video, camera, init, init_frame, first_frame, frames): read from
// a results file they are skipped (the new run names its own inputs); in a
// YAML file they are an error. Unknown keys, values of the wrong kind and
// values out of range are errors naming the file, the line and the field.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "conetrack/filter/resampling.h"
#include "conetrack/prior/constant_velocity_options.h"
#include "conetrack/prior/example_based_options.h"
#include "conetrack/prior/pca_walking_options.h"

namespace conetrack::io {

// The `body` value that takes the ground truth's (or a scene's) own model as it
// is, hands and feet included, where "" leaves them out: a benchmark
// sequence's body is fitted to its subject, so no shipped YAML is it.
inline constexpr const char* kGroundTruthBody = "ground-truth";

// The settings of a tracking run. The fields have no defaults of their own:
// the command fills them with its defaults before a file is read over them
// (tools/track.h), so that there is one place for each default.
struct TrackingSettings {
  std::string body;  // body model path; "" = the command's default; kGroundTruthBody
  int particles = 0;
  uint64_t seed = 0;
  std::string prior;             // motion prior type
  std::string prior_model;       // trained prior; "" or "default" = the shipped one
  std::string cues;              // comma-separated; "none" = the prior alone
  std::string cue_weights;       // one weight, or one per cue, comma-separated
  std::string likelihood_model;  // file, "default" or "placeholder"
  int partition_passes = 0;
  int islands = 0;
  std::vector<double> feature_sigmas;
  double roi_margin_px = 0.0;
  double annealing_survival = 0.0;
  double annealing_diffusion = 0.0;
  double annealing_decay = 0.0;
  double final_survival = 0.0;  // annealing: {final_survival}
  filter::ResamplingPolicy resampling;
  prior::ConstantVelocityOptions constant_velocity;
  prior::PcaWalkingOptions walking;
  prior::ExampleBasedOptions example;
};

// The inputs of a run, which a results file's `config` holds besides its
// settings (tools/track.h: TrackArgs).
struct TrackingInputs {
  std::string video;
  std::string camera;
  std::string init;
  int init_frame = -1;
  int first_frame = 0;
  int frames = 0;
};

// Where a text comes from: a configuration file, or the `config` attribute
// of a results file (whose input keys are then skipped).
enum class SettingsSource { kConfigFile, kResultsFile };

// The caller's rules for settings this module does not own (the tracker's
// ranges, tracker/tracker.h): throws InputError when `settings` break one.
using SettingsCheck = std::function<void(const TrackingSettings& settings)>;

// Reads the keys of `text` over *settings, which changes only when the whole
// text is good. `source` names the text in errors. The keys are applied one
// at a time, each followed by `check` (when given), so that a value that
// breaks a rule is reported at its own line. Throws InputError
// "<source>:<line>: <field>: <what>".
void ParseTrackingSettings(const std::string& text, const std::string& source, SettingsSource kind,
                           TrackingSettings* settings, const SettingsCheck& check = {});

// A .yaml/.yml configuration file, or a results file (.h5) whose `config`
// attribute is read; anything else is an InputError naming the file.
void ReadTrackingSettings(const std::filesystem::path& path, TrackingSettings* settings,
                          const SettingsCheck& check = {});

// Every setting as YAML, in the order of the header comment; doubles in
// their shortest form that reads back to the same value, so that
// ParseTrackingSettings(TrackingSettingsYaml(s)) gives s back exactly.
std::string TrackingSettingsYaml(const TrackingSettings& settings);

// A results file's `config` text: the inputs (video, camera, init,
// init_frame, first_frame, frames), then the settings as above.
std::string TrackingConfigYaml(const TrackingInputs& inputs, const TrackingSettings& settings);

}  // namespace conetrack::io
