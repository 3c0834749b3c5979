// Where a job finds the files conetrack ships (body models, trained
// likelihood models and priors) and its plotting scripts. Each directory
// has an environment override, so an installed binary or a test can point
// elsewhere: $CONETRACK_MODELS, $CONETRACK_PRIORS, $CONETRACK_SCRIPTS
// (and $CONETRACK_PYTHON for the interpreter); the default is the source
// tree the library was built from.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace conetrack::experiment {

// models/body/sidenbladh.yaml.
std::filesystem::path DefaultBodyModelPath();
// models/likelihood/default.h5.
std::filesystem::path DefaultLikelihoodModelPath();
// A model option's file: DefaultLikelihoodModelPath() for "default", else
// `model` itself.
std::filesystem::path LikelihoodModelPath(const std::string& model);
// priors/walking_pca.h5 for "walking", priors/example_based.h5 for
// "example", empty for other types.
// The failure detector's model file (experiment/failure_training_job.h):
// models/failure/default.h5 for "default", else `model` as a path.
std::filesystem::path FailureModelPath(const std::string& model);
std::filesystem::path DefaultPriorModelPath(const std::string& type);

// Runs scripts/SCRIPT_NAME ARGS... with Debian's python3 (which has
// matplotlib) and returns its output; InputError naming `output` with the
// script's last line when it fails.
std::string RunPlotScript(const std::string& script_name,
                          const std::vector<std::filesystem::path>& args,
                          const std::filesystem::path& output);

}  // namespace conetrack::experiment
