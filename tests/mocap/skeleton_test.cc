// Forward kinematics of small hand-built skeletons, against positions
// worked out on paper.
#include "conetrack/mocap/skeleton.h"

#include <gtest/gtest.h>

#include <cmath>

namespace conetrack::mocap {
namespace {

// root (translates, rotates ZXY as listed) -> a (BVH offset 100 mm along x,
// rotates about z) -> a_end (End Site 50 mm along x).
Skeleton BvhChain() {
  Skeleton s;
  s.format = SkeletonFormat::kBvh;
  Joint root;
  root.name = "root";
  root.channels = {ChannelType::kXposition, ChannelType::kYposition, ChannelType::kZposition,
                   ChannelType::kZrotation, ChannelType::kXrotation, ChannelType::kYrotation};
  Joint a;
  a.name = "a";
  a.parent = 0;
  a.offset_mm = {100, 0, 0};
  a.channels = {ChannelType::kZrotation};
  a.first_channel = 6;
  Joint end;
  end.name = "a_end";
  end.parent = 1;
  end.offset_mm = {50, 0, 0};
  end.first_channel = 7;
  end.end_site = true;
  s.joints = {root, a, end};
  s.num_channels = 7;
  s.CheckValid();
  return s;
}

TEST(ForwardKinematics, BvhChainByHand) {
  const Skeleton s = BvhChain();
  Eigen::VectorXd v(7);
  // Root at (10, 20, 30) mm, turned +90 deg about z; joint a a further +90.
  v << 10, 20, 30, 90, 0, 0, 90;
  const SkeletonPose pose = ForwardKinematics(s, v);
  // Rz(90) takes x to y: a sits 100 mm along +y from the root.
  EXPECT_TRUE(pose.Origin(0).isApprox(Eigen::Vector3d(10, 20, 30), 1e-12));
  EXPECT_LT((pose.Origin(1) - Eigen::Vector3d(10, 120, 30)).norm(), 1e-9);
  // Rz(180) takes x to -x: the end is 50 mm along -x from a.
  EXPECT_LT((pose.Origin(2) - Eigen::Vector3d(-40, 120, 30)).norm(), 1e-9);
  EXPECT_LT((pose.end_mm.col(2) - pose.Origin(2)).norm(), 1e-12);
}

TEST(ForwardKinematics, BvhChannelsMultiplyInListedOrder) {
  // Rz(90) Rx(90) maps the offset (0, 0, 100) first to (0, -100, 0), then to
  // (100, 0, 0); the reverse order Rx(90) Rz(90) would give (0, -100, 0).
  Skeleton s = BvhChain();
  s.joints[1].offset_mm.setZero();
  s.joints[2].offset_mm = {0, 0, 100};
  s.joints[1].channels = {ChannelType::kZrotation};
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[3] = 90;  // root Z
  v[4] = 90;  // root X
  const SkeletonPose pose = ForwardKinematics(s, v);
  EXPECT_LT((pose.Origin(2) - Eigen::Vector3d(100, 0, 0)).norm(), 1e-9) << pose.Origin(2);
}

TEST(ForwardKinematics, AsfBoneIsConjugatedByItsAxis) {
  // Bone a: 10 mm along +y, axis C = Rz(90), so its local x axis is the
  // file's y and L = C Rx(90) C^T = Ry(90). Bone a lies along y and stays;
  // its child b (10 mm along +x) turns with it: Ry(90) takes x to -z.
  Skeleton s;
  s.format = SkeletonFormat::kAsf;
  Joint root;
  root.name = "root";
  root.composition = ChannelComposition::kReversedOrder;
  Joint a;
  a.name = "a";
  a.parent = 0;
  a.axis = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  a.bone_mm = {0, 10, 0};
  a.channels = {ChannelType::kXrotation};
  a.composition = ChannelComposition::kReversedOrder;
  Joint b;
  b.name = "b";
  b.parent = 1;
  b.bone_mm = {10, 0, 0};
  b.first_channel = 1;
  s.joints = {root, a, b};
  s.num_channels = 1;
  s.CheckValid();
  Eigen::VectorXd v(1);
  v << 90;
  const SkeletonPose pose = ForwardKinematics(s, v);
  EXPECT_LT((pose.end_mm.col(1) - Eigen::Vector3d(0, 10, 0)).norm(), 1e-9);
  EXPECT_LT((pose.Origin(2) - Eigen::Vector3d(0, 10, 0)).norm(), 1e-9);
  EXPECT_LT((pose.end_mm.col(2) - Eigen::Vector3d(0, 10, -10)).norm(), 1e-9) << pose.end_mm;
}

TEST(ForwardKinematics, AsfDofsAreAppliedInListedOrder) {
  // dof rx rz: rx is applied first, so M = Rz Rx. For rx = rz = 90 the bone
  // vector (0, 0, 10) goes to (0, -10, 0) under Rx, then to (10, 0, 0) under
  // Rz. The listed (BVH) order Rx Rz gives Rx (0, 0, 10) = (0, -10, 0).
  Skeleton s;
  s.format = SkeletonFormat::kAsf;
  Joint root;
  root.name = "root";
  Joint a;
  a.name = "a";
  a.parent = 0;
  a.bone_mm = {0, 0, 10};
  a.channels = {ChannelType::kXrotation, ChannelType::kZrotation};
  a.composition = ChannelComposition::kReversedOrder;
  s.joints = {root, a};
  s.num_channels = 2;
  Eigen::VectorXd v(2);
  v << 90, 90;
  EXPECT_LT((ForwardKinematics(s, v).end_mm.col(1) - Eigen::Vector3d(10, 0, 0)).norm(), 1e-9);
  s.joints[1].composition = ChannelComposition::kListedOrder;
  EXPECT_LT((ForwardKinematics(s, v).end_mm.col(1) - Eigen::Vector3d(0, -10, 0)).norm(), 1e-9);
}

TEST(ForwardKinematics, AsfTranslationAndLengthDofs) {
  // Bone a: 10 mm along +x, axis Rz(90) (its tx is the file's +y), dof tx l.
  Skeleton s;
  s.format = SkeletonFormat::kAsf;
  Joint root;
  root.name = "root";
  root.offset_mm = {1, 2, 3};  // ASF :root position
  Joint a;
  a.name = "a";
  a.parent = 0;
  a.axis = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  a.bone_mm = {10, 0, 0};
  a.channels = {ChannelType::kXposition, ChannelType::kLength};
  a.composition = ChannelComposition::kReversedOrder;
  s.joints = {root, a};
  s.num_channels = 2;
  Eigen::VectorXd v(2);
  v << 5, 2;  // tx 5 mm (along C x = file y), stretch 2 mm
  const SkeletonPose pose = ForwardKinematics(s, v);
  EXPECT_LT((pose.Origin(1) - Eigen::Vector3d(1, 7, 3)).norm(), 1e-9) << pose.Origin(1);
  EXPECT_LT((pose.end_mm.col(1) - Eigen::Vector3d(13, 7, 3)).norm(), 1e-9) << pose.end_mm;
}

TEST(Skeleton, ChannelNamesAndOwners) {
  const Skeleton s = BvhChain();
  EXPECT_EQ(s.ChannelName(0), "Xposition");
  EXPECT_EQ(s.ChannelName(3), "Zrotation");
  EXPECT_EQ(s.ChannelName(6), "Zrotation");
  EXPECT_EQ(s.JointOfChannel(5), 0);
  EXPECT_EQ(s.JointOfChannel(6), 1);
  EXPECT_EQ(s.Index("a_end"), 2);
  EXPECT_EQ(s.Index("nope"), -1);
}

TEST(ChannelRanges, MinAndMaxOfEveryChannelWithItsJointAndUnit) {
  Animation a;
  a.skeleton = BvhChain();
  a.fps = 30;
  a.values.resize(7, 3);
  for (int f = 0; f < 3; ++f)
    for (int c = 0; c < 7; ++c) a.values(c, f) = (c + 1) * (f - 1) + 0.5 * c;
  const std::vector<ChannelRange> r = ChannelRanges(a);
  ASSERT_EQ(r.size(), 7u);
  EXPECT_EQ(r[0].joint, "root");
  EXPECT_EQ(r[0].channel, "Xposition");
  EXPECT_EQ(r[0].unit, "mm");
  EXPECT_DOUBLE_EQ(r[0].min, -1.0);
  EXPECT_DOUBLE_EQ(r[0].max, 1.0);
  EXPECT_EQ(r[4].unit, "deg");
  EXPECT_EQ(r[6].joint, "a");
  EXPECT_EQ(r[6].channel, "Zrotation");
  EXPECT_DOUBLE_EQ(r[6].min, -7.0 + 3.0);
  EXPECT_DOUBLE_EQ(r[6].max, 7.0 + 3.0);
  a.values.resize(7, 0);  // no frames: zero ranges
  for (const ChannelRange& c : ChannelRanges(a)) EXPECT_EQ(c.max - c.min, 0.0);
}

}  // namespace
}  // namespace conetrack::mocap
