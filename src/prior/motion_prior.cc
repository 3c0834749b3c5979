#include "conetrack/prior/motion_prior.h"

#include <fmt/format.h>

#include "conetrack/core/error.h"
#include "conetrack/prior/constant_velocity.h"

namespace conetrack::prior {
namespace {

constexpr std::string_view kKnownTypes = "constant-velocity";
constexpr std::string_view kPlannedTypes = "walking, example";

}  // namespace

void MotionPriorOptions::Check() const {
  if (type == "walking" || type == "example") {
    throw InputError(
        fmt::format("motion prior '{}' is not yet available (available: {}; planned: {})", type,
                    kKnownTypes, kPlannedTypes));
  }
  if (type != "constant-velocity") {
    throw InputError(
        fmt::format("unknown motion prior type '{}' (known: {}; not yet available: {})", type,
                    kKnownTypes, kPlannedTypes));
  }
  if (!model_path.empty()) {
    throw InputError(fmt::format(
        "motion prior 'constant-velocity' takes no model_path (got '{}'); it is for learned priors",
        model_path));
  }
  constant_velocity.Check();
}

std::unique_ptr<MotionPrior> MotionPrior::Create(const MotionPriorOptions& options,
                                                 std::shared_ptr<const body::BodyModel> model) {
  CONETRACK_CHECK(model != nullptr, "MotionPrior::Create needs a body model");
  options.Check();
  return std::make_unique<ConstantVelocity>(std::move(model), options.constant_velocity);
}

}  // namespace conetrack::prior
