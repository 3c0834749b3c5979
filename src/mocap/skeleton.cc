#include "conetrack/mocap/skeleton.h"

#include <cmath>
#include <numbers>

#include "conetrack/core/error.h"

namespace conetrack::mocap {
namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

Eigen::Matrix3d AxisRotationDegrees(int axis, double degrees) {
  return Eigen::AngleAxisd(degrees * kRadiansPerDegree, Eigen::Vector3d::Unit(axis))
      .toRotationMatrix();
}

}  // namespace

bool IsRotation(ChannelType type) {
  return type == ChannelType::kXrotation || type == ChannelType::kYrotation ||
         type == ChannelType::kZrotation;
}

int ChannelAxis(ChannelType type) {
  switch (type) {
    case ChannelType::kXposition:
    case ChannelType::kXrotation:
      return 0;
    case ChannelType::kYposition:
    case ChannelType::kYrotation:
      return 1;
    case ChannelType::kZposition:
    case ChannelType::kZrotation:
      return 2;
    case ChannelType::kLength:
      return -1;
  }
  return -1;
}

int Skeleton::Index(std::string_view name) const {
  for (int i = 0; i < NumJoints(); ++i)
    if (joints[i].name == name) return i;
  return -1;
}

int Skeleton::JointOfChannel(int channel) const {
  CONETRACK_CHECK(channel >= 0 && channel < num_channels, "channel {} of {}", channel,
                  num_channels);
  for (int j = 0; j < NumJoints(); ++j) {
    const Joint& joint = joints[j];
    if (channel >= joint.first_channel &&
        channel < joint.first_channel + static_cast<int>(joint.channels.size()))
      return j;
  }
  CONETRACK_CHECK(false, "no joint owns channel {}", channel);
  return -1;
}

std::string Skeleton::ChannelName(int channel) const {
  const Joint& joint = joints[JointOfChannel(channel)];
  const ChannelType type = joint.channels[channel - joint.first_channel];
  const int axis_index = ChannelAxis(type);
  if (axis_index < 0) return format == SkeletonFormat::kAsf ? "l" : "length";
  const char axis = static_cast<char>('x' + axis_index);
  if (format == SkeletonFormat::kAsf) return std::string(1, IsRotation(type) ? 'r' : 't') + axis;
  return std::string(1, static_cast<char>(axis - 'a' + 'A')) +
         (IsRotation(type) ? "rotation" : "position");
}

void Skeleton::CheckValid() const {
  CONETRACK_CHECK(!joints.empty(), "skeleton of {} has no joints", source);
  int next_channel = 0;
  for (int j = 0; j < NumJoints(); ++j) {
    const Joint& joint = joints[j];
    CONETRACK_CHECK((j == 0) == (joint.parent < 0), "joint '{}': only joint 0 is the root",
                    joint.name);
    CONETRACK_CHECK(joint.parent < j, "joint '{}' comes before its parent", joint.name);
    CONETRACK_CHECK(joint.first_channel == next_channel, "joint '{}': first_channel {} != {}",
                    joint.name, joint.first_channel, next_channel);
    CONETRACK_CHECK(joint.limits.empty() || joint.limits.size() == joint.channels.size(),
                    "joint '{}': {} limits for {} channels", joint.name, joint.limits.size(),
                    joint.channels.size());
    next_channel += static_cast<int>(joint.channels.size());
  }
  CONETRACK_CHECK(next_channel == num_channels, "{} channels, num_channels {}", next_channel,
                  num_channels);
}

Eigen::Matrix3d ChannelRotation(const Joint& joint,
                                const Eigen::Ref<const Eigen::VectorXd>& frame) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  const int n = static_cast<int>(joint.channels.size());
  for (int k = 0; k < n; ++k) {
    // kListedOrder: M = R(c_1) R(c_2) ...; kReversedOrder: M = ... R(c_2) R(c_1).
    const int i = joint.composition == ChannelComposition::kListedOrder ? k : n - 1 - k;
    const ChannelType type = joint.channels[i];
    if (!IsRotation(type)) continue;
    m = m * AxisRotationDegrees(ChannelAxis(type), frame[joint.first_channel + i]);
  }
  return m;
}

Eigen::Matrix3d LocalRotation(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& frame) {
  return joint.axis * ChannelRotation(joint, frame) * joint.axis.transpose();
}

SkeletonPose ForwardKinematics(const Skeleton& skeleton,
                               const Eigen::Ref<const Eigen::VectorXd>& frame_values) {
  CONETRACK_CHECK(frame_values.size() == skeleton.num_channels,
                  "frame has {} values, the skeleton of {} {} channels", frame_values.size(),
                  skeleton.source, skeleton.num_channels);
  const int n = skeleton.NumJoints();
  SkeletonPose pose;
  pose.file_from_joint.resize(n);
  pose.end_mm.resize(3, n);
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    Eigen::Vector3d translation_mm = Eigen::Vector3d::Zero();
    double stretch_mm = 0.0;
    for (size_t i = 0; i < joint.channels.size(); ++i) {
      const ChannelType type = joint.channels[i];
      const double value = frame_values[joint.first_channel + static_cast<int>(i)];
      if (type == ChannelType::kLength) {
        stretch_mm += value;
      } else if (!IsRotation(type)) {
        translation_mm[ChannelAxis(type)] += value;
      }
    }
    const bool root = joint.parent < 0;
    const Eigen::Matrix3d parent_rotation =
        root ? Eigen::Matrix3d::Identity()
             : Eigen::Matrix3d(pose.file_from_joint[joint.parent].linear());
    const Eigen::Vector3d parent_end =
        root ? Eigen::Vector3d::Zero() : Eigen::Vector3d(pose.end_mm.col(joint.parent));
    const Eigen::Vector3d translation_in_parent =
        root ? translation_mm : Eigen::Vector3d(joint.axis * translation_mm);
    const Eigen::Vector3d origin =
        parent_end + parent_rotation * (joint.offset_mm + translation_in_parent);
    const Eigen::Matrix3d rotation = parent_rotation * LocalRotation(joint, frame_values);
    Eigen::Vector3d bone = joint.bone_mm;
    if (stretch_mm != 0.0 && bone.norm() > 0) bone += bone.normalized() * stretch_mm;
    Eigen::Isometry3d& file_from_joint = pose.file_from_joint[j];
    file_from_joint.setIdentity();
    file_from_joint.linear() = rotation;
    file_from_joint.translation() = origin;
    pose.end_mm.col(j) = origin + rotation * bone;
  }
  return pose;
}

std::vector<ChannelRange> ChannelRanges(const Animation& animation) {
  const Skeleton& skeleton = animation.skeleton;
  std::vector<ChannelRange> ranges;
  for (int c = 0; c < skeleton.num_channels; ++c) {
    const Joint& joint = skeleton.joints[skeleton.JointOfChannel(c)];
    ChannelRange r;
    r.joint = joint.name;
    r.channel = skeleton.ChannelName(c);
    r.unit = IsRotation(joint.channels[c - joint.first_channel]) ? "deg" : "mm";
    if (animation.NumFrames() > 0) {
      r.min = animation.values.row(c).minCoeff();
      r.max = animation.values.row(c).maxCoeff();
    }
    ranges.push_back(r);
  }
  return ranges;
}

}  // namespace conetrack::mocap
