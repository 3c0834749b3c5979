#include "likelihood_args.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "conetrack/core/error.h"
#include "conetrack/io/likelihood_model_io.h"

namespace conetrack::tools {

namespace {

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) out.push_back(item);
  return out;
}

double ParseWeight(const std::string& text) {
  std::size_t used = 0;
  double w = 0;
  try {
    w = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty())
    throw InputError(fmt::format("--cue-weights: '{}' is not a number", text));
  return w;
}

std::vector<std::string> CueNamesOf(const LikelihoodArgs& args) {
  return args.cues == "none" ? std::vector<std::string>{} : SplitCommas(args.cues);
}

// The cues and weights of `args`, without the model; the weights' count and
// form checked, not the names.
likelihood::LikelihoodOptions CueList(const LikelihoodArgs& args) {
  likelihood::LikelihoodOptions options;
  options.cues.clear();
  const std::vector<std::string> names = CueNamesOf(args);
  const std::vector<std::string> weights = SplitCommas(args.weights);
  if (weights.size() != 1 && weights.size() != names.size())
    throw InputError(fmt::format("--cue-weights: {} weights for {} cues (give one for all, or one "
                                 "per cue)",
                                 weights.size(), names.size()));
  for (std::size_t i = 0; i < names.size(); ++i)
    options.cues.push_back({names[i], ParseWeight(weights.size() == 1 ? weights[0] : weights[i])});
  return options;
}

}  // namespace

std::filesystem::path DefaultLikelihoodModelPath() {
  const char* env = std::getenv("CONETRACK_MODELS");
  const std::filesystem::path dir = env && *env ? env : CONETRACK_MODELS_DIR;
  return dir / "likelihood" / "default.h5";
}

std::filesystem::path LikelihoodModelPath(const std::string& model) {
  return model == "default" ? DefaultLikelihoodModelPath() : std::filesystem::path(model);
}

void AddLikelihoodOptions(CLI::App* cmd, LikelihoodArgs* args) {
  cmd->add_option("--cues", args->cues,
                  "Likelihood cues, comma-separated, from edge, ridge, flow (Sidenbladh & Black, "
                  "IJCV 2003), or none (the prior alone)")
      ->capture_default_str();
  cmd->add_option("--cue-weights", args->weights,
                  "Weight (temperature) of the cues, >= 0: one for all, or one per cue in the "
                  "order of --cues, e.g. 1,0.5,0.5")
      ->capture_default_str();
  cmd->add_option("--likelihood-model", args->model,
                  "Learned likelihood model (.h5, `conetrack train-likelihood`), 'default' (the "
                  "shipped models/likelihood/default.h5) or 'placeholder' (the edge cue's "
                  "parametric model, no ridge or flow)")
      ->capture_default_str();
}

void CheckCueList(const LikelihoodArgs& args) {
  likelihood::LikelihoodOptions options;
  options.cues.clear();
  for (const std::string& name : CueNamesOf(args)) options.cues.push_back({name, 1.0});
  options.CheckCues();
  for (const std::string& text : SplitCommas(args.weights)) {
    const double weight = ParseWeight(text);
    if (!(std::isfinite(weight) && weight >= 0))
      throw InputError(fmt::format("--cue-weights: a weight must be finite and >= 0 (got {})", text));
  }
}

likelihood::LikelihoodOptions MakeLikelihoodOptions(const LikelihoodArgs& args) {
  likelihood::LikelihoodOptions options = CueList(args);
  if (args.model != "placeholder" && !options.cues.empty()) {
    const std::filesystem::path path = LikelihoodModelPath(args.model);
    if (!std::filesystem::exists(path))
      throw InputError(fmt::format("--likelihood-model: {} does not exist{}", path.string(),
                                   args.model == "default"
                                       ? " (train it with models/likelihood/recipe.sh, or use "
                                         "--likelihood-model placeholder)"
                                       : ""));
    options.model = std::make_shared<const likelihood::LikelihoodModel>(
        io::ReadLikelihoodModel(path));
  }
  options.Check();
  return options;
}

}  // namespace conetrack::tools
