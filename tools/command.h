// The `conetrack` command table: each command file adds one CLI11
// subcommand whose callback builds the library's options and runs it
// (ARCHITECTURE.md, convention 12).
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>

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

// Plots an errors CSV of `conetrack evaluate` with scripts/plot_errors.py
// (evaluate.cc); throws InputError with the script's message on failure.
void PlotErrors(const std::filesystem::path& csv, const std::filesystem::path& png);

// The default body model: $CONETRACK_MODELS/body/sidenbladh.yaml, else the
// source tree's models/.
std::filesystem::path DefaultBodyModelPath();

}  // namespace conetrack::tools
