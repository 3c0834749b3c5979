#include "conetrack/body/kinematics.h"

#include <Eigen/Geometry>

#include "conetrack/core/error.h"
#include "conetrack/core/rotation.h"

namespace conetrack::body {

void ForwardKinematics(const BodyModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       std::vector<Eigen::Isometry3d>* world_from_part) {
  CONETRACK_CHECK(q.size() == model.NumDofs(), "pose has {} values, the model {} DOFs", q.size(),
                  model.NumDofs());
  world_from_part->resize(model.NumParts());
  for (int i = 0; i < model.NumParts(); ++i) {
    const Part& part = model.part(i);
    Eigen::Isometry3d T = part.parent >= 0 ? (*world_from_part)[part.parent]
                                           : Eigen::Isometry3d::Identity();
    T.translate(part.offset);
    for (size_t k = 0; k < part.dofs.size(); ++k) {
      const int j = part.dofs[k];
      const Dof& dof = model.dof(j);
      switch (dof.type) {
        case DofType::kRevolute:
          T.rotate(Eigen::AngleAxisd(q[j], dof.axis));
          break;
        case DofType::kPrismatic:
          T.translate(q[j] * dof.axis);
          break;
        case DofType::kRotationVector:  // the three components act once, as Exp(w)
          T.linear() = T.linear() * SO3Exp(q.segment<3>(j));
          k += 2;
          break;
      }
    }
    (*world_from_part)[i] = T;
  }
}

std::vector<Eigen::Isometry3d> ForwardKinematics(const BodyPose& pose) {
  std::vector<Eigen::Isometry3d> frames;
  ForwardKinematics(pose.model(), pose.values(), &frames);
  return frames;
}

Joints3d JointPositions(const BodyModel& model, const std::vector<Eigen::Isometry3d>& world_from_part) {
  Joints3d joints;
  for (int j = 0; j < kNumJoints; ++j) {
    const NamedJoint& nj = model.joints()[j];
    joints.col(j) = world_from_part[nj.part] * nj.in_part;
  }
  return joints;
}

Joints3d JointPositions(const BodyPose& pose) {
  return JointPositions(pose.model(), ForwardKinematics(pose));
}

TruncatedCone PartCone(const BodyModel& model, int part, const Eigen::Isometry3d& world_from_part) {
  const Part& p = model.part(part);
  TruncatedCone cone;
  cone.proximal = world_from_part.translation();
  cone.distal = world_from_part * (p.length * p.direction);
  cone.radius_proximal = p.radius_proximal;
  cone.radius_distal = p.radius_distal;
  return cone;
}

std::vector<TruncatedCone> WorldCones(const BodyModel& model,
                                      const std::vector<Eigen::Isometry3d>& world_from_part) {
  std::vector<TruncatedCone> cones(model.NumParts());
  for (int i = 0; i < model.NumParts(); ++i) cones[i] = PartCone(model, i, world_from_part[i]);
  return cones;
}

}  // namespace conetrack::body
