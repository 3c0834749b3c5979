#include "conetrack/experiment/run_settings.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "conetrack/core/error.h"
#include "conetrack/experiment/failure_training_job.h"
#include "conetrack/experiment/resources.h"
#include "conetrack/experiment/track_job.h"
#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/io/motion_prior_io.h"
#include "conetrack/io/options_yaml.h"
#include "conetrack/mocap/motion_file.h"
#include "conetrack/mocap/retarget.h"

namespace conetrack::experiment {

namespace fs = std::filesystem;

prior::MotionPriorOptions MakePriorOptions(const PriorChoice& choice,
                                           prior::MotionPriorOptions base) {
  base.type = choice.type;
  base.model_path.clear();
  base.walking_model.reset();
  base.example_model.reset();
  if (choice.type == "constant-velocity") {
    if (choice.model != "default")
      throw InputError(
          fmt::format("--prior-model: the constant-velocity prior has no trained model (got '{}')",
                      choice.model));
    base.Check();
    return base;
  }
  if (choice.type != "walking" && choice.type != "example") base.Check();  // lists the types
  const fs::path path =
      choice.model == "default" ? DefaultPriorModelPath(choice.type) : fs::path(choice.model);
  if (!fs::exists(path))
    throw InputError(fmt::format("--prior-model: {} does not exist{}", path.string(),
                                 choice.model == "default" ? " (train it with priors/recipe.sh)"
                                                           : ""));
  base.model_path = path.string();
  io::LoadMotionPriorModel(&base);
  base.Check();
  return base;
}

void LoadLikelihoodModel(likelihood::LikelihoodOptions* options) {
  options->model.reset();
  if (options->model_path != "placeholder" && !options->cues.empty()) {
    const fs::path path = LikelihoodModelPath(options->model_path);
    if (!fs::exists(path))
      throw InputError(fmt::format("--likelihood-model: {} does not exist{}", path.string(),
                                   options->model_path == "default"
                                       ? " (train it with models/likelihood/recipe.sh, or use "
                                         "--likelihood-model placeholder)"
                                       : ""));
    options->model =
        std::make_shared<const likelihood::LikelihoodModel>(io::ReadLikelihoodModel(path));
  }
  options->Check();
}

const std::vector<std::string>& TrackInputKeys() {
  static const std::vector<std::string> keys = [] {
    TrackInputs inputs;
    std::vector<std::string> out;
    for (const OptionInfo& f : ListFields(FieldsOf(inputs))) out.push_back(f.path);
    return out;
  }();
  return keys;
}

tracker::TrackingSettings ReadConfigSettings(const fs::path& path) {
  tracker::TrackingSettings s;
  if (path.empty()) return s;
  const io::ConfigText config = io::ReadConfigText(path, TrackInputKeys());
  io::ReadOptionsYaml(config.text, config.source, &s, config.rules);
  return s;
}

tracker::TrackerOptions MakeTrackerOptions(const tracker::TrackingSettings& s) {
  tracker::TrackerOptions options = s.tracker;
  const std::string& model = options.prior.model_path;
  options.prior = MakePriorOptions(
      PriorChoice{options.prior.type, model.empty() ? "default" : model}, options.prior);
  LoadLikelihoodModel(&options.likelihood);
  if (options.reinit.mode != reinit::ReinitMode::kOff) LoadFailureModel(&options.reinit.detector);
  options.Check();
  return options;
}

prior::MotionTrial LoadTrial(const io::TrialSpec& spec, const body::BodyModel& model, double fps) {
  mocap::MotionFileOptions read;
  read.asf = spec.asf;
  read.amc_fps = spec.amc_fps;
  read.Check();
  const mocap::JointTrajectories motion = mocap::ReadMotionFile(spec.file, read);
  mocap::RetargetOptions options;
  options.output_fps = fps;
  options.Check();
  const mocap::RetargetResult result = mocap::Retarget(motion, model, options);
  prior::MotionTrial trial;
  trial.name = spec.name;
  trial.motion_type = spec.type;
  trial.fps = result.fps;
  trial.poses.reserve(result.poses.size());
  for (const body::BodyPose& pose : result.poses) trial.poses.push_back(pose.values());
  spdlog::info("{} ({}): {} frames at {:g} Hz, retargeting residual {:.1f} mm mean", spec.name,
               spec.type, trial.NumFrames(), trial.fps, result.overall.mean_mm);
  return trial;
}

std::vector<prior::MotionTrial> LoadTrials(const std::vector<io::TrialSpec>& specs,
                                           const body::BodyModel& model, double fps) {
  std::vector<prior::MotionTrial> trials;
  trials.reserve(specs.size());
  for (const io::TrialSpec& spec : specs) trials.push_back(LoadTrial(spec, model, fps));
  return trials;
}

}  // namespace conetrack::experiment
