// conetrack train-prior: trains a learned motion prior (the PCA walking cycle,
// prior/pca_walking.h, or the example-based snippet database,
// prior/example_based.h) on motion capture retargeted onto the cone body, and
// writes it as a prior file (io/motion_prior_io.h).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "command.h"
#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/timing.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/example_prior_io.h"
#include "conetrack/io/pca_walking_io.h"
#include "conetrack/io/trial_list.h"
#include "conetrack/prior/example_based.h"
#include "conetrack/prior/pca_walking.h"
#include "option_flags.h"
#include "conetrack/experiment/output_files.h"
#include "prior_args.h"

namespace conetrack::tools {

namespace fs = std::filesystem;

namespace {

struct TrainPriorArgs {
  std::string type;
  fs::path mocap;
  fs::path asf;
  double amc_fps = 120.0;
  fs::path out;
  fs::path body;
  bool json = false;
  bool mirror = false;
  prior::PcaWalkingTrainOptions walking;
  prior::ExampleTrainOptions example;
  std::string command_line;
};

nlohmann::json TrialNames(const std::vector<io::TrialSpec>& specs) {
  nlohmann::json names = nlohmann::json::array();
  for (const io::TrialSpec& s : specs) names.push_back({{"file", s.name}, {"type", s.type}});
  return names;
}

// The trainer's manifest with what only the command knows: the trial list,
// the held-out trials, the command line, the version and the date.
std::string Manifest(const std::string& trained_json, const TrainPriorArgs& args,
                     const io::TrialList& list, double seconds) {
  nlohmann::json manifest =
      trained_json.empty() ? nlohmann::json::object() : nlohmann::json::parse(trained_json);
  manifest["type"] = args.type;
  manifest["trial_list"] = list.source.string();
  manifest["fps"] = list.fps;
  manifest["mirror"] = args.mirror;
  manifest["train"] = TrialNames(list.train);
  manifest["held_out"] = TrialNames(list.held_out);
  manifest["command_line"] = args.command_line;
  manifest["conetrack_version"] = Version();
  manifest["created"] = UtcNowIso8601();
  manifest["seconds"] = seconds;
  return manifest.dump();
}

void PrintWalking(const prior::PcaWalkingModel& m) {
  std::printf("%-40s %7s\n", "trial", "cycles");
  for (size_t i = 0; i < m.trial_names.size(); ++i)
    std::printf("%-40s %7d\n", m.trial_names[i].c_str(), m.cycles_per_trial[i]);
  double cumulative = 0.0;
  for (int i = 0; i < m.num_modes; ++i) cumulative += m.explained_variance[i];
  std::printf("phase samples %d, %d cycle DOFs; k = %d modes explain %.1f%% of the variance\n",
              m.phase_samples, m.NumCycleDofs(), m.num_modes, 100.0 * cumulative);
  std::printf("explained variance per mode (%%):");
  for (int i = 0; i < std::min<int>(10, static_cast<int>(m.explained_variance.size())); ++i)
    std::printf(" %.1f", 100.0 * m.explained_variance[i]);
  std::printf(
      "\nphase speed %.4f +- %.4f cycles/frame (period %.2f s at %g Hz), range [%.4f, %.4f]\n",
      m.speed_mean, m.speed_sd, 1.0 / (m.speed_mean * m.fps), m.fps, m.speed_min, m.speed_max);
}

void PrintExample(const prior::ExampleModel& m) {
  std::printf("%-40s %-18s %9s\n", "trial", "type", "snippets");
  std::vector<int> counts(m.trial_names.size(), 0);
  for (int t : m.trial_index) ++counts[t];
  for (size_t i = 0; i < m.trial_names.size(); ++i)
    std::printf("%-40s %-18s %9d\n", m.trial_names[i].c_str(), m.motion_types[i].c_str(),
                counts[i]);
  std::printf(
      "%d snippets of %d frames, %d features, projected to d = %d (%.1f%% of the "
      "variance)\n",
      m.NumSnippets(), m.window, m.FeatureDim(), m.PcaDim(), 100.0 * m.explained_variance);
}

void RunTrainPrior(const TrainPriorArgs& args) {
  if (args.type != "walking" && args.type != "example")
    throw InputError(fmt::format("--type must be walking or example (got '{}')", args.type));
  if (args.out.empty() || args.out.filename().empty())
    throw InputError("--out must name a file (e.g. priors/walking_pca.h5)");
  args.type == "walking" ? args.walking.Check() : args.example.Check();
  const io::TrialList list = io::ReadTrialList(args.mocap, args.amc_fps, args.asf);
  if (list.train.empty())
    throw InputError(args.mocap.string(), 0, "the trial list has no train entries");
  const body::BodyModel model =
      io::ReadBodyModel(args.body.empty() ? experiment::DefaultBodyModelPath() : args.body);
  experiment::OutputFiles outputs(args.out.parent_path().empty() ? fs::path(".") : args.out.parent_path());
  outputs.Add(args.out.filename().string());

  const Timer timer;
  spdlog::info("retargeting {} training trials at {:g} Hz", list.train.size(), list.fps);
  std::vector<prior::MotionTrial> trials = experiment::LoadTrials(list.train, model, list.fps);
  if (args.mirror) trials = prior::WithMirrorImages(model, std::move(trials));
  const auto seconds = [&] { return timer.Seconds(); };
  nlohmann::json summary;
  if (args.type == "walking") {
    prior::PcaWalkingTrainOptions options = args.walking;
    options.fps = list.fps;
    prior::PcaWalkingModel trained = prior::TrainPcaWalking(model, trials, options);
    trained.manifest_json = Manifest(trained.manifest_json, args, list, seconds());
    io::WritePcaWalkingModel(args.out, trained);
    if (!args.json) PrintWalking(trained);
    summary = nlohmann::json::parse(trained.manifest_json);
  } else {
    prior::ExampleModel trained = prior::TrainExampleModel(model, trials, args.example);
    trained.manifest_json = Manifest(trained.manifest_json, args, list, seconds());
    io::WriteExampleModel(args.out, trained);
    if (!args.json) PrintExample(trained);
    summary = nlohmann::json::parse(trained.manifest_json);
  }
  outputs.Commit();
  if (args.json) {
    summary["out"] = args.out.string();
    std::printf("%s\n", summary.dump(2).c_str());
  } else {
    std::printf("wrote %s (%s prior, %zu training trials, %zu held out) in %.1f s\n",
                args.out.c_str(), args.type.c_str(), list.train.size(), list.held_out.size(),
                seconds());
  }
}

}  // namespace

void AddTrainPriorCommand(CLI::App& app) {
  auto args = std::make_shared<TrainPriorArgs>();
  CLI::App* cmd = app.add_subcommand(
      "train-prior",
      "Train a learned motion prior on motion capture and write it as a prior file (.h5).\n"
      "The trials (--mocap: a trial list YAML with train and held_out entries, see\n"
      "priors/*.trials.yaml, or one .amc/.bvh file) are retargeted onto the cone body at the\n"
      "list's frame rate (30 Hz: the tracker's video rate). Only the train entries are used;\n"
      "the held-out ones are recorded in the file's manifest for `conetrack evaluate-prior`.\n"
      "  --type walking: a PCA model of the walking cycle (Ormoneit, Sidenbladh, Black &\n"
      "    Hastie, NIPS 2000; Sidenbladh, Black & Fleet, ECCV 2000): gait cycles cut at the\n"
      "    hip-flexion crossings, resampled to --phase-samples phases, mean cycle and the k\n"
      "    principal modes explaining --explained-variance (reported), phase speeds.\n"
      "  --type example: a database of snippets (pose and velocity over --window frames) of\n"
      "    every trial, projected by PCA for the probabilistic tree search of the\n"
      "    example-based prior (Sidenbladh, Black & Sigal, ECCV 2002).\n"
      "Example: conetrack train-prior --type walking --mocap priors/walking_pca.trials.yaml\n"
      "  --out priors/walking_pca.h5        (priors/recipe.sh trains both shipped priors)");
  cmd->add_option("--type", args->type, "walking or example")->required();
  cmd->add_option("--mocap", args->mocap, "Trial list (.yaml) or one motion file (.amc/.bvh)")
      ->required();
  cmd->add_option("--asf", args->asf, "ASF skeleton of a single .amc file");
  cmd->add_option("--amc-fps", args->amc_fps, "Frame rate of a single .amc file (Hz)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Prior file to write (.h5)")->required();
  cmd->add_option("--body", args->body, "Body model YAML (default: models/body/sidenbladh.yaml)");
  auto walking = std::make_shared<OptionFlags>(), example = std::make_shared<OptionFlags>();
  walking->AddAll(cmd, FieldsOf(args->walking), {"num_modes", "fps"});  // fps: the list's
  walking->Add(cmd, FieldsOf(args->walking), "--modes", "num_modes");
  example->AddAll(cmd, FieldsOf(args->example));
  cmd->add_flag("--mirror", args->mirror,
                "Train on each trial's left-right mirror image as well (body/mirror.h)");
  cmd->add_flag("--json", args->json, "Print the manifest as JSON instead of the tables");
  cmd->callback([cmd, args, walking, example] {
    walking->Apply(FieldsOf(args->walking));
    example->Apply(FieldsOf(args->example));
    args->command_line = CommandLine(*cmd);
    RunTrainPrior(*args);
  });
}

}  // namespace conetrack::tools
