// The `conetrack` command table: each command file adds one CLI11
// subcommand whose callback builds the library's options and runs it
// (ARCHITECTURE.md, convention 12).
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "conetrack/experiment/resources.h"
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

}  // namespace conetrack::tools
