// conetrack train-failure / evaluate-failure: the failure detector's
// logistic model, fitted to and judged on tracking runs
// (experiment/failure_training_job.h).
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "conetrack/core/error.h"
#include "conetrack/experiment/failure_training_job.h"
#include "option_flags.h"

namespace conetrack::tools {

namespace fs = std::filesystem;

namespace {

struct RunFiles {
  std::vector<fs::path> results, truth;
  std::vector<experiment::FailureRun> Pairs() const {
    if (results.size() != truth.size())
      throw InputError(
          fmt::format("--results gives {} files, --truth {}: one ground truth per "
                      "results file, in the same order",
                      results.size(), truth.size()));
    std::vector<experiment::FailureRun> runs;
    for (size_t k = 0; k < results.size(); ++k) runs.push_back({results[k], truth[k]});
    return runs;
  }
};

void AddRunOptions(CLI::App* cmd, RunFiles* files) {
  cmd->add_option("--results", files->results,
                  "Results files tracked with --reinit detect (or auto)")
      ->required();
  cmd->add_option("--truth", files->truth, "Their sequences' groundtruth.h5, in the same order")
      ->required();
}

void PrintOperatingPoint(const char* name, const nlohmann::json& o) {
  const auto text = [](const nlohmann::json& v) {
    return v.is_null() ? std::string("n/a") : fmt::format("{:.3f}", v.get<double>());
  };
  std::printf("%s: precision %s, recall %s, false-positive rate %s\n", name,
              text(o["precision"]).c_str(), text(o["recall"]).c_str(),
              text(o["false_positive_rate"]).c_str());
}

}  // namespace

void AddTrainFailureCommand(CLI::App& app) {
  auto job = std::make_shared<experiment::FailureTrainingJob>();
  auto files = std::make_shared<RunFiles>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "train-failure",
      "Fit the failure detector's logistic model P(lost | chain features)\n"
      "(reinit/failure_training.h) to tracking runs and write it as a model HDF5. A sample is\n"
      "one limb chain on one frame of a run tracked with --reinit detect: its features (the\n"
      "chain's log ratio per sample, its drop below its running median, the same less the\n"
      "torso's, the end joint's 2D spread over the particles, ESS / N), labelled lost when its\n"
      "wrist or ankle is more than --lost-mm from the truth after root alignment. Newton's\n"
      "method on standardised features, both classes weighed alike. models/failure/recipe.sh\n"
      "trains the shipped models/failure/default.h5.\n"
      "Example: conetrack train-failure --results run1/results.h5 run2/results.h5\n"
      "  --truth seq1/groundtruth.h5 seq2/groundtruth.h5 --out failure.h5");
  AddRunOptions(cmd, files.get());
  cmd->add_option("--out", job->out, "Model file to write (.h5)")->required();
  auto flags = std::make_shared<OptionFlags>();
  flags->AddAll(cmd, FieldsOf(*job));
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  cmd->callback([job, files, flags, json] {
    experiment::FailureTrainingJob j = *job;
    flags->Apply(FieldsOf(j));
    j.runs = files->Pairs();
    const nlohmann::json s = experiment::RunFailureTraining(j);
    if (*json) return (void)std::printf("%s\n", s.dump(2).c_str());
    std::printf("trained %s on %d chain frames (%d lost, > %g mm) of %zu runs\n", j.out.c_str(),
                s["samples"].get<int>(), s["lost"].get<int>(), j.lost_mm, j.runs.size());
    std::printf("bias %.4f; weights:", s["bias"].get<double>());
    for (const auto& [name, w] : s["weights"].items())
      std::printf(" %s %.4f", name.c_str(), w.get<double>());
    std::printf("\ntraining ROC AUC %.3f; of each feature alone:", s["training_auc"].get<double>());
    for (const auto& [name, a] : s["feature_auc"].items())
      std::printf(" %s %.3f", name.c_str(), a.get<double>());
    std::printf("\n");
    PrintOperatingPoint("training, P(lost) > 0.5", s["training_at_0.5"]);
  });
}

void AddEvaluateFailureCommand(CLI::App& app) {
  auto job = std::make_shared<experiment::FailureEvaluationJob>();
  auto files = std::make_shared<RunFiles>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "evaluate-failure",
      "Judge a failure detector model on tracking runs it was not trained on: the ROC AUC\n"
      "of its P(lost) against the label (end joint more than the model's lost_mm from the\n"
      "truth, root-relative; or, with --lost-px, its 2D error), overall and per chain, beside\n"
      "that of the true 2D error of the end joint (what a detector that sees only the image\n"
      "can reach at best); precision, recall and false-positive\n"
      "rate at --threshold; the same of the k-of-n verdicts the runs recorded; optionally\n"
      "the ROC curve as a PNG (scripts/plot_roc.py).\n"
      "Example: conetrack evaluate-failure --results run/results.h5 --truth seq/groundtruth.h5\n"
      "  --roc-plot roc.png");
  AddRunOptions(cmd, files.get());
  cmd->add_option("--roc-plot", job->roc_plot, "ROC curve PNG (/usr/bin/python3, matplotlib)");
  cmd->add_option("--samples-csv", job->samples_csv,
                  "Every sample as a CSV row: run (index), frame_index, chain, the features, "
                  "error_mm, error_px, lost, probability");
  auto flags = std::make_shared<OptionFlags>();
  flags->AddAll(cmd, FieldsOf(*job));
  cmd->add_flag("--json", *json, "Print the evaluation (with the ROC points) as JSON");
  cmd->callback([job, files, flags, json] {
    experiment::FailureEvaluationJob j = *job;
    flags->Apply(FieldsOf(j));
    j.runs = files->Pairs();
    nlohmann::json e = experiment::RunFailureEvaluation(j);
    if (*json) return (void)std::printf("%s\n", e.dump(2).c_str());
    std::printf("%s on %zu runs: %d chain frames, %d lost (%s)\n",
                e["model"].get<std::string>().c_str(), j.runs.size(), e["samples"].get<int>(),
                e["lost"].get<int>(),
                j.lost_px > 0 ? fmt::format("> {:g} px in the image", j.lost_px).c_str()
                              : fmt::format("> {:g} mm", e["lost_mm"].get<double>()).c_str());
    const auto number = [](const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); };
    std::printf("ROC AUC %.3f (of the true 2D error of the end joint as the score: %.3f)\n",
                number(e["auc"]), number(e["true_2d_error_auc"]));
    for (const auto& [chain, c] : e["per_chain"].items())
      std::printf(
          "  %-10s %6d frames, %5d lost, AUC %s\n", chain.c_str(), c["samples"].get<int>(),
          c["lost"].get<int>(),
          c["auc"].is_null() ? "n/a" : fmt::format("{:.3f}", c["auc"].get<double>()).c_str());
    PrintOperatingPoint(fmt::format("P(lost) > {:g}", j.threshold).c_str(), e["at_threshold"]);
    PrintOperatingPoint("recorded k-of-n verdicts", e["recorded_verdicts"]);
    if (!j.roc_plot.empty()) std::printf("ROC plot: %s\n", j.roc_plot.c_str());
  });
}

}  // namespace conetrack::tools
