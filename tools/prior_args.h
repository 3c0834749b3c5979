// The motion prior flags of `evaluate-prior` and `sample-prior`.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>

#include "conetrack/experiment/run_settings.h"

namespace conetrack::tools {

// --prior and --prior-model on `cmd`, bound to *choice.
void AddPriorOptions(CLI::App* cmd, experiment::PriorChoice* choice);

// --config, bound to *path: a configuration whose prior sections are used
// (experiment::ReadConfigSettings).
void AddPriorConfigOption(CLI::App* cmd, std::filesystem::path* path);

}  // namespace conetrack::tools
