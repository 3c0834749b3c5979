// A motion-capture skeleton and its animation, as read from an Acclaim
// ASF/AMC pair (asf_amc.h) or a BVH file (bvh.h), and their forward
// kinematics. Everything here is in the FILE's frame (the CMU files: Y up,
// right-handed) and in mm and degrees; joint_trajectories.h converts to
// conetrack's frame.
//
// One joint model covers both formats. For joint j with parent p (column
// vectors; W is a rotation relative to the rest pose, so W = I at rest):
//
//   M_j      = R(c_1) R(c_2) ... R(c_k)   the rotation channels, multiplied
//              left to right in `Joint::composition` order (below)
//   L_j      = A_j M_j A_j^T              local rotation in the parent's frame
//   W_j      = W_p L_j                    (W_p = I for the root)
//   origin_j = end_p + W_p (offset_j + T_j t_j)   (end_p = 0 for the root)
//   end_j    = origin_j + W_j bone_j      (bone_j stretched by an 'l' channel)
//
// with t_j the translation channels (mm) and T_j = I for the root, A_j for
// any other joint (Acclaim: bone translations are along the bone's axes).
//
// * BVH: A = I, bone = 0, offset = OFFSET, and the channels multiply in the
//   order listed: CHANNELS 3 Zrotation Xrotation Yrotation gives
//   M = Rz Rx Ry (the BVH definition; Meredith & Maddock, "Motion capture file
//   formats explained", Univ. Sheffield 2001, Sec. 2.2; shared/data/README.md
//   Sec. 2). So p_child = p_parent + W_parent OFFSET_child.
// * ASF: A = C, the bone's `axis` rotation; offset = 0 (a bone starts at its
//   parent's distal end) and bone = direction * length. The `dof` list is the
//   order in which the rotations are APPLIED, first listed first, so for
//   column vectors `dof rx ry rz` gives M = Rz Ry Rx, and `axis a b c XYZ`
//   gives C = Rz(c) Ry(b) Rx(a). This is the Acclaim formulation
//   L = C^-1 M C B of the Acclaim Skeleton File definition v1.10 (Acclaim
//   Entertainment, 1994; also Meredith & Maddock, Sec. 3), which is written
//   for row vectors; transposed for column vectors it is L = C M C^-1.
//   The bone's distal end is its start + W direction length.
//   The root is the joint "root": its `order` lists the AMC channels
//   (TX TY TZ RX RY RZ: rotations applied in that order), its `orientation`
//   and `axis` give A_root, its `position` the offset; the root translation
//   is in the file frame (T_root = I).
//   Checked against the shared BVH conversion of the same capture
//   (walking_4.bvh = 07_01.amc): BVH L_j = C M C^T to the printed precision
//   (tests/mocap/cross_format_test.cc).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

namespace conetrack::mocap {

enum class ChannelType {
  kXposition,  // translation, mm (ASF tx, BVH Xposition)
  kYposition,
  kZposition,
  kXrotation,  // rotation about the axis, degrees (ASF rx, BVH Xrotation)
  kYrotation,
  kZrotation,
  kLength,  // ASF 'l': stretch of the bone along its direction, mm
};

bool IsRotation(ChannelType type);
// 0, 1, 2 for x, y, z (rotation or translation); -1 for kLength.
int ChannelAxis(ChannelType type);

enum class SkeletonFormat { kAsf, kBvh };

// The order in which a joint's rotation channels multiply (see above).
enum class ChannelComposition {
  kListedOrder,    // BVH: M = R(c_1) R(c_2) R(c_3)
  kReversedOrder,  // ASF: M = R(c_3) R(c_2) R(c_1) (c_1 is applied first)
};

struct Joint {
  std::string name;  // BVH End Sites are named "<parent>_end"
  int parent = -1;   // index into Skeleton::joints, < own index; -1 for the root
  // Origin relative to the parent's distal end, in the parent's frame, mm.
  Eigen::Vector3d offset_mm = Eigen::Vector3d::Zero();
  // A: ASF bone axis rotation C (joint frame in the rest-pose file frame);
  // identity for BVH.
  Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();
  // ASF direction * length (rest-pose file frame, mm); zero for BVH.
  Eigen::Vector3d bone_mm = Eigen::Vector3d::Zero();
  // Channels in the order their values appear in a frame (the file's order).
  std::vector<ChannelType> channels;
  ChannelComposition composition = ChannelComposition::kListedOrder;
  // Index of channels[0] in a frame's value vector.
  int first_channel = 0;
  // ASF `limits` per channel, {min, max} in degrees or mm (may be +-inf);
  // empty when the file gives none.
  std::vector<Eigen::Vector2d> limits;
  bool end_site = false;  // a BVH End Site (no channels)
};

struct Skeleton {
  std::string source;  // the file it was read from, for messages
  SkeletonFormat format = SkeletonFormat::kBvh;
  // Length of one unit of the source file in mm (ASF: 25.4 / `:units length`;
  // the shared BVH files: 10, cm). Informational; values here are in mm.
  double mm_per_file_unit = 1.0;
  // ASF `:units angle rad`: the ASF's angles, and by default its AMCs', are
  // in radians (converted to degrees on reading).
  bool file_angles_in_radians = false;
  std::vector<Joint> joints;  // parents before children; joints[0] is the root
  int num_channels = 0;       // length of a frame's value vector

  int NumJoints() const { return static_cast<int>(joints.size()); }
  // Index of a joint by name, or -1.
  int Index(std::string_view name) const;
  // Joint owning frame-vector entry `channel`, and the entry's position in
  // that joint's channel list.
  int JointOfChannel(int channel) const;
  // "rx", "tz", "l" for ASF; "Xrotation", "Zposition" for BVH.
  std::string ChannelName(int channel) const;
  // Throws InternalError unless parents precede children, first_channel and
  // num_channels are consistent and limits match the channels.
  void CheckValid() const;
};

struct Animation {
  Skeleton skeleton;
  double fps = 0.0;  // frames per second, > 0
  // values.col(f): frame f's channel values, skeleton.num_channels rows:
  // positions in mm, angles in degrees.
  Eigen::MatrixXd values;
  std::string source;  // the motion file (AMC or BVH)

  int NumFrames() const { return static_cast<int>(values.cols()); }
  double DurationSeconds() const { return NumFrames() / fps; }
};

// The range of one channel over an animation's frames (`conetrack mocap-info`).
struct ChannelRange {
  std::string joint;    // the joint it belongs to
  std::string channel;  // Skeleton::ChannelName, e.g. "Zrotation"
  std::string unit;     // "deg" for a rotation, "mm" otherwise
  double min = 0.0;     // over the frames; 0 without frames
  double max = 0.0;
};
// One per channel, in channel order.
std::vector<ChannelRange> ChannelRanges(const Animation& animation);

// Joint j's rotation channels composed, M_j, and L_j = A_j M_j A_j^T (the
// rotation of joint j relative to its parent's frame).
Eigen::Matrix3d ChannelRotation(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& frame);
Eigen::Matrix3d LocalRotation(const Joint& joint, const Eigen::Ref<const Eigen::VectorXd>& frame);

struct SkeletonPose {
  // file_from_joint[j]: rotation W_j and translation origin_j (mm).
  std::vector<Eigen::Isometry3d> file_from_joint;
  // end_mm.col(j): distal end of joint j's bone, mm (= origin for BVH joints).
  Eigen::Matrix3Xd end_mm;

  Eigen::Vector3d Origin(int j) const { return file_from_joint[j].translation(); }
};

// Forward kinematics of one frame (skeleton.num_channels values: mm, degrees),
// in the file's frame, mm.
SkeletonPose ForwardKinematics(const Skeleton& skeleton,
                               const Eigen::Ref<const Eigen::VectorXd>& frame_values);

}  // namespace conetrack::mocap
