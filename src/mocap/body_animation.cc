#include "conetrack/mocap/body_animation.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/mocap/joint_trajectories.h"

namespace conetrack::mocap {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// x shifted by a multiple of 2 pi to lie within pi of `near`.
double Unwrap(double x, double near) {
  return x - 2.0 * std::numbers::pi * std::round((x - near) / (2.0 * std::numbers::pi));
}

Skeleton BodySkeleton(const body::BodyModel& model, const Eigen::Matrix3d& file_from_conetrack) {
  Skeleton skeleton;
  skeleton.source = model.name();
  skeleton.format = SkeletonFormat::kBvh;
  skeleton.mm_per_file_unit = 10.0;
  std::vector<bool> has_child(model.NumParts(), false);
  for (const body::Part& part : model.parts())
    if (part.parent >= 0) has_child[part.parent] = true;
  // Joint index of each part (parts come before the End Sites of later parts).
  std::vector<int> joint_of_part(model.NumParts(), -1);
  int channel = 0;
  auto add_part = [&](int i) {
    const body::Part& part = model.part(i);
    Joint joint;
    joint.name = part.name;
    joint.parent = part.parent < 0 ? -1 : joint_of_part[part.parent];
    joint.offset_mm = part.parent < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(file_from_conetrack * part.offset);
    if (part.parent < 0) {
      joint.channels = {ChannelType::kXposition, ChannelType::kYposition, ChannelType::kZposition};
    }
    for (ChannelType c : {ChannelType::kZrotation, ChannelType::kXrotation, ChannelType::kYrotation})
      joint.channels.push_back(c);
    joint.first_channel = channel;
    channel += static_cast<int>(joint.channels.size());
    joint_of_part[i] = skeleton.NumJoints();
    skeleton.joints.push_back(joint);
    if (!has_child[i]) {
      Joint end;
      end.name = part.name + "_end";
      end.parent = joint_of_part[i];
      end.offset_mm = file_from_conetrack * (part.direction * part.length);
      end.end_site = true;
      end.first_channel = channel;
      skeleton.joints.push_back(end);
    }
  };
  for (int i = 0; i < model.NumParts(); ++i) add_part(i);
  skeleton.num_channels = channel;
  skeleton.CheckValid();
  return skeleton;
}

}  // namespace

Eigen::Vector3d EulerZxyNear(const Eigen::Matrix3d& m, const Eigen::Vector3d& near) {
  // M = Rz(a) Rx(b) Ry(c): m(2,1) = sin b, m(0,1) = -sin a cos b,
  // m(1,1) = cos a cos b, m(2,0) = -cos b sin c, m(2,2) = cos b cos c.
  const double b = std::asin(std::clamp(m(2, 1), -1.0, 1.0));
  const double a = std::atan2(-m(0, 1), m(1, 1));
  const double c = std::atan2(-m(2, 0), m(2, 2));
  const Eigen::Vector3d first(Unwrap(a, near[0]), Unwrap(b, near[1]), Unwrap(c, near[2]));
  const Eigen::Vector3d second(Unwrap(a + std::numbers::pi, near[0]),
                               Unwrap(std::numbers::pi - b, near[1]),
                               Unwrap(c + std::numbers::pi, near[2]));
  return (first - near).squaredNorm() <= (second - near).squaredNorm() ? first : second;
}

Animation BodyAnimation(const body::BodyModel& model, const std::vector<Eigen::VectorXd>& poses,
                        double fps) {
  if (!(fps > 0.0 && std::isfinite(fps))) throw InputError(fmt::format("fps must be > 0 (got {})", fps));
  const Eigen::Matrix3d file_from_conetrack = ConetrackFromMocap().transpose();
  Animation animation;
  animation.skeleton = BodySkeleton(model, file_from_conetrack);
  animation.fps = fps;
  animation.source = model.name();
  animation.values.setZero(animation.skeleton.num_channels, static_cast<Eigen::Index>(poses.size()));
  std::vector<int> joint_of_part(model.NumParts());
  for (int i = 0; i < model.NumParts(); ++i)
    joint_of_part[i] = animation.skeleton.Index(model.part(i).name);
  std::vector<Eigen::Isometry3d> world_from_part;
  std::vector<Eigen::Vector3d> previous(model.NumParts(), Eigen::Vector3d::Zero());
  for (size_t f = 0; f < poses.size(); ++f) {
    if (poses[f].size() != model.NumDofs()) {
      throw InputError(fmt::format("frame {}: pose has {} values, the model '{}' has {} DOFs", f,
                                   poses[f].size(), model.name(), model.NumDofs()));
    }
    body::ForwardKinematics(model, poses[f], &world_from_part);
    auto column = animation.values.col(static_cast<Eigen::Index>(f));
    for (int i = 0; i < model.NumParts(); ++i) {
      const body::Part& part = model.part(i);
      const Joint& j = animation.skeleton.joints[joint_of_part[i]];
      const Eigen::Matrix3d local = part.parent < 0 ? world_from_part[i].linear()
                                                    : Eigen::Matrix3d(world_from_part[part.parent].linear().transpose() *
                                                                      world_from_part[i].linear());
      const Eigen::Vector3d angles =
          EulerZxyNear(file_from_conetrack * local * file_from_conetrack.transpose(), previous[i]);
      previous[i] = angles;
      int c = j.first_channel;
      if (part.parent < 0) {
        column.segment<3>(c) = file_from_conetrack * world_from_part[i].translation();
        c += 3;
      }
      column.segment<3>(c) = angles * kDegPerRad;
    }
  }
  return animation;
}

}  // namespace conetrack::mocap
