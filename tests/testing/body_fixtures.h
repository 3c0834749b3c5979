// A small hand-built body model for tests that must not depend on the YAML
// reader: torso (root, 6 DOF), head, both arms (upper + forearm) and both legs
// (thigh + shin), with the default model's geometry and DOF conventions.
#pragma once

#include <memory>

#include "conetrack/body/body_model.h"

namespace conetrack::testing {

body::BodyModel::Spec TestBodySpec();
std::shared_ptr<const body::BodyModel> TestBody();

}  // namespace conetrack::testing
