// A tracking run's results file against the ground truth of its sequence
// (eval/metrics.h), with the per-frame errors written as CSV and plotted.
// `conetrack evaluate` and `demo` run it.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "conetrack/eval/metrics.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/results.h"

namespace conetrack::experiment {

// The evaluation of the files' joints; InputError naming the file that
// cannot be read or does not match.
eval::Evaluation EvaluateFiles(const std::filesystem::path& results,
                               const std::filesystem::path& ground_truth,
                               const eval::MetricsOptions& options);

// The same of files already read (the paths name them in errors).
eval::Evaluation EvaluateRead(const io::Results& results, const io::GroundTruth& ground_truth,
                              const eval::MetricsOptions& options,
                              const std::filesystem::path& results_path,
                              const std::filesystem::path& ground_truth_path);

// Plots an errors CSV (eval::WriteFramesCsv) with scripts/plot_errors.py;
// InputError with the script's reason when it fails or writes no PNG.
void PlotErrors(const std::filesystem::path& csv, const std::filesystem::path& png);

struct EvaluationJob {
  std::filesystem::path results, ground_truth;
  std::filesystem::path csv;   // empty: <results dir>/<results stem>_errors.csv
  std::filesystem::path plot;  // empty: no plot
  eval::MetricsOptions metrics;
};

struct EvaluationOutput {
  eval::Evaluation evaluation;
  std::filesystem::path csv;
  // The re-initialiser's record (experiment/failure_training_job.h
  // ReinitSummary); null for a run without the failure detector.
  nlohmann::json reinit;
};

// Reads and checks both files before anything is written; a failure leaves
// no partial CSV or plot behind.
EvaluationOutput RunEvaluationJob(const EvaluationJob& job);

}  // namespace conetrack::experiment
