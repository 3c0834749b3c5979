// conetrack evaluate-prior: how well a motion prior predicts held-out motion
// capture, h frames ahead of two known frames (prior/prediction_errors.h).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.h"
#include "conetrack/core/error.h"
#include "conetrack/core/progress.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/trial_list.h"
#include "conetrack/prior/prediction_errors.h"
#include "option_flags.h"
#include "prior_args.h"
#include "conetrack/experiment/run_settings.h"

namespace conetrack::tools {
namespace {

namespace fs = std::filesystem;

struct EvaluatePriorArgs {
  experiment::PriorChoice prior;
  fs::path config;  // --config: the priors' noise levels (track.h ReadConfigSettings)
  fs::path mocap;
  fs::path asf;
  double amc_fps = 120.0;
  prior::PredictionOptions prediction;
  bool json = false;
  fs::path out;
};

nlohmann::json HorizonsJson(const std::vector<int>& horizons,
                            const std::vector<prior::PredictionSums>& sums, int starts) {
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < horizons.size(); ++i) {
    const prior::PredictionSums& s = sums[i];
    list.push_back({{"horizon", horizons[i]},
                    {"mean_mm", s.mean / starts},
                    {"best_of_n_mm", s.best / starts},
                    {"held_still_mm", s.still / starts},
                    {"mean_root_relative_mm", s.mean_rr / starts},
                    {"best_of_n_root_relative_mm", s.best_rr / starts},
                    {"held_still_root_relative_mm", s.still_rr / starts}});
  }
  return list;
}

void PrintRows(const std::string& name, int starts, const std::vector<int>& horizons,
               const std::vector<prior::PredictionSums>& sums) {
  for (size_t i = 0; i < horizons.size(); ++i) {
    const prior::PredictionSums& s = sums[i];
    std::printf("%-32s %6s %4d | %8.1f %8.1f %8.1f | %8.1f %8.1f %8.1f\n",
                i == 0 ? name.c_str() : "", i == 0 ? std::to_string(starts).c_str() : "",
                horizons[i], s.mean / starts, s.best / starts, s.still / starts, s.mean_rr / starts,
                s.best_rr / starts, s.still_rr / starts);
  }
}

// The checks of the arguments that name their flags.
void CheckArgs(const EvaluatePriorArgs& args) {
  if (!(args.amc_fps > 0))
    throw InputError(fmt::format("--amc-fps must be > 0 (got {})", args.amc_fps));
  if (!args.out.empty() && args.out.extension() != ".json")
    throw InputError(fmt::format("--out: expected a .json file (got {})", args.out.string()));
  if (!fs::exists(args.mocap))
    throw InputError(args.mocap.string(), 0,
                     "--mocap: the motion file or trial list does not exist");
}

nlohmann::json ToJson(const EvaluatePriorArgs& args, const prior::MotionPrior& prior,
                      const prior::MotionPriorOptions& options, double fps,
                      const prior::PredictionEvaluation& evaluation) {
  nlohmann::json j;
  j["command"] = "evaluate-prior";
  j["prior"] = std::string(prior.Name());
  j["prior_model"] = options.model_path;
  j["config"] = args.config.string();
  j["mocap"] = args.mocap.string();
  j["fps"] = fps;
  j["samples"] = args.prediction.samples;
  j["stride"] = args.prediction.stride;
  j["seed"] = args.prediction.seed;
  j["horizons"] = args.prediction.horizons;
  j["definition"] =
      "per start t (t = 1, 1 + stride, ...): latent InitMoving(pose[t-1], pose[t]), samples "
      "propagated h steps; error = MPJPE over the 15 joints vs pose[t+h] (mm), root_relative "
      "with the pelvis subtracted; mean = over samples then starts, best_of_n = min over samples "
      "then mean over starts, held_still = pose[t] vs pose[t+h]; overall = mean over all starts";
  j["trials"] = nlohmann::json::array();
  for (const prior::TrialPrediction& r : evaluation.trials)
    j["trials"].push_back({{"name", r.name},
                           {"type", r.type},
                           {"frames", r.frames},
                           {"starts", r.starts},
                           {"horizons", HorizonsJson(args.prediction.horizons, r.sums, r.starts)}});
  j["overall"] = {{"trials", static_cast<int>(evaluation.trials.size())},
                  {"starts", evaluation.overall_starts},
                  {"horizons", HorizonsJson(args.prediction.horizons, evaluation.overall,
                                            evaluation.overall_starts)}};
  return j;
}

void PrintTable(const EvaluatePriorArgs& args, const prior::MotionPrior& prior,
                const prior::MotionPriorOptions& options, double fps,
                const prior::PredictionEvaluation& evaluation) {
  const std::vector<prior::TrialPrediction>& results = evaluation.trials;
  std::printf("evaluate-prior: prior %s%s\n", std::string(prior.Name()).c_str(),
              options.model_path.empty() ? " (no trained model)"
                                         : (" (model " + options.model_path + ")").c_str());
  std::printf(
      "trials: %zu held-out from %s at %g Hz; N = %d samples per start, stride %d, seed %llu\n",
      results.size(), args.mocap.c_str(), fps, args.prediction.samples, args.prediction.stride,
      static_cast<unsigned long long>(args.prediction.seed));
  std::printf(
      "MPJPE (mm) over the 15 joints at h frames after the start: mean (over samples, then "
      "starts),\nbest of N (min over samples, mean over starts), still (the start pose held); "
      "rr = root-relative\n");
  std::printf("%-32s %6s %4s | %8s %8s %8s | %8s %8s %8s\n", "trial", "starts", "h", "mean", "best",
              "still", "mean_rr", "best_rr", "still_rr");
  for (const prior::TrialPrediction& r : results)
    PrintRows(r.name, r.starts, args.prediction.horizons, r.sums);
  if (results.size() > 1)
    PrintRows("overall", evaluation.overall_starts, args.prediction.horizons, evaluation.overall);
}

void RunEvaluatePrior(const EvaluatePriorArgs& args) {
  CheckArgs(args);
  const prior::MotionPriorOptions options =
      experiment::MakePriorOptions(args.prior, experiment::ReadConfigSettings(args.config).tracker.prior);
  const auto model =
      std::make_shared<const body::BodyModel>(io::ReadBodyModel(experiment::DefaultBodyModelPath()));
  const std::unique_ptr<prior::MotionPrior> prior = prior::MotionPrior::Create(options, model);
  const io::TrialList list = io::ReadTrialList(args.mocap, args.amc_fps, args.asf);
  if (list.held_out.empty())
    throw InputError(args.mocap.string(), 0, "the trial list has no held_out trials to evaluate");
  const std::vector<prior::MotionTrial> trials = experiment::LoadTrials(list.held_out, *model, list.fps);

  Progress progress("evaluate-prior", static_cast<int64_t>(trials.size()), "trials");
  const prior::PredictionEvaluation evaluation = prior::EvaluatePrediction(
      *prior, model, trials, args.prediction, [&](int) { progress.Tick(); });
  progress.Finish();

  const nlohmann::json j = ToJson(args, *prior, options, list.fps, evaluation);
  if (!args.out.empty()) {
    if (!args.out.parent_path().empty()) fs::create_directories(args.out.parent_path());
    std::ofstream file(args.out);
    file << j.dump(2) << '\n';
    if (!file) throw InputError(args.out.string(), 0, "--out: cannot write the JSON file");
    spdlog::info("wrote {}", args.out.string());
  }
  if (args.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    PrintTable(args, *prior, options, list.fps, evaluation);
  }
}

}  // namespace

void AddEvaluatePriorCommand(CLI::App& app) {
  auto args = std::make_shared<EvaluatePriorArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate-prior",
      "Measure how well a motion prior predicts held-out motion capture. Each trial (a motion\n"
      "file, or the held_out trials of a trial list) is retargeted onto the default body model\n"
      "at 30 Hz. At start frames t = 1, 1 + S, ... (while t + the largest horizon < frames) the\n"
      "prior starts from the true poses of frames t-1 and t (InitMoving: the constant-velocity\n"
      "prior takes their velocity) and N samples are each propagated h frames. The error of a\n"
      "sample is the MPJPE over the 15 joints against the true pose of frame t+h (mm), also\n"
      "root-relative (pelvis subtracted from both). Reported per trial and overall, per horizon:\n"
      "mean (over samples, then starts), best of N (min over samples, then mean over starts:\n"
      "the best a filter with N particles could do) and, for reference, the start pose held\n"
      "still. A good prior beats 'still' in the mean and has a small best of N. Deterministic for\n"
      "a seed, whatever the number of threads.\n"
      "Example: conetrack evaluate-prior --prior constant-velocity --amc-fps 30\n"
      "  --mocap $CONETRACK_DATA/mocap/cmu_amc/35/walk30_00.amc --horizons 1,5,10 --json");
  AddPriorOptions(cmd, &args->prior);
  AddPriorConfigOption(cmd, &args->config);
  cmd->add_option("--mocap", args->mocap,
                  "A motion file (.amc/.bvh) or a trial list (.yaml, io/trial_list.h: its held_out "
                  "trials)")
      ->required();
  cmd->add_option("--asf", args->asf,
                  "Skeleton of a single .amc (default: the only .asf beside it)");
  cmd->add_option(
         "--amc-fps", args->amc_fps,
         "Frame rate of a single .amc (AMC files do not record it; CMU: 120, walk30_*: 30)")
      ->capture_default_str();
  auto flags = std::make_shared<OptionFlags>();
  flags->AddAll(cmd, FieldsOf(args->prediction));
  cmd->add_flag("--json", args->json,
                "Print JSON instead of the table: {prior, prior_model, mocap, fps, samples, "
                "stride, seed, horizons,\ndefinition, trials: [{name, type, frames, starts, "
                "horizons: [{horizon, mean_mm, best_of_n_mm,\nheld_still_mm, and the same "
                "_root_relative_mm}]}], overall: {trials, starts, horizons}}");
  cmd->add_option("--out", args->out, "Also write the JSON to this file (.json)");
  cmd->callback([args, flags] {
    flags->Apply(FieldsOf(args->prediction));
    RunEvaluatePrior(*args);
  });
}

}  // namespace conetrack::tools
