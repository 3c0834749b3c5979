// The likelihood of `track`, `demo` and `bench` from their command lines:
// cue names, per-cue weights and the learned model file.
#pragma once

#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "conetrack/likelihood/likelihood.h"

namespace conetrack::tools {

// The shipped learned model: $CONETRACK_MODELS/likelihood/default.h5, else
// the source tree's models/.
std::filesystem::path DefaultLikelihoodModelPath();
// A model option's file: DefaultLikelihoodModelPath() for "default", else
// `model` itself.
std::filesystem::path LikelihoodModelPath(const std::string& model);

struct LikelihoodArgs {
  std::string cues = "edge,ridge,flow";  // comma-separated; "none" = prior only
  // One weight for every cue, or one per cue in the order of `cues`
  // (comma-separated), each >= 0.
  std::string weights = "1";
  // A model file, "default" (DefaultLikelihoodModelPath()) or "placeholder"
  // (no learned model: the edge cue's parametric placeholder; ridge and flow
  // then cannot be used).
  std::string model = "default";
};

// --cues, --cue-weights, --likelihood-model on `cmd`, bound to *args.
void AddLikelihoodOptions(CLI::App* cmd, LikelihoodArgs* args);

// InputError naming the option on bad input (an unknown cue, a weight count
// that matches neither 1 nor the cues, a missing or bad model file, a cue the
// model cannot serve).
likelihood::LikelihoodOptions MakeLikelihoodOptions(const LikelihoodArgs& args);

// The checks of MakeLikelihoodOptions that need no model file and hold
// whatever the other setting is: the cue names (LikelihoodOptions::CheckCues)
// and each weight's form and range (not their count, which depends on both).
void CheckCueList(const LikelihoodArgs& args);

}  // namespace conetrack::tools
