#include "testing/body_fixtures.h"

#include <string>

namespace conetrack::testing {
namespace {

using body::Dof;
using body::DofType;
using body::Part;

struct Builder {
  body::BodyModel::Spec spec;

  int AddDof(Part& part, const std::string& name, DofType type, Eigen::Vector3d axis,
             double min = -1e300, double max = 1e300) {
    Dof d;
    d.name = name;
    d.type = type;
    d.axis = axis;
    if (type == DofType::kRevolute) {
      d.min = min;
      d.max = max;
    }
    part.dofs.push_back(static_cast<int>(spec.dofs.size()));
    spec.dofs.push_back(d);
    return part.dofs.back();
  }
  Part& AddPart(const std::string& name, int parent, Eigen::Vector3d offset,
                Eigen::Vector3d direction, double length, double r0, double r1) {
    Part p;
    p.name = name;
    p.parent = parent;
    p.offset = offset;
    p.direction = direction;
    p.length = length;
    p.radius_proximal = r0;
    p.radius_distal = r1;
    spec.parts.push_back(p);
    return spec.parts.back();
  }
  void Joint(const std::string& name, int part, bool distal) {
    const Part& p = spec.parts[part];
    spec.joints.push_back({name, part, distal ? Eigen::Vector3d(p.length * p.direction)
                                              : Eigen::Vector3d::Zero()});
  }
};

}  // namespace

body::BodyModel::Spec TestBodySpec() {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  Builder b;
  b.spec.name = "test_body";
  {
    Part& torso = b.AddPart("torso", -1, {0, 0, 0}, Z, 520, 130, 145);
    b.AddDof(torso, "global_tx", DofType::kPrismatic, X);
    b.AddDof(torso, "global_ty", DofType::kPrismatic, Y);
    b.AddDof(torso, "global_tz", DofType::kPrismatic, Z);
    b.AddDof(torso, "global_rx", DofType::kRotationVector, X);
    b.AddDof(torso, "global_ry", DofType::kRotationVector, Y);
    b.AddDof(torso, "global_rz", DofType::kRotationVector, Z);
  }
  {
    Part& head = b.AddPart("head", 0, {0, 0, 520}, Z, 260, 75, 95);
    b.AddDof(head, "neck_flexion", DofType::kRevolute, -X, -0.7, 0.9);
    b.AddDof(head, "neck_lateral", DofType::kRevolute, Y, -0.7, 0.7);
    b.AddDof(head, "neck_twist", DofType::kRevolute, Z, -1.4, 1.4);
  }
  for (const auto& [side, sign] : {std::pair{std::string("right"), 1.0}, std::pair{std::string("left"), -1.0}}) {
    const int upper = static_cast<int>(b.spec.parts.size());
    Part& ua = b.AddPart(side + "_upper_arm", 0, {sign * 185, 0, 480}, -Z, 290, 50, 40);
    b.AddDof(ua, side + "_shoulder_flexion", DofType::kRevolute, X, -1.05, 3.15);
    b.AddDof(ua, side + "_shoulder_abduction", DofType::kRevolute, -sign * Y, -0.5, 3.15);
    b.AddDof(ua, side + "_shoulder_twist", DofType::kRevolute, sign * Z, -1.6, 1.6);
    Part& fa = b.AddPart(side + "_forearm", upper, {0, 0, -290}, -Z, 260, 40, 30);
    b.AddDof(fa, side + "_elbow", DofType::kRevolute, X, 0.0, 2.7);
    const int thigh = static_cast<int>(b.spec.parts.size());
    Part& th = b.AddPart(side + "_thigh", 0, {sign * 95, 0, 0}, -Z, 430, 85, 55);
    b.AddDof(th, side + "_hip_flexion", DofType::kRevolute, X, -0.55, 2.1);
    b.AddDof(th, side + "_hip_abduction", DofType::kRevolute, -sign * Y, -0.5, 0.95);
    b.AddDof(th, side + "_hip_twist", DofType::kRevolute, sign * Z, -0.85, 0.85);
    Part& sh = b.AddPart(side + "_shin", thigh, {0, 0, -430}, -Z, 420, 55, 40);
    b.AddDof(sh, side + "_knee", DofType::kRevolute, -X, 0.0, 2.6);
    b.Joint(side + "_shoulder", upper, false);
    b.Joint(side + "_elbow", upper + 1, false);
    b.Joint(side + "_wrist", upper + 1, true);
    b.Joint(side + "_hip", thigh, false);
    b.Joint(side + "_knee", thigh + 1, false);
    b.Joint(side + "_ankle", thigh + 1, true);
  }
  for (body::Dof& d : b.spec.dofs) {
    if (d.type != DofType::kRevolute) {
      d.min = -std::numeric_limits<double>::infinity();
      d.max = std::numeric_limits<double>::infinity();
    }
  }
  b.Joint("pelvis", 0, false);
  b.Joint("thorax", 0, true);
  b.Joint("head", 1, true);
  return b.spec;
}

std::shared_ptr<const body::BodyModel> TestBody() {
  return std::make_shared<const body::BodyModel>(body::BodyModel::Create(TestBodySpec()));
}

}  // namespace conetrack::testing
