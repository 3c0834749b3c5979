#include "synth/synth_fixtures.h"

#include <string>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "testing/body_fixtures.h"

namespace conetrack::synth::testing {
namespace {

int PartIndex(const body::BodyModel::Spec& spec, const std::string& name) {
  for (size_t i = 0; i < spec.parts.size(); ++i) {
    if (spec.parts[i].name == name) return static_cast<int>(i);
  }
  throw InternalError("fixture: no part " + name);
}

void AddOptionalPart(body::BodyModel::Spec* spec, const std::string& name, const std::string& parent,
                     const Eigen::Vector3d& offset, const Eigen::Vector3d& direction, double length,
                     double r0, double r1) {
  body::Part p;
  p.name = name;
  p.parent = PartIndex(*spec, parent);
  p.offset = offset;
  p.direction = direction.normalized();
  p.length = length;
  p.radius_proximal = r0;
  p.radius_distal = r1;
  p.optional = true;
  spec->parts.push_back(p);
}

}  // namespace

std::shared_ptr<const body::BodyModel> FullBody() {
  body::BodyModel::Spec spec = conetrack::testing::TestBodySpec();
  spec.name = "synth_test_body";
  for (const std::string side : {"right", "left"}) {
    AddOptionalPart(&spec, side + "_hand", side + "_forearm", {0, 0, -260}, -Eigen::Vector3d::UnitZ(), 170,
                    30, 25);
    AddOptionalPart(&spec, side + "_foot", side + "_shin", {0, 0, -420}, {0, 0.94, -0.34}, 190, 40, 30);
  }
  return std::make_shared<const body::BodyModel>(body::BodyModel::Create(spec));
}

body::BodyPose StandingPose(std::shared_ptr<const body::BodyModel> model, double pelvis_z_mm) {
  body::BodyPose pose(std::move(model));
  pose.Set("global_tz", pelvis_z_mm);
  return pose;
}

camera::Camera LookingCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, int width,
                             int height) {
  return camera::Camera::FromFieldOfView(width, height, DegToRad(50.0), camera::LookAt(eye, target));
}

}  // namespace conetrack::synth::testing
