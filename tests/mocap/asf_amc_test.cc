// ASF/AMC reading: units, axes, dofs, limits and hierarchy of a small
// skeleton, and the forward kinematics of a real CMU frame against the
// Acclaim formulation composed by hand in the test.
#include "conetrack/mocap/asf_amc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "mocap_fixtures.h"
#include "testing/testing.h"

namespace conetrack::mocap {
namespace {

using ::conetrack::testing::TempDir;
using ::conetrack::testing::WriteTextFile;

using testing::kX;
using testing::kY;
using testing::kZ;
using testing::Rot;

TEST(ReadAsf, SmallSkeleton) {
  TempDir dir;
  WriteTextFile(dir / "small.asf", testing::SmallAsf());
  const Skeleton s = ReadAsf(dir / "small.asf");
  EXPECT_EQ(s.format, SkeletonFormat::kAsf);
  EXPECT_DOUBLE_EQ(s.mm_per_file_unit, 50.8);  // 25.4 / 0.5
  ASSERT_EQ(s.NumJoints(), 4);
  EXPECT_EQ(s.joints[0].name, "root");
  EXPECT_EQ(s.joints[1].name, "hip");
  EXPECT_EQ(s.joints[2].name, "thigh");
  EXPECT_EQ(s.joints[3].name, "shin");
  EXPECT_EQ(s.joints[3].parent, 2);
  EXPECT_EQ(s.num_channels, 10);
  EXPECT_EQ(s.joints[2].first_channel, 6);
  EXPECT_EQ(s.joints[3].first_channel, 9);
  EXPECT_TRUE(s.joints[1].channels.empty());
  EXPECT_TRUE(s.joints[2].bone_mm.isApprox(Eigen::Vector3d(0, -8 * 50.8, 0)));
  EXPECT_TRUE(s.joints[1].bone_mm.isApprox(Eigen::Vector3d(2 * 50.8, 0, 0)));
  EXPECT_TRUE(s.joints[2].axis.isApprox(Rot(kZ, 20), 1e-12));
  ASSERT_EQ(s.joints[2].limits.size(), 3u);
  EXPECT_EQ(s.joints[2].limits[1], Eigen::Vector2d(-70, 70));
  EXPECT_EQ(s.joints[3].limits[0], Eigen::Vector2d(-10, 170));
  EXPECT_EQ(s.ChannelName(6), "rx");
  EXPECT_EQ(s.ChannelName(0), "tx");
}

TEST(ReadAmc, SmallMotionAnyLineOrder) {
  TempDir dir;
  WriteTextFile(dir / "small.asf", testing::SmallAsf());
  WriteTextFile(dir / "small.amc", testing::SmallAmc());
  const Skeleton s = ReadAsf(dir / "small.asf");
  AmcOptions options;
  options.fps = 60;
  const Animation a = ReadAmc(dir / "small.amc", s, options);
  ASSERT_EQ(a.NumFrames(), 2);
  EXPECT_EQ(a.fps, 60);
  EXPECT_DOUBLE_EQ(a.DurationSeconds(), 2.0 / 60);
  // Positions in mm, angles in degrees as the file has them.
  EXPECT_DOUBLE_EQ(a.values(0, 0), 50.8);
  EXPECT_DOUBLE_EQ(a.values(1, 0), 17 * 50.8);
  EXPECT_DOUBLE_EQ(a.values(6, 0), 10);
  EXPECT_DOUBLE_EQ(a.values(9, 0), 20);
  EXPECT_DOUBLE_EQ(a.values(0, 1), 1.5 * 50.8);
  EXPECT_DOUBLE_EQ(a.values(4, 1), 90);
  EXPECT_DOUBLE_EQ(a.values(8, 1), -10);
  EXPECT_DOUBLE_EQ(a.values(9, 1), 30);
  // Frame 2: root ry = 90 turns the hip bone (+x, 101.6 mm) to -z.
  const SkeletonPose pose = ForwardKinematics(s, a.values.col(1));
  const Eigen::Vector3d root(1.5 * 50.8, 17 * 50.8, 2 * 50.8);
  EXPECT_LT((pose.Origin(0) - root).norm(), 1e-9);
  EXPECT_LT((pose.end_mm.col(1) - (root + Eigen::Vector3d(0, 0, -101.6))).norm(), 1e-9);
}

TEST(ReadAmc, RadiansFromTheAsfUnits) {
  TempDir dir;
  std::string asf = testing::SmallAsf();
  asf.replace(asf.find("angle deg"), 9, "angle rad");
  asf.replace(asf.find("axis 0 0 20 XYZ"), 15, "axis 0 0 0.5 XYZ");
  asf.replace(asf.find("(-10.0 170.0)"), 13, "(-0.1 1.0)");
  std::string amc = testing::SmallAmc();
  amc.replace(amc.find(":DEGREES\n"), 9, "");
  WriteTextFile(dir / "r.asf", asf);
  WriteTextFile(dir / "r.amc", amc);
  const Skeleton s = ReadAsf(dir / "r.asf");
  EXPECT_TRUE(s.joints[2].axis.isApprox(Eigen::AngleAxisd(0.5, kZ).toRotationMatrix(), 1e-12));
  EXPECT_NEAR(s.joints[3].limits[0][1], 180 / std::numbers::pi, 1e-12);
  const Animation a = ReadAmc(dir / "r.amc", s);
  EXPECT_NEAR(a.values(9, 0), 20 * 180 / std::numbers::pi, 1e-9);  // stored in degrees
  EXPECT_DOUBLE_EQ(a.values(0, 0), 50.8);                          // lengths unaffected
}

// The AMC values of `bone` in frame `frame`, read straight from the text.
std::vector<double> AmcValues(const std::filesystem::path& amc, int frame,
                              const std::string& bone) {
  std::ifstream in(amc);
  std::string line;
  bool in_frame = false;
  while (std::getline(in, line)) {
    if (line == std::to_string(frame)) {
      in_frame = true;
      continue;
    }
    if (!in_frame) continue;
    std::istringstream words(line);
    std::string name;
    words >> name;
    if (name == bone) {
      std::vector<double> v;
      double x;
      while (words >> x) v.push_back(x);
      return v;
    }
  }
  ADD_FAILURE() << "no " << bone << " in frame " << frame;
  return {};
}

TEST(ReadAmc, Cmu0701LeftLegMatchesAcclaimByHand) {
  CONETRACK_REQUIRE_DATA(asf, "mocap/cmu_amc/07/07-walk.asf");
  CONETRACK_REQUIRE_DATA(amc, "mocap/cmu_amc/07/07_01.amc");
  const Skeleton s = ReadAsf(asf);
  const Animation a = ReadAmc(amc, s);
  constexpr int kFrame = 100;
  const SkeletonPose pose = ForwardKinematics(s, a.values.col(kFrame - 1));

  // 07-walk.asf: `:units length 0.45` (1 unit = 1/0.45 inch), and the bones
  // (direction, length, axis XYZ, dof) copied from its :bonedata.
  const double mm = 25.4 / 0.45;
  const auto bone = [&](Eigen::Vector3d direction, double length) {
    return Eigen::Vector3d(direction.normalized() * length * mm);
  };
  const Eigen::Vector3d lhipjoint = bone({0.692024, -0.648617, 0.316857}, 2.68184);
  const Eigen::Vector3d lfemur = bone({0.34202, -0.939693, 0}, 6.92462);
  const Eigen::Vector3d ltibia = bone({0.34202, -0.939693, 0}, 7.40507);
  const Eigen::Vector3d lfoot = bone({0.079671, -0.218894, 0.972491}, 2.00008);
  // axis a b c XYZ: C = Rz(c) Ry(b) Rx(a).
  const Eigen::Matrix3d c_femur = Rot(kZ, 20);
  const Eigen::Matrix3d c_tibia = Rot(kZ, 20);
  const Eigen::Matrix3d c_foot = Rot(kZ, 20) * Rot(kY, 7.62852e-016) * Rot(kX, -90);

  const std::vector<double> root = AmcValues(amc, kFrame, "root");     // TX TY TZ RX RY RZ
  const std::vector<double> femur = AmcValues(amc, kFrame, "lfemur");  // rx ry rz
  const std::vector<double> tibia = AmcValues(amc, kFrame, "ltibia");  // rx
  const std::vector<double> foot = AmcValues(amc, kFrame, "lfoot");    // rx rz
  ASSERT_EQ(root.size(), 6u);
  ASSERT_EQ(femur.size(), 3u);
  ASSERT_EQ(tibia.size(), 1u);
  ASSERT_EQ(foot.size(), 2u);

  // Dofs applied in listed order (column vectors: the first is rightmost),
  // each bone's M conjugated by its axis: W_child = W_parent C M C^T.
  const Eigen::Vector3d p_root = Eigen::Vector3d(root[0], root[1], root[2]) * mm;
  const Eigen::Matrix3d w_root = Rot(kZ, root[5]) * Rot(kY, root[4]) * Rot(kX, root[3]);
  const Eigen::Matrix3d w_hip = w_root;  // lhipjoint: no dof, axis 0 0 0
  const Eigen::Vector3d p_hip = p_root + w_hip * lhipjoint;
  const Eigen::Matrix3d w_femur = w_hip * c_femur *
                                  (Rot(kZ, femur[2]) * Rot(kY, femur[1]) * Rot(kX, femur[0])) *
                                  c_femur.transpose();
  const Eigen::Vector3d p_knee = p_hip + w_femur * lfemur;
  const Eigen::Matrix3d w_tibia = w_femur * c_tibia * Rot(kX, tibia[0]) * c_tibia.transpose();
  const Eigen::Vector3d p_ankle = p_knee + w_tibia * ltibia;
  const Eigen::Matrix3d w_foot =
      w_tibia * c_foot * (Rot(kZ, foot[1]) * Rot(kX, foot[0])) * c_foot.transpose();
  const Eigen::Vector3d p_toes = p_ankle + w_foot * lfoot;

  const auto end = [&](const char* name) {
    const int j = s.Index(name);
    EXPECT_GE(j, 0) << name;
    return Eigen::Vector3d(pose.end_mm.col(j));
  };
  EXPECT_LT((pose.Origin(0) - p_root).norm(), 1e-6);
  EXPECT_LT((end("lhipjoint") - p_hip).norm(), 1e-6);
  EXPECT_LT((end("lfemur") - p_knee).norm(), 1e-6)
      << end("lfemur").transpose() << " vs " << p_knee.transpose();
  EXPECT_LT((end("ltibia") - p_ankle).norm(), 1e-6);
  EXPECT_LT((end("lfoot") - p_toes).norm(), 1e-6);
  EXPECT_TRUE(pose.file_from_joint[s.Index("lfoot")].linear().isApprox(w_foot, 1e-12));
  // A real knee bend in this frame: the hand chain is not degenerate.
  EXPECT_GT((p_ankle - p_hip).norm(), 100.0);
  EXPECT_LT((p_ankle - p_hip).norm(), (lfemur.norm() + ltibia.norm()) - 1.0);
}

}  // namespace
}  // namespace conetrack::mocap
