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

// The default body model: $CONETRACK_MODELS/body/sidenbladh.yaml, else the
// source tree's models/.
std::filesystem::path DefaultBodyModelPath();

}  // namespace conetrack::tools
