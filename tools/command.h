// The `conetrack` command table: each command file adds one CLI11
// subcommand whose callback builds the library's options and runs it
// (ARCHITECTURE.md, convention 12).
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "conetrack/experiment/resources.h"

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
void AddTrainFailureCommand(CLI::App& app);
void AddEvaluateFailureCommand(CLI::App& app);

// The subcommand's name and the options it was given, for manifests.
std::string CommandLine(const CLI::App& cmd);

}  // namespace conetrack::tools
