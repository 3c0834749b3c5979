#include "conetrack/body/mirror.h"

#include <fmt/format.h>

#include <string>

#include "conetrack/core/error.h"

namespace conetrack::body {
namespace {

// "left_x" <-> "right_x"; any other name is its own mirror.
std::string MirrorName(const std::string& name) {
  if (name.rfind("left_", 0) == 0) return "right_" + name.substr(5);
  if (name.rfind("right_", 0) == 0) return "left_" + name.substr(6);
  return name;
}

Eigen::Vector3d Reflect(const Eigen::Vector3d& v) { return {-v.x(), v.y(), v.z()}; }

bool Same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm() <= 1e-9 * std::max(1.0, a.norm());
}

void RequireMirrorPart(const Part& part, const Part& mirror) {
  const bool ok = Same(Reflect(part.offset), mirror.offset) &&
                  Same(Reflect(part.direction), mirror.direction) && part.length == mirror.length &&
                  part.radius_proximal == mirror.radius_proximal &&
                  part.radius_distal == mirror.radius_distal &&
                  part.dofs.size() == mirror.dofs.size();
  if (!ok) {
    throw InputError(fmt::format(
        "the body model is not left-right symmetric: part '{}' is not the reflection of '{}' "
        "(offset and direction with x negated, the same length, radii and DOF count)",
        mirror.name, part.name));
  }
}

// +1 or -1: the value of `mirror` that reproduces `dof` reflected (M = diag(-1, 1, 1)).
double MirrorSign(const Dof& dof, const Dof& mirror) {
  // A rotation's axis reflects as -M a, a translation's as M a.
  const Eigen::Vector3d image =
      dof.type == DofType::kPrismatic ? Reflect(dof.axis) : Eigen::Vector3d(-Reflect(dof.axis));
  double sign = 0.0;
  if (mirror.type == dof.type && Same(image, mirror.axis)) sign = 1.0;
  if (mirror.type == dof.type && Same(-image, mirror.axis)) sign = -1.0;
  const double lo = sign > 0 ? dof.min : -dof.max;
  const double hi = sign > 0 ? dof.max : -dof.min;
  if (sign == 0.0 || lo != mirror.min || hi != mirror.max) {
    throw InputError(fmt::format(
        "the body model is not left-right symmetric: DOF '{}' is not the mirror of '{}' "
        "(the same type, the reflected axis or its negative, limits that match)",
        mirror.name, dof.name));
  }
  return sign;
}

}  // namespace

PoseMirror::PoseMirror(const BodyModel& model)
    : source_(model.NumDofs(), -1), sign_(model.NumDofs(), 0.0) {
  for (const Part& part : model.parts()) {
    const int m = model.PartIndex(MirrorName(part.name));
    if (m < 0) {
      throw InputError(fmt::format(
          "the body model is not left-right symmetric: part '{}' has no mirror part '{}'",
          part.name, MirrorName(part.name)));
    }
    const Part& mirror = model.part(m);
    RequireMirrorPart(part, mirror);
    for (size_t k = 0; k < part.dofs.size(); ++k) {
      const int from = part.dofs[k];
      const int to = mirror.dofs[k];
      source_[to] = from;
      sign_[to] = MirrorSign(model.dof(from), model.dof(to));
    }
  }
}

Eigen::VectorXd PoseMirror::Apply(const Eigen::VectorXd& q) const {
  const int n = static_cast<int>(source_.size());
  if (q.size() != n)
    throw InputError(fmt::format("PoseMirror: pose has {} values, the model {} DOFs", q.size(), n));
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) out[i] = sign_[i] * q[source_[i]];
  return out;
}

}  // namespace conetrack::body
