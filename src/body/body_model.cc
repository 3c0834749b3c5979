#include "conetrack/body/body_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"

namespace conetrack::body {
namespace {

bool IsUnit(const Eigen::Vector3d& v) { return std::abs(v.norm() - 1.0) < 1e-6; }

std::string NameList(const auto& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item.name;
  return out;
}

void CheckPart(const Part& p, int index) {
  const auto fail = [&](const std::string& what) {
    throw InputError(fmt::format("part '{}': {}", p.name, what));
  };
  if (p.name.empty()) throw InputError(fmt::format("part #{} has no name", index));
  if (p.parent >= index) fail("its parent must be listed before it");
  if (index > 0 && p.parent < 0) fail("only the first part may be the root (no parent)");
  if (index == 0 && p.parent != -1) fail("the first part must be the root (no parent)");
  if (!(p.length > 0) || !std::isfinite(p.length))
    fail(fmt::format("length must be > 0 mm (got {})", p.length));
  if (!(p.radius_proximal > 0) || !std::isfinite(p.radius_proximal))
    fail(fmt::format("radius_proximal must be > 0 mm (got {})", p.radius_proximal));
  if (!(p.radius_distal > 0) || !std::isfinite(p.radius_distal))
    fail(fmt::format("radius_distal must be > 0 mm (got {})", p.radius_distal));
  if (!IsUnit(p.direction)) fail("direction must be a unit vector");
  if (!p.offset.allFinite()) fail("offset must be finite");
}

void CheckDof(const Dof& d) {
  const auto fail = [&](const std::string& what) {
    throw InputError(fmt::format("DOF '{}': {}", d.name, what));
  };
  if (d.name.empty()) throw InputError("a DOF has no name");
  if (!IsUnit(d.axis)) fail("axis must be a unit vector");
  if (std::isnan(d.min) || std::isnan(d.max) || d.min > d.max)
    fail(fmt::format("limits must satisfy min <= max (got [{}, {}])", d.min, d.max));
}

}  // namespace

BodyModel BodyModel::Create(Spec spec) {
  BodyModel m;
  m.name_ = std::move(spec.name);
  m.parts_ = std::move(spec.parts);
  m.dofs_ = std::move(spec.dofs);
  if (m.parts_.empty()) throw InputError("the body model has no parts");
  m.CheckParts();
  m.AssignDofsToParts();
  m.FindGlobalDofs();
  m.CollectJoints(spec.joints);
  return m;
}

void BodyModel::CheckParts() const {
  std::set<std::string> names;
  for (int i = 0; i < NumParts(); ++i) {
    const Part& p = parts_[i];
    CheckPart(p, i);
    if (!names.insert(p.name).second)
      throw InputError(fmt::format("part name '{}' is used twice", p.name));
    if (p.parent >= 0 && parts_[p.parent].optional && !p.optional)
      throw InputError(fmt::format("part '{}': a child of optional part '{}' must be optional too",
                                   p.name, parts_[p.parent].name));
  }
}

void BodyModel::AssignDofsToParts() {
  std::set<std::string> dof_names;
  for (Dof& d : dofs_) {
    CheckDof(d);
    if (!dof_names.insert(d.name).second)
      throw InputError(fmt::format("DOF name '{}' is used twice", d.name));
    d.part = -1;
  }
  for (int i = 0; i < NumParts(); ++i) {
    for (int j : parts_[i].dofs) {
      CONETRACK_CHECK(j >= 0 && j < NumDofs(), "part '{}' names DOF #{} of {}", parts_[i].name, j,
                      NumDofs());
      if (dofs_[j].part != -1)
        throw InputError(fmt::format("DOF '{}' is listed on two parts", dofs_[j].name));
      dofs_[j].part = i;
    }
  }
  for (const Dof& d : dofs_)
    if (d.part < 0) throw InputError(fmt::format("DOF '{}' belongs to no part", d.name));
}

// The global rotation: three consecutive rotation-vector DOFs x, y, z on the
// root; the global translation: the root's prismatic DOFs (the only ones).
void BodyModel::FindGlobalDofs() {
  int rotation_vector_count = 0;
  for (int i = 0; i < NumDofs(); ++i) {
    if (dofs_[i].type != DofType::kRotationVector) continue;
    ++rotation_vector_count;
    if (global_rotation_dof_ >= 0) continue;
    if (!IsRootRotationVector(i))
      throw InputError(fmt::format(
          "DOF '{}': rotation_vector DOFs must be three consecutive DOFs of the root with axes "
          "x, y, z",
          dofs_[i].name));
    global_rotation_dof_ = i;
  }
  if (rotation_vector_count != 0 && rotation_vector_count != 3)
    throw InputError("a body model has exactly one global rotation (3 rotation_vector DOFs)");
  for (int j : parts_[0].dofs)
    if (dofs_[j].type == DofType::kPrismatic) global_translation_dofs_.push_back(j);
  for (const Dof& d : dofs_)
    if (d.type == DofType::kPrismatic && d.part != 0)
      throw InputError(fmt::format("DOF '{}': prismatic DOFs are allowed on the root only", d.name));
}

bool BodyModel::IsRootRotationVector(int i) const {
  const auto& root_dofs = parts_[0].dofs;
  const auto it = std::find(root_dofs.begin(), root_dofs.end(), i);
  if (it == root_dofs.end() || root_dofs.end() - it < 3 || i + 2 >= NumDofs()) return false;
  for (int k = 0; k < 3; ++k) {
    if (*(it + k) != i + k || dofs_[i + k].type != DofType::kRotationVector) return false;
    if (!dofs_[i + k].axis.isApprox(Eigen::Vector3d::Unit(k))) return false;
  }
  return true;
}

// The HumanEva joints, validated and reordered to kJointNames.
void BodyModel::CollectJoints(const std::vector<NamedJoint>& joints) {
  for (const NamedJoint& j : joints) {
    if (std::find(kJointNames.begin(), kJointNames.end(), j.name) == kJointNames.end())
      throw InputError(fmt::format("joint '{}' is not one of the 15 HumanEva joints", j.name));
    if (j.part < 0 || j.part >= NumParts())
      throw InputError(fmt::format("joint '{}' is on an unknown part", j.name));
    if (parts_[j.part].optional)
      throw InputError(fmt::format("joint '{}' is on optional part '{}'; put it on a required part",
                                   j.name, parts_[j.part].name));
  }
  for (std::string_view name : kJointNames) {
    const auto named = [&](const NamedJoint& j) { return j.name == name; };
    const auto count = std::count_if(joints.begin(), joints.end(), named);
    if (count == 0) throw InputError(fmt::format("joint '{}' is missing", name));
    if (count > 1) throw InputError(fmt::format("joint '{}' is given twice", name));
    joints_.push_back(*std::find_if(joints.begin(), joints.end(), named));
  }
}

int BodyModel::PartIndex(std::string_view name) const {
  for (int i = 0; i < NumParts(); ++i)
    if (parts_[i].name == name) return i;
  return -1;
}

int JointIndex(std::string_view name) {
  for (int j = 0; j < kNumJoints; ++j)
    if (kJointNames[j] == name) return j;
  return -1;
}

std::vector<std::string> BodyModel::DofNames() const {
  std::vector<std::string> names;
  names.reserve(dofs_.size());
  for (const Dof& dof : dofs_) names.push_back(dof.name);
  return names;
}

int BodyModel::DofIndex(std::string_view name) const {
  for (int i = 0; i < NumDofs(); ++i)
    if (dofs_[i].name == name) return i;
  return -1;
}

int BodyModel::RequireDof(std::string_view name) const {
  const int i = DofIndex(name);
  if (i < 0) throw InputError(fmt::format("unknown DOF '{}' (the model has: {})", name, NameList(dofs_)));
  return i;
}

int BodyModel::RequirePart(std::string_view name) const {
  const int i = PartIndex(name);
  if (i < 0)
    throw InputError(fmt::format("unknown part '{}' (the model has: {})", name, NameList(parts_)));
  return i;
}

Eigen::VectorXd BodyModel::LowerLimits() const {
  Eigen::VectorXd v(NumDofs());
  for (int i = 0; i < NumDofs(); ++i) v[i] = dofs_[i].min;
  return v;
}

Eigen::VectorXd BodyModel::UpperLimits() const {
  Eigen::VectorXd v(NumDofs());
  for (int i = 0; i < NumDofs(); ++i) v[i] = dofs_[i].max;
  return v;
}

BodyModel BodyModel::Scaled(double factor) const {
  if (!(factor > 0) || !std::isfinite(factor))
    throw InputError(fmt::format("body scale factor must be > 0 (got {})", factor));
  BodyModel m = *this;
  for (Part& p : m.parts_) {
    p.offset *= factor;
    p.length *= factor;
    p.radius_proximal *= factor;
    p.radius_distal *= factor;
  }
  for (Dof& d : m.dofs_) {
    if (d.type != DofType::kPrismatic) continue;
    d.min *= factor;
    d.max *= factor;
  }
  for (NamedJoint& j : m.joints_) j.in_part *= factor;
  return m;
}

BodyModel BodyModel::ScaledToHeight(double height_mm) const {
  if (!(height_mm > 0) || !std::isfinite(height_mm))
    throw InputError(fmt::format("body height must be > 0 mm (got {})", height_mm));
  return Scaled(height_mm / StandingHeight());
}

double BodyModel::StandingHeight() const {
  std::vector<Eigen::Isometry3d> frames;
  ForwardKinematics(*this, Eigen::VectorXd::Zero(NumDofs()), &frames);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const TruncatedCone& c : WorldCones(*this, frames)) {
    // A disc of radius r with unit axis u reaches r * sqrt(1 - u_z^2) above and below its centre.
    const double spread = std::sqrt(std::max(0.0, 1.0 - c.Axis().z() * c.Axis().z()));
    for (const auto& [centre, r] : {std::pair{c.proximal, c.radius_proximal}, std::pair{c.distal, c.radius_distal}}) {
      lo = std::min(lo, centre.z() - r * spread);
      hi = std::max(hi, centre.z() + r * spread);
    }
  }
  return hi - lo;
}

BodyModel BodyModel::WithoutOptionalParts() const {
  Spec spec;
  spec.name = name_;
  std::vector<int> new_part(NumParts(), -1), new_dof(NumDofs(), -1);
  for (int i = 0; i < NumParts(); ++i) {
    if (parts_[i].optional) continue;
    new_part[i] = static_cast<int>(spec.parts.size());
    Part p = parts_[i];
    p.parent = p.parent >= 0 ? new_part[p.parent] : -1;
    p.dofs.clear();
    for (int j : parts_[i].dofs) {
      new_dof[j] = static_cast<int>(spec.dofs.size());
      p.dofs.push_back(new_dof[j]);
      spec.dofs.push_back(dofs_[j]);
    }
    spec.parts.push_back(std::move(p));
  }
  for (NamedJoint j : joints_) {
    j.part = new_part[j.part];
    spec.joints.push_back(j);
  }
  return Create(std::move(spec));
}

}  // namespace conetrack::body
