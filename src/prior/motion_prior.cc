#include "conetrack/prior/motion_prior.h"

#include <fmt/format.h>

#include "conetrack/core/error.h"
#include "conetrack/prior/constant_velocity.h"
#include "conetrack/prior/example_based.h"
#include "conetrack/prior/pca_walking.h"

namespace conetrack::prior {
namespace {

constexpr std::string_view kKnownTypes = "constant-velocity, walking, example";

}  // namespace

void CheckMotionPriorType(const std::string& type) {
  if (type != "constant-velocity" && type != "walking" && type != "example")
    throw InputError(fmt::format("unknown motion prior type '{}' (known: {})", type, kKnownTypes));
}

void MotionPriorOptions::VisitFields(OptionVisitor& v) {
  v.Text(
      "prior", "Motion prior: constant-velocity, walking (PCA cycle) or example (mocap snippets)",
      [this] { return type; },
      [this](const std::string& name) {
        CheckMotionPriorType(name);
        type = name;
      });
  TextField(v, "prior_model", &model_path,
            "Trained prior of walking or example (.h5); \"\" or default = the shipped one", true);
  v.Section("constant_velocity", "The constant-velocity prior", FieldsOf(constant_velocity),
            "constant-velocity options");
  v.Section("walking", "The PCA walking prior", FieldsOf(walking), "walking prior options");
  v.Section("example", "The example-based prior", FieldsOf(example), "example prior options");
}

void MotionPriorOptions::Check() const {
  CheckMotionPriorType(type);
  // Every section's ranges, the unused types' too: a bad value in a
  // configuration is an error wherever it is.
  CheckFieldsOf(*this);
  if (type == "constant-velocity") {
    if (!model_path.empty() || walking_model || example_model)
      throw InputError(fmt::format(
          "motion prior 'constant-velocity' takes no trained model (got '{}'); models are for the "
          "learned priors walking and example",
          model_path));
    constant_velocity.Check();
    return;
  }
  const bool walking = type == "walking";
  if (walking ? !walking_model : !example_model)
    throw InputError(fmt::format(
        "motion prior '{}' needs its trained model{} (read it with io::LoadMotionPriorModel; "
        "train one with `conetrack train-prior --type {}`)",
        type, model_path.empty() ? "" : fmt::format(" ({} was not read)", model_path), type));
  if (walking ? static_cast<bool>(example_model) : static_cast<bool>(walking_model))
    throw InputError(
        fmt::format("motion prior '{}' was given the model of the other learned prior", type));
  if (walking)
    this->walking.Check();
  else
    example.Check();
}

std::unique_ptr<MotionPrior> MotionPrior::Create(const MotionPriorOptions& options,
                                                 std::shared_ptr<const body::BodyModel> model) {
  CONETRACK_CHECK(model != nullptr, "MotionPrior::Create needs a body model");
  options.Check();
  if (options.type == "walking")
    return std::make_unique<PcaWalking>(std::move(model), options.walking_model, options.walking);
  if (options.type == "example")
    return std::make_unique<ExampleBased>(std::move(model), options.example_model, options.example);
  return std::make_unique<ConstantVelocity>(std::move(model), options.constant_velocity);
}

void MotionPrior::CheckLatent(const Eigen::VectorXd& latent) const {
  CONETRACK_CHECK(latent.size() == LatentDim(), "{} prior: latent has {} entries, expected {}",
                  Name(), latent.size(), LatentDim());
}

void MotionPrior::CheckDiffuseArguments(const Eigen::VectorXd& latent,
                                        const Eigen::VectorXd& dof_scales, int num_dofs) const {
  CheckLatent(latent);
  CONETRACK_CHECK(
      dof_scales.size() == num_dofs && (dof_scales.array() >= 0).all() && dof_scales.allFinite(),
      "{} prior: Diffuse needs {} finite scales >= 0", Name(), num_dofs);
}

}  // namespace conetrack::prior
