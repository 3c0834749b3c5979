#include "likelihood_args.h"

#include <fmt/format.h>

#include <cstdlib>

#include "conetrack/core/error.h"
#include "conetrack/io/likelihood_model_io.h"

namespace conetrack::tools {

std::filesystem::path DefaultLikelihoodModelPath() {
  const char* env = std::getenv("CONETRACK_MODELS");
  const std::filesystem::path dir = env && *env ? env : CONETRACK_MODELS_DIR;
  return dir / "likelihood" / "default.h5";
}

std::filesystem::path LikelihoodModelPath(const std::string& model) {
  return model == "default" ? DefaultLikelihoodModelPath() : std::filesystem::path(model);
}

void LoadLikelihoodModel(likelihood::LikelihoodOptions* options) {
  options->model.reset();
  if (options->model_path != "placeholder" && !options->cues.empty()) {
    const std::filesystem::path path = LikelihoodModelPath(options->model_path);
    if (!std::filesystem::exists(path))
      throw InputError(fmt::format("--likelihood-model: {} does not exist{}", path.string(),
                                   options->model_path == "default"
                                       ? " (train it with models/likelihood/recipe.sh, or use "
                                         "--likelihood-model placeholder)"
                                       : ""));
    options->model =
        std::make_shared<const likelihood::LikelihoodModel>(io::ReadLikelihoodModel(path));
  }
  options->Check();
}

}  // namespace conetrack::tools
