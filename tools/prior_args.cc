#include "prior_args.h"

namespace conetrack::tools {

void AddPriorOptions(CLI::App* cmd, experiment::PriorChoice* choice) {
  cmd->add_option("--prior", choice->type,
                  "Motion prior: constant-velocity (smooth motion), walking (PCA model of the "
                  "walking cycle, Sidenbladh, Black & Fleet ECCV 2000) or example (snippets of "
                  "motion capture, Sidenbladh, Black & Sigal ECCV 2002)")
      ->capture_default_str();
  cmd->add_option("--prior-model", choice->model,
                  "Trained prior of --prior walking or example (.h5, `conetrack train-prior`); "
                  "'default' = the shipped priors/walking_pca.h5 or priors/example_based.h5")
      ->capture_default_str();
}

void AddPriorConfigOption(CLI::App* cmd, std::filesystem::path* path) {
  cmd->add_option("--config", *path,
                  "The priors' noise levels: the constant_velocity, walking and example sections "
                  "of a tracking configuration (.yaml) or of a results file (.h5) as `track "
                  "--config` reads them; its other settings are not used here");
}

}  // namespace conetrack::tools
