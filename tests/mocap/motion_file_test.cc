// ReadMotionFile: joint trajectories named and placed as joint_trajectories.h
// says, in conetrack's frame (x = -X, y = Z, z = Y of the file) and in mm.
#include "conetrack/mocap/motion_file.h"

#include <gtest/gtest.h>

#include "conetrack/mocap/animation_file.h"
#include "conetrack/mocap/asf_amc.h"
#include "mocap_fixtures.h"
#include "testing/testing.h"

namespace conetrack::mocap {
namespace {

using ::conetrack::testing::TempDir;
using ::conetrack::testing::WriteTextFile;

TEST(ReadMotionFile, BvhPointsAreJointOriginsInConetrackFrame) {
  TempDir dir;
  WriteTextFile(dir / "small.BVH", testing::SmallBvh());  // extension case-insensitive
  const JointTrajectories t = ReadMotionFile(dir / "small.BVH");
  EXPECT_EQ(t.family, SkeletonFamily::kCmuBvh);
  EXPECT_NEAR(t.fps, 30.0, 1e-4);
  ASSERT_EQ(t.NumJoints(), 3);
  EXPECT_EQ(t.names, (std::vector<std::string>{"Hips", "Leg", "Leg_end"}));
  EXPECT_EQ(t.parents, (std::vector<int>{-1, 0, 1}));
  EXPECT_EQ(t.Index("Leg_end"), 2);
  ASSERT_EQ(t.NumFrames(), 3);
  // Frame 1, file frame (cm -> mm): Hips (10, 900, 20), Leg (10, 500, 20),
  // end (10, 50, 70).
  EXPECT_LT((t.frames[0].col(0) - Eigen::Vector3d(-10, 20, 900)).norm(), 1e-9);
  EXPECT_LT((t.frames[0].col(1) - Eigen::Vector3d(-10, 20, 500)).norm(), 1e-9);
  EXPECT_LT((t.frames[0].col(2) - Eigen::Vector3d(-10, 70, 50)).norm(), 1e-9);
}

TEST(ReadMotionFile, AsfPointsAreBoneEnds) {
  TempDir dir;
  WriteTextFile(dir / "small.asf", testing::SmallAsf());
  WriteTextFile(dir / "small.amc", testing::SmallAmc());
  MotionFileOptions options;
  options.amc_fps = 30;
  const JointTrajectories t = ReadMotionFile(dir / "small.amc", options);  // finds small.asf
  EXPECT_EQ(t.family, SkeletonFamily::kCmuAsf);
  EXPECT_EQ(t.fps, 30.0);
  EXPECT_EQ(t.names, (std::vector<std::string>{"root", "hip", "thigh", "shin"}));
  EXPECT_EQ(t.parents, (std::vector<int>{-1, 0, 1, 2}));
  ASSERT_EQ(t.NumFrames(), 2);
  // Frame 2 (file frame): root (76.2, 863.6, 101.6); ry = 90 turns the hip
  // bone (+x, 2 units = 101.6 mm) to -z, so the hip point is (76.2, 863.6, 0).
  EXPECT_LT((t.frames[1].col(0) - Eigen::Vector3d(-76.2, 101.6, 863.6)).norm(), 1e-9);
  EXPECT_LT((t.frames[1].col(1) - Eigen::Vector3d(-76.2, 0, 863.6)).norm(), 1e-9);
  // Every point is the FK bone end, rotated into conetrack's frame.
  const Animation a = ReadAnimationFile(dir / "small.amc", options);
  const SkeletonPose pose = ForwardKinematics(a.skeleton, a.values.col(1));
  EXPECT_TRUE(t.frames[1].isApprox(ConetrackFromMocap() * pose.end_mm, 1e-12));
}

TEST(ReadMotionFile, CmuWalkIsUprightInConetrackFrame) {
  CONETRACK_REQUIRE_DATA(amc, "mocap/cmu_amc/07/07_01.amc");
  const JointTrajectories t = ReadMotionFile(amc);
  ASSERT_EQ(t.NumFrames(), 316);
  const int head = t.Index("head"), ltibia = t.Index("ltibia"), lfemur = t.Index("lfemur");
  ASSERT_GE(head, 0);
  ASSERT_GE(ltibia, 0);
  // z is up in conetrack: the head is about 1.5 m above the ankle.
  EXPECT_GT(t.frames[0](2, head) - t.frames[0](2, ltibia), 1300.0);
  // The knee (lfemur's end) lies between hip height and the ankle.
  EXPECT_GT(t.frames[0](2, lfemur), t.frames[0](2, ltibia));
  // README: the walks go along +Z of the file, which is conetrack's +y.
  EXPECT_GT(t.frames.back()(1, 0) - t.frames.front()(1, 0), 3000.0);
}

}  // namespace
}  // namespace conetrack::mocap
