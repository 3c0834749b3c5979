// The `conetrack` command table: each command file adds one CLI11
// subcommand whose callback builds the library's options and runs it
// (ARCHITECTURE.md, convention 12).
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "conetrack/eval/metrics.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/likelihood/training.h"

namespace conetrack::tools {

// Each adds its subcommand to `app`; the callback throws conetrack::Error on
// bad input, which main() turns into a one-line message and exit code 1.
void AddSynthCommand(CLI::App& app);
void AddEvaluateCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);
void AddTrackCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);
void AddRetargetCommand(CLI::App& app);
void AddMocapInfoCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);
void AddTrainLikelihoodCommand(CLI::App& app);
void AddEvaluateLikelihoodCommand(CLI::App& app);
void AddSearchErrorsCommand(CLI::App& app);
void AddTrainPriorCommand(CLI::App& app);
void AddEvaluatePriorCommand(CLI::App& app);
void AddSamplePriorCommand(CLI::App& app);

// The evaluation of a results file against the ground truth of its sequence
// (eval::Evaluate of their joints); InputError naming the file that cannot
// be read or does not match (evaluate.cc).
eval::Evaluation EvaluateFiles(const std::filesystem::path& results,
                               const std::filesystem::path& ground_truth,
                               const eval::MetricsOptions& options);
// Plots an errors CSV of `conetrack evaluate` with scripts/plot_errors.py
// (evaluate.cc); throws InputError with the script's message on failure.
void PlotErrors(const std::filesystem::path& csv, const std::filesystem::path& png);
// Runs scripts/SCRIPT_NAME ARGS... with Debian's python3 (which has
// matplotlib; $CONETRACK_PYTHON and $CONETRACK_SCRIPTS override) and returns
// its output; InputError naming `output` with the script's last line when it
// fails (evaluate.cc).
std::string RunPlotScript(const std::string& script_name,
                          const std::vector<std::filesystem::path>& args,
                          const std::filesystem::path& output);

// Shared by train-likelihood and evaluate-likelihood (train_likelihood.cc).
// One labelled image: its 1-based number in the CSV, its file, its visible
// joints.
struct LabelledImageFile {
  int number = 0;
  std::filesystem::path path;
  likelihood::JointPositions2d joints;
};
struct LabelledRange {
  std::filesystem::path images_dir;
  std::vector<LabelledImageFile> images;
};
// Images first .. first + count - 1 (1-based, CSV order) of `labels`, found in
// `images` (empty: the CSV's directory). InputError for first < 1, count < 1,
// a range beyond the file, a missing directory, or what ReadJointLabels finds.
LabelledRange ReadLabelledRange(const std::filesystem::path& labels,
                                const std::filesystem::path& images, int first, int count);
// The image's grey features at the edge and ridge scales (whole image).
image::FrameFeatures ImageFeatures(const LabelledImageFile& file,
                                   const std::vector<double>& edge_sigmas,
                                   const std::vector<double>& ridge_sigmas);
// Runs scripts/plot_likelihood.py MODEL DIR; returns the PNGs it wrote.
std::vector<std::string> PlotLikelihoodModel(const std::filesystem::path& model,
                                             const std::filesystem::path& dir);
// The subcommand's name and the options it was given, for manifests.
std::string CommandLine(const CLI::App& cmd);

// The default body model: $CONETRACK_MODELS/body/sidenbladh.yaml, else the
// source tree's models/.
std::filesystem::path DefaultBodyModelPath();

}  // namespace conetrack::tools
