// The likelihood model file of `track`, `demo`, `bench` and the likelihood
// commands: LikelihoodOptions::model_path resolved and read.
#pragma once

#include <filesystem>
#include <string>

#include "conetrack/likelihood/likelihood.h"

namespace conetrack::tools {

// The shipped learned model: $CONETRACK_MODELS/likelihood/default.h5, else
// the source tree's models/.
std::filesystem::path DefaultLikelihoodModelPath();

// A model option's file: DefaultLikelihoodModelPath() for "default", else
// `model` itself.
std::filesystem::path LikelihoodModelPath(const std::string& model);

// Reads options->model from options->model_path (a file, "default" or
// "placeholder" = none) when a cue is listed, then options->Check().
// InputError "--likelihood-model: ..." for a missing or bad file or a cue
// the model cannot serve.
void LoadLikelihoodModel(likelihood::LikelihoodOptions* options);

}  // namespace conetrack::tools
