// BodyModel: a kinematic tree of truncated cones with named degrees of freedom.
//
// Frames. The world is right-handed with +z up (mm). Every part has a frame
// whose origin is its proximal joint. At the zero pose every part frame has
// the root's orientation, and for the default model (models/body/
// sidenbladh.yaml) the person stands upright facing +y with +x to their
// right. A part's cone runs from its origin along `direction` for `length`.
//
// Forward kinematics (Kinematics, kinematics.h):
//   world_from_part = world_from_parent * Translation(offset) * M_1 * ... * M_k
// where M_i is the transform of the part's i-th DOF in listed order: a
// rotation about `axis` (revolute, radians), a translation along `axis`
// (prismatic, mm), or, for the three components of a rotation vector
// (type rotation_vector, the root's global rotation), SO3Exp(w) once for the
// three. The global rotation lives on SO(3) (ARCHITECTURE.md, convention 7):
// BodyPose::Plus/Minus perturb it through Exp/Log, never additively.
#pragma once

#include <Eigen/Core>

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace conetrack::body {

enum class DofType { kRevolute, kPrismatic, kRotationVector };

struct Dof {
  std::string name;
  DofType type = DofType::kRevolute;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, in the part's frame
  double min = -std::numeric_limits<double>::infinity();  // radians or mm
  double max = std::numeric_limits<double>::infinity();
  int part = -1;  // index of the part this DOF moves (set by BodyModel::Create)
};

struct Part {
  std::string name;
  int parent = -1;                                        // -1 for the root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();       // joint in the parent's frame (mm)
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  // unit cone axis in the part frame
  double length = 0.0;                                    // mm, > 0
  double radius_proximal = 0.0;                           // mm, > 0
  double radius_distal = 0.0;                             // mm, > 0
  bool optional = false;                                  // hands and feet
  std::vector<int> dofs;                                  // model DOF indices, applied in order
};

// A named point on a part: the proximal end, the distal end or an offset.
struct NamedJoint {
  std::string name;
  int part = -1;
  Eigen::Vector3d in_part = Eigen::Vector3d::Zero();  // mm, in the part's frame
};

// The 15 joints of the HumanEva set, in this order everywhere conetrack
// writes joints (ground truth, results, errors), so that errors compare with
// the literature (Sigal, Balan & Black, IJCV 2010).
inline constexpr int kNumJoints = 15;
inline constexpr std::array<std::string_view, kNumJoints> kJointNames = {
    "pelvis",     "thorax",      "head",           "left_shoulder", "left_elbow",
    "left_wrist", "right_shoulder", "right_elbow", "right_wrist",   "left_hip",
    "left_knee",  "left_ankle",  "right_hip",      "right_knee",    "right_ankle"};

// Index of `name` in kJointNames, or -1.
int JointIndex(std::string_view name);

class BodyModel {
 public:
  // What a body-model file describes. Part parents and DOF part indices may be
  // given by the order of `parts`: a part's parent must come before it.
  struct Spec {
    std::string name;
    std::vector<Part> parts;  // parts[i].dofs index into `dofs`
    std::vector<Dof> dofs;
    std::vector<NamedJoint> joints;  // must name each of kJointNames exactly once
  };

  // Validates the spec (positive sizes, unit axes, limits min <= max, parents
  // before children, each DOF on exactly one part, the rotation vector's three
  // components x, y, z consecutive on the root, every HumanEva joint present)
  // and builds the model. Throws InputError naming the part or DOF at fault.
  static BodyModel Create(Spec spec);

  const std::string& name() const { return name_; }
  int NumParts() const { return static_cast<int>(parts_.size()); }
  int NumDofs() const { return static_cast<int>(dofs_.size()); }
  const Part& part(int i) const { return parts_[i]; }
  const Dof& dof(int i) const { return dofs_[i]; }
  const std::vector<Part>& parts() const { return parts_; }
  const std::vector<Dof>& dofs() const { return dofs_; }
  // The DOFs' names, in order (the layout a pose, a trained prior or a
  // results file is checked against).
  std::vector<std::string> DofNames() const;
  // The 15 HumanEva joints, in kJointNames order.
  const std::vector<NamedJoint>& joints() const { return joints_; }

  // Index by name, or -1.
  int PartIndex(std::string_view name) const;
  int DofIndex(std::string_view name) const;
  // Index by name; throws InputError("unknown DOF 'x' (the model has: ...)").
  int RequireDof(std::string_view name) const;
  int RequirePart(std::string_view name) const;

  // First of the three consecutive rotation-vector DOFs (the global
  // rotation), or -1 when the model has none.
  int global_rotation_dof() const { return global_rotation_dof_; }
  // Indices of the root's prismatic DOFs (global translation), in order.
  const std::vector<int>& global_translation_dofs() const { return global_translation_dofs_; }

  // Joint limits as vectors (radians or mm; +-inf where unbounded).
  Eigen::VectorXd LowerLimits() const;
  Eigen::VectorXd UpperLimits() const;

  // The same model with every length, offset, radius, joint point and
  // prismatic limit multiplied by `factor` (> 0): a subject of another size.
  BodyModel Scaled(double factor) const;
  // Scaled so that StandingHeight() equals `height_mm`.
  BodyModel ScaledToHeight(double height_mm) const;
  // Extent along world z of the solid at the zero pose (mm): the top of the
  // highest cone to the bottom of the lowest, radii included.
  double StandingHeight() const;

  // The model without its optional parts (hands, feet); DOFs on them go too.
  BodyModel WithoutOptionalParts() const;

 private:
  BodyModel() = default;
  // Steps of Create, in order; each throws InputError on what it checks.
  void CheckParts() const;
  void AssignDofsToParts();
  void FindGlobalDofs();
  bool IsRootRotationVector(int dof) const;
  void CollectJoints(const std::vector<NamedJoint>& joints);

  std::string name_;
  std::vector<Part> parts_;
  std::vector<Dof> dofs_;
  std::vector<NamedJoint> joints_;
  int global_rotation_dof_ = -1;
  std::vector<int> global_translation_dofs_;
};

}  // namespace conetrack::body
