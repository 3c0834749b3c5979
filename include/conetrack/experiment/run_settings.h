// A run's settings made ready to use: the trained files its options name
// read (motion prior, likelihood model), a configuration file read over the
// defaults, motion-capture trials retargeted onto the tracked body. Shared by
// every job that tracks, trains or evaluates.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/io/trial_list.h"
#include "conetrack/likelihood/likelihood.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/prior/motion_trial.h"
#include "conetrack/tracker/tracker.h"
#include "conetrack/tracker/tracking_settings.h"

namespace conetrack::experiment {

// Which motion prior, and its trained file.
struct PriorChoice {
  std::string type = "constant-velocity";  // constant-velocity | walking | example
  std::string model = "default";           // a trained prior file, or "default"
};

// `base` (the noise levels of a configuration, say) with the type of
// `choice` and, for a learned type, its model read (io::LoadMotionPriorModel).
// InputError "--prior-model: ..." for a constant-velocity prior given a
// model, a missing model file or a model of another type.
prior::MotionPriorOptions MakePriorOptions(const PriorChoice& choice,
                                           prior::MotionPriorOptions base);

// Reads options->model from options->model_path (a file, "default" or
// "placeholder" = none) when a cue is listed, then options->Check().
// InputError "--likelihood-model: ..." for a missing or bad file or a cue
// the model cannot serve.
void LoadLikelihoodModel(likelihood::LikelihoodOptions* options);

// The keys of a results file's `config` that are a run's inputs (video,
// camera, init, frames: TrackInputs), which a configuration may not set.
const std::vector<std::string>& TrackInputKeys();

// tracker::TrackingSettings' defaults with the keys of the configuration
// `path` (a YAML file or a results file, io/options_yaml.h) read over them,
// each value checked at its line; `path` empty: the defaults.
tracker::TrackingSettings ReadConfigSettings(const std::filesystem::path& path);

// The tracker's options of `settings` with the prior's and the likelihood's
// files read and every value checked (TrackerOptions::Check): InputError on
// bad settings.
tracker::TrackerOptions MakeTrackerOptions(const tracker::TrackingSettings& settings);

// The trial retargeted onto `model` (mocap/retarget.h, the body fitted to the
// subject) at `fps`: its poses in `model`'s DOF layout.
prior::MotionTrial LoadTrial(const io::TrialSpec& spec, const body::BodyModel& model, double fps);
std::vector<prior::MotionTrial> LoadTrials(const std::vector<io::TrialSpec>& specs,
                                           const body::BodyModel& model, double fps);

}  // namespace conetrack::experiment
